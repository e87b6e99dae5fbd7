#pragma once
// How an image becomes a network input; kept apart from preprocess.hpp so that code
// that only describes networks does not need OpenCV.
#include <array>
#include <cstdint>
#include <string>
#include <utility>

namespace vkservo::network {

struct PreprocessSpec {
  enum class Scale {
    caffe_mean,  // 0-255 values minus the per-channel mean (CaffeNet; the paper's variant)
    unit,        // values / 255 in [0, 1], no mean subtraction (VSNet)
  };
  Scale scale = Scale::unit;
  bool rgb = true;  // channel order of the network input (OpenCV images are BGR)
  // Per-channel mean in the network's channel order, on the 0-255 scale (caffe_mean).
  std::array<float, 3> mean{0, 0, 0};

  // The presets: CaffeNet's (BGR, ImageNet mean subtracted; the paper's network) and VSNet's
  // (values / 255, RGB by default).
  static PreprocessSpec caffe_mean_bgr();
  static PreprocessSpec unit_scale(bool rgb = true) { return {Scale::unit, rgb, {0, 0, 0}}; }
  // The same spec for the other channel order (the mean follows its channels).
  PreprocessSpec with_channel_order(bool rgb) const;

  std::string str() const;
};

// CaffeNet's ImageNet mean in BGR order, as Caffe's reference model subtracts it.
inline constexpr std::array<float, 3> kCaffeMeanBgr{104.0f, 117.0f, 123.0f};

inline PreprocessSpec PreprocessSpec::caffe_mean_bgr() { return {Scale::caffe_mean, false, kCaffeMeanBgr}; }

inline PreprocessSpec PreprocessSpec::with_channel_order(bool to_rgb) const {
  PreprocessSpec spec = *this;
  if (to_rgb != rgb) std::swap(spec.mean[0], spec.mean[2]);
  spec.rgb = to_rgb;
  return spec;
}

}  // namespace vkservo::network
