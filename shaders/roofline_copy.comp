#version 450
// Device memory bandwidth: a grid-stride vec4 copy; bytes moved = 2 * size.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(push_constant) uniform Params { uint count; } p;  // vec4 elements

layout(set = 0, binding = 0) readonly restrict buffer Input { vec4 x[]; };
layout(set = 0, binding = 1) writeonly restrict buffer Output { vec4 y[]; };

void main() {
  const uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) y[i] = x[i];
}
