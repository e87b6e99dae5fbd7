#version 450
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
// Read bandwidth through a uniform texel buffer (RGBA32F), the way the texel kernels read
// their operands: each invocation sums TEXELS texels, 8 per loop trip, a grid-stride apart
// (neighbouring invocations read neighbouring texels), and stores one vec4. Bytes counted:
// those read.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint TEXELS = 64;  // per invocation, a multiple of 8

layout(set = 0, binding = 0) uniform textureBuffer x;
layout(set = 0, binding = 1) writeonly restrict buffer Output { vec4 y[]; };

void main() {
  const uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  const uint i = gl_GlobalInvocationID.x;
  vec4 acc0 = vec4(0), acc1 = vec4(0);
  for (uint k = 0; k < TEXELS; k += 8) {
    [[unroll]] for (uint u = 0; u < 8; u += 2) {
      acc0 += texelFetch(x, int(i + (k + u) * stride));
      acc1 += texelFetch(x, int(i + (k + u + 1) * stride));
    }
  }
  y[i] = acc0 + acc1;
}
