#pragma once
// Parameters of each op, shared by the Vulkan layers and the CPU reference. They follow
// ONNX's definitions (pads as begin/end per axis, LRN alpha divided by size).
#include <cstdint>

namespace vkservo::network {

struct Conv2dParams {
  uint32_t out_channels = 0;
  uint32_t kernel_h = 1, kernel_w = 1;
  uint32_t stride_h = 1, stride_w = 1;
  uint32_t pad_top = 0, pad_left = 0, pad_bottom = 0, pad_right = 0;
  uint32_t dilation_h = 1, dilation_w = 1;
  uint32_t groups = 1;
  bool relu = false;  // fused max(0, y)
};

struct MaxPool2dParams {
  uint32_t kernel_h = 1, kernel_w = 1;
  uint32_t stride_h = 1, stride_w = 1;
  uint32_t pad_top = 0, pad_left = 0, pad_bottom = 0, pad_right = 0;
  bool ceil_mode = false;  // output size rounded up, as PyTorch's ceil_mode and Caffe do
};

struct LrnParams {
  uint32_t size = 5;
  float alpha = 1e-4f;  // divided by size, as ONNX, Caffe and PyTorch define it
  float beta = 0.75f;
  float bias = 1.0f;  // "k"
};

struct DenseParams {
  uint32_t out_features = 0;
  bool relu = false;
};

}  // namespace vkservo::network
