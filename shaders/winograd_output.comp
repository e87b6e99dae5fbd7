#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
#include "include/storage_types.glsl"
// Winograd F(2x2, 3x3), pass 3 of 3 (include/winograd_interface.glsl): y = A^T M A, plus
// bias and the fused ReLU, for 4 output channels of one 2x2 tile per invocation; outputs
// past the map's edge (odd sizes) are not written.
#include "include/winograd_interface.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const bool RELU = false;
layout(constant_id = 4) const uint CHANNEL_VECS = 2;  // of the product's blocks

layout(push_constant) uniform Params {
  uint out_channels, out_height, out_width;
  uint tiles_y, tiles_x, tiles;
  uint blocks, blocks_per_group, groups;
} p;

layout(set = 0, binding = 0) uniform textureBuffer m;  // RGBA32F [16][tiles][blocks * CHANNEL_VECS]
layout(set = 0, binding = 1) readonly restrict buffer Bias { float b[]; };
layout(set = 0, binding = 2) writeonly restrict buffer Output { act_t y[]; };

void main() {
  const uint tile = gl_GlobalInvocationID.x;
  const uint quad = gl_GlobalInvocationID.y;  // over every block's channel vectors
  const uint out_quads = p.blocks * CHANNEL_VECS;
  if (tile >= p.tiles || quad >= out_quads) return;
  const uint per_image = p.tiles_y * p.tiles_x;
  const uint n = tile / per_image;
  const uint oy = 2 * ((tile % per_image) / p.tiles_x), ox = 2 * (tile % p.tiles_x);
  const uint out_per_group = p.out_channels / p.groups;
  const uint group = quad / (p.blocks_per_group * CHANNEL_VECS);
  const uint first = (quad % (p.blocks_per_group * CHANNEL_VECS)) * 4;  // channel of the group

  vec4 s[16];
  [[unroll]] for (uint xi = 0; xi < 16; ++xi) s[xi] = texelFetch(m, int((xi * p.tiles + tile) * out_quads + quad));
  // A^T = [1 1 1 0; 0 1 -1 -1], applied to the columns, then the rows.
  vec4 t[8];
  [[unroll]] for (uint c = 0; c < 4; ++c) {
    t[0 * 4 + c] = s[0 * 4 + c] + s[1 * 4 + c] + s[2 * 4 + c];
    t[1 * 4 + c] = s[1 * 4 + c] - s[2 * 4 + c] - s[3 * 4 + c];
  }
  vec4 r[4];
  [[unroll]] for (uint i = 0; i < 2; ++i) {
    r[i * 2 + 0] = t[i * 4 + 0] + t[i * 4 + 1] + t[i * 4 + 2];
    r[i * 2 + 1] = t[i * 4 + 1] - t[i * 4 + 2] - t[i * 4 + 3];
  }

  const uint out_pixels = p.out_height * p.out_width;
  [[unroll]] for (uint k = 0; k < 4; ++k) {
    if (first + k >= out_per_group) break;
    const uint oc = group * out_per_group + first + k;
    const float bias = b[oc];
    const uint base = (n * p.out_channels + oc) * out_pixels;
    [[unroll]] for (uint i = 0; i < 2; ++i) {
      if (oy + i >= p.out_height) break;
      [[unroll]] for (uint j = 0; j < 2; ++j) {
        if (ox + j >= p.out_width) break;
        float value = r[i * 2 + j][k] + bias;
        if (RELU) value = max(value, 0.0);
        y[base + (oy + i) * p.out_width + ox + j] = act_t(value);
      }
    }
  }
}
