#version 450
// LRN reading its input through an R32F uniform texel buffer: on lavapipe 22.3 a
// vector gather where a storage-buffer load is a loop over the lanes. Otherwise lrn.comp.
// Local response normalisation across channels, NCHW fp32, as ONNX and Caffe define it:
//   y = x / (bias + alpha / size * sum_{window} x^2) ^ beta
// with the window [c - floor((size-1)/2), c + ceil((size-1)/2)] clipped to the channels.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
#include "include/storage_types.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(set = 0, binding = 0) uniform textureBuffer x;  // R32F (R16F: fp16 activations)
float load_input(uint index) { return texelFetch(x, int(index)).r; }

#include "include/lrn_main.glsl"
