#pragma once
// How an image becomes a network input; kept apart from preprocess.hpp so that code
// that only describes networks does not need OpenCV.
#include <array>
#include <cstdint>
#include <optional>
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
  // The part of the frame the network sees, in fractions of the frame's width and height,
  // cut before the resize (the whole frame when absent). Fixed relative to the camera and
  // the same for both images, it gives the network more pixels per millimetre where the
  // connector is (a model trained with one records it: ONNX metadata vkservo.crop).
  struct Crop {
    double x = 0, y = 0, width = 1, height = 1;
    std::string str() const;  // "x,y,width,height", as the metadata holds it
    // From that text: four numbers, a window inside the frame, or an InputError naming it.
    static Crop parse(const std::string& text);
  };
  std::optional<Crop> crop;

  // The presets: CaffeNet's (BGR, ImageNet mean subtracted; the paper's network) and VSNet's
  // (values / 255, RGB by default).
  static PreprocessSpec caffe_mean_bgr();
  static PreprocessSpec unit_scale(bool rgb = true) { return {Scale::unit, rgb, {0, 0, 0}, {}}; }
  // The same spec for the other channel order (the mean follows its channels).
  PreprocessSpec with_channel_order(bool rgb) const;

  std::string str() const;
};

// CaffeNet's ImageNet mean in BGR order, as Caffe's reference model subtracts it.
inline constexpr std::array<float, 3> kCaffeMeanBgr{104.0f, 117.0f, 123.0f};

inline PreprocessSpec PreprocessSpec::caffe_mean_bgr() { return {Scale::caffe_mean, false, kCaffeMeanBgr, {}}; }

inline PreprocessSpec PreprocessSpec::with_channel_order(bool to_rgb) const {
  PreprocessSpec spec = *this;
  if (to_rgb != rgb) std::swap(spec.mean[0], spec.mean[2]);
  spec.rgb = to_rgb;
  return spec;
}

}  // namespace vkservo::network
