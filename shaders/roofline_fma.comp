#version 450
#extension GL_EXT_control_flow_attributes : require
// Peak arithmetic: each invocation runs ITERATIONS rounds of 8 independent vec4 FMAs
// (64 FLOP a round), 8 rounds per loop trip unrolled (the driver may not unroll), and
// stores one value so the work is not optimised away. ITERATIONS: a multiple of 8.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint ITERATIONS = 1024;

layout(set = 0, binding = 0) writeonly restrict buffer Output { vec4 y[]; };

void main() {
  const float seed = float(gl_GlobalInvocationID.x);
  vec4 a0 = vec4(seed, 1, 2, 3), a1 = a0 + 1, a2 = a0 + 2, a3 = a0 + 3;
  vec4 a4 = a0 + 4, a5 = a0 + 5, a6 = a0 + 6, a7 = a0 + 7;
  const vec4 m = vec4(0.999), c = vec4(0.001);
  for (uint i = 0; i < ITERATIONS; i += 8) {
    [[unroll]] for (uint u = 0; u < 8; ++u) {
      a0 = fma(a0, m, c); a1 = fma(a1, m, c); a2 = fma(a2, m, c); a3 = fma(a3, m, c);
      a4 = fma(a4, m, c); a5 = fma(a5, m, c); a6 = fma(a6, m, c); a7 = fma(a7, m, c);
    }
  }
  y[gl_GlobalInvocationID.x] = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7;
}
