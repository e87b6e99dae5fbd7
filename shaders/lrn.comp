#version 450
// Local response normalisation across channels, NCHW fp32, as ONNX and Caffe define it:
//   y = x / (bias + alpha / size * sum_{window} x^2) ^ beta
// with the window [c - floor((size-1)/2), c + ceil((size-1)/2)] clipped to the channels.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "include/storage_types.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(set = 0, binding = 0) readonly restrict buffer Input { act_t x[]; };
float load_input(uint index) { return float(x[index]); }

#include "include/lrn_main.glsl"
