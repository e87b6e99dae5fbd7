#pragma once
// Images (OpenCV, any size, 8-bit BGR, BGRA or gray) to network input tensors (C x H x W
// floats): resized to the network's input (area interpolation when shrinking, linear
// when enlarging), channels reordered, scaled as the model's PreprocessSpec says:
//   caffe_mean: 0-255 values minus the per-channel mean (the paper's CaffeNet arms)
//   unit:       values / 255 in [0, 1] (VSNet)
// An empty image, another depth or channel count is an InputError naming it.
#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

#include "vkservo/network/preprocess_spec.hpp"

namespace vkservo::network {

std::vector<float> preprocess(const cv::Mat& image, const PreprocessSpec& spec, uint32_t channels, uint32_t height,
                              uint32_t width, const std::string& what = "image");

// cv::imread with an error that names the file when it cannot be read.
cv::Mat read_image(const std::string& path);

}  // namespace vkservo::network
