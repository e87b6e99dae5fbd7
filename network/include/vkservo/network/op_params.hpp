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

// Square kernels with the same stride and padding on every side, as CaffeNet and
// AlexNet use them.
inline Conv2dParams square_conv(uint32_t out_channels, uint32_t kernel, uint32_t stride, uint32_t pad, uint32_t groups,
                                bool relu) {
  Conv2dParams p;
  p.out_channels = out_channels;
  p.kernel_h = p.kernel_w = kernel;
  p.stride_h = p.stride_w = stride;
  p.pad_top = p.pad_left = p.pad_bottom = p.pad_right = pad;
  p.groups = groups;
  p.relu = relu;
  return p;
}

inline MaxPool2dParams square_pool(uint32_t kernel, uint32_t stride, bool ceil_mode) {
  MaxPool2dParams p;
  p.kernel_h = p.kernel_w = kernel;
  p.stride_h = p.stride_w = stride;
  p.ceil_mode = ceil_mode;
  return p;
}

}  // namespace vkservo::network
