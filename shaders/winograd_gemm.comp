#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
// Winograd F(2x2, 3x3), pass 2 of 3 (include/winograd_interface.glsl): 16 independent
// products M[xi] = V[xi] x U[xi] over each group's input channels, both operands through
// RGBA32F texel buffers (vector gathers on lavapipe). Register tile as conv2d_texel.comp:
// CHANNEL_VECS x 4 output channels x PIXELS tiles per invocation; per 4 input channels it
// fetches PIXELS + 4 x CHANNEL_VECS texels for 16 x CHANNEL_VECS x PIXELS multiply-adds.
#include "include/winograd_interface.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint PIXELS = 8;        // tiles per invocation
layout(constant_id = 4) const uint CHANNEL_VECS = 2;  // output channels / 4 per invocation
layout(constant_id = 5) const uint QUADS = 1;         // input channels of a group / 4, rounded up

layout(push_constant) uniform Params {
  uint tiles, tile_blocks, blocks, blocks_per_group;
} p;

layout(set = 0, binding = 0) uniform textureBuffer v;  // RGBA32F [16][groups][QUADS][tiles]
layout(set = 0, binding = 1) uniform textureBuffer u;  // RGBA32F (RGBA16F: fp16 weights) [16][blocks][QUADS * 4][CHANNEL_VECS]
layout(set = 0, binding = 2) writeonly restrict buffer Product { vec4 m[]; };  // [16][tiles][blocks * CHANNEL_VECS]

void main() {
  const uint xi = gl_GlobalInvocationID.x / p.tile_blocks;
  const uint tile0 = (gl_GlobalInvocationID.x % p.tile_blocks) * PIXELS;
  const uint block = gl_GlobalInvocationID.y;  // over every group
  if (xi >= WINOGRAD_POSITIONS || block >= p.blocks) return;
  const uint group = block / p.blocks_per_group;

  vec4 acc[CHANNEL_VECS * PIXELS];
  [[unroll]] for (uint j = 0; j < CHANNEL_VECS * PIXELS; ++j) acc[j] = vec4(0.0);
  // Tiles past the end repeat the last one (a valid texel); their sums are not stored.
  int tile_index[PIXELS];
  [[unroll]] for (uint q = 0; q < PIXELS; ++q) tile_index[q] = int(min(tile0 + q, p.tiles - 1));

  int v_base = int(((xi * (p.blocks / p.blocks_per_group) + group) * QUADS) * p.tiles);
  int u_index = int((xi * p.blocks + block) * QUADS * 4 * CHANNEL_VECS);
  for (uint quad = 0; quad < QUADS; ++quad) {
    vec4 a[PIXELS];
    [[unroll]] for (uint q = 0; q < PIXELS; ++q) a[q] = texelFetch(v, v_base + tile_index[q]);
    [[unroll]] for (uint c = 0; c < 4; ++c) {
      [[unroll]] for (uint k = 0; k < CHANNEL_VECS; ++k) {
        const vec4 weight = texelFetch(u, u_index + int(k));
        [[unroll]] for (uint q = 0; q < PIXELS; ++q) acc[k * PIXELS + q] += a[q][c] * weight;
      }
      u_index += int(CHANNEL_VECS);
    }
    v_base += int(p.tiles);
  }

  const uint out_quads = p.blocks * CHANNEL_VECS;
  [[unroll]] for (uint q = 0; q < PIXELS; ++q) {
    if (tile0 + q >= p.tiles) break;
    const uint base = (xi * p.tiles + tile0 + q) * out_quads + block * CHANNEL_VECS;
    [[unroll]] for (uint k = 0; k < CHANNEL_VECS; ++k) m[base + k] = acc[k * PIXELS + q];
  }
}
