#version 450
// Device memory bandwidth: one vec4 per invocation; bytes moved = 2 * size.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(push_constant) uniform Params { uint count; } p;  // vec4 elements

layout(set = 0, binding = 0) readonly restrict buffer Input { vec4 x[]; };
layout(set = 0, binding = 1) writeonly restrict buffer Output { vec4 y[]; };

#include "include/linear_index.glsl"

void main() {
  const uint i = linear_invocation_index();
  if (i < p.count) y[i] = x[i];
}
