// The push constants and bindings both convolution kernels take (conv2d.comp,
// conv2d_subgroup.comp); Conv2dLayer fills them.
layout(push_constant) uniform Params {
  uint batch, in_channels, in_height, in_width;
  uint out_channels, out_height, out_width;
  uint kernel_h, kernel_w, stride_h, stride_w, pad_top, pad_left, dilation_h, dilation_w;
  uint groups;
} p;

layout(set = 0, binding = 0) readonly restrict buffer Input { act_t x[]; };  // storage_types.glsl
layout(set = 0, binding = 1) readonly restrict buffer Weight { weight_t w[]; };  // storage_types.glsl
layout(set = 0, binding = 2) readonly restrict buffer Bias { float b[]; };
layout(set = 0, binding = 3) writeonly restrict buffer Output { act_t y[]; };
