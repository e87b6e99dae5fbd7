#pragma once
// How an image becomes a network input; kept apart from preprocess.hpp so that code
// that only describes networks does not need OpenCV.
#include <array>
#include <cstdint>
#include <string>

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

  std::string str() const;
};

// CaffeNet's ImageNet mean in BGR order, as Caffe's reference model subtracts it.
inline constexpr std::array<float, 3> kCaffeMeanBgr{104.0f, 117.0f, 123.0f};

}  // namespace vkservo::network
