#version 450
// Max pooling reading its input through an R32F uniform texel buffer: on lavapipe 22.3 a
// vector gather where a storage-buffer load is a loop over the lanes. Otherwise maxpool2d.comp.
// Max pooling, NCHW fp32. Padding never wins: padded positions are skipped, as ONNX and
// PyTorch define it. The output size (floor or ceil mode) is computed on the host.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
#include "include/storage_types.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(set = 0, binding = 0) uniform textureBuffer x;  // R32F (R16F: fp16 activations)
float load_input(uint index) { return texelFetch(x, int(index)).r; }

#include "include/maxpool2d_main.glsl"
