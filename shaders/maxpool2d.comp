#version 450
// Max pooling, NCHW fp32. Padding never wins: padded positions are skipped, as ONNX and
// PyTorch define it. The output size (floor or ceil mode) is computed on the host.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "include/storage_types.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(set = 0, binding = 0) readonly restrict buffer Input { act_t x[]; };
float load_input(uint index) { return float(x[index]); }

#include "include/maxpool2d_main.glsl"
