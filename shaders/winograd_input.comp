#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
// Winograd F(2x2, 3x3), pass 1 of 3 (include/winograd_interface.glsl): V = B^T d B for the
// 4x4 input patch of every output tile, 4 input channels of a group per invocation.
// Padding and the patch's overhang past the input read as zero.
#include "include/winograd_interface.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint IN_PER_GROUP = 1;  // input channels of a group
const uint QUADS = (IN_PER_GROUP + 3) / 4;

layout(push_constant) uniform Params {
  uint in_channels, in_height, in_width;
  uint tiles_y, tiles_x, tiles;
  uint pad_top, pad_left;
  uint groups;
} p;

layout(set = 0, binding = 0) uniform textureBuffer x;  // R32F (R16F: fp16 activations), NCHW
layout(set = 0, binding = 1) writeonly restrict buffer Transformed { vec4 v[]; };

void main() {
  const uint tile = gl_GlobalInvocationID.x;
  const uint quad = gl_GlobalInvocationID.y;  // over every group
  if (tile >= p.tiles || quad >= p.groups * QUADS) return;
  const uint per_image = p.tiles_y * p.tiles_x;
  const uint n = tile / per_image;
  const uint ty = (tile % per_image) / p.tiles_x, tx = tile % p.tiles_x;
  const uint group = quad / QUADS;
  const uint first = (quad % QUADS) * 4;
  const int iy0 = int(2 * ty) - int(p.pad_top), ix0 = int(2 * tx) - int(p.pad_left);

  vec4 d[16];
  [[unroll]] for (uint c = 0; c < 4; ++c) {
    const uint ic = min(first + c, IN_PER_GROUP - 1);
    const bool channel_inside = first + c < IN_PER_GROUP;
    const int base = int((n * p.in_channels + group * IN_PER_GROUP + ic) * p.in_height * p.in_width);
    [[unroll]] for (uint r = 0; r < 4; ++r) {
      const int iy = iy0 + int(r);
      const bool row_inside = channel_inside && iy >= 0 && iy < int(p.in_height);
      const int row = base + clamp(iy, 0, int(p.in_height) - 1) * int(p.in_width);
      [[unroll]] for (uint s = 0; s < 4; ++s) {
        // A clamped (valid) texel, counted as zero outside: no divergent branch.
        const int ix = ix0 + int(s);
        const float value = texelFetch(x, row + clamp(ix, 0, int(p.in_width) - 1)).r;
        d[r * 4 + s][c] = (row_inside && ix >= 0 && ix < int(p.in_width)) ? value : 0.0;
      }
    }
  }
  // B^T = [1 0 -1 0; 0 1 1 0; 0 -1 1 0; 0 1 0 -1], applied to the columns, then the rows.
  vec4 t[16];
  [[unroll]] for (uint s = 0; s < 4; ++s) {
    t[0 * 4 + s] = d[0 * 4 + s] - d[2 * 4 + s];
    t[1 * 4 + s] = d[1 * 4 + s] + d[2 * 4 + s];
    t[2 * 4 + s] = d[2 * 4 + s] - d[1 * 4 + s];
    t[3 * 4 + s] = d[1 * 4 + s] - d[3 * 4 + s];
  }
  const uint stride = p.groups * QUADS * p.tiles;  // between positions xi
  uint index = quad * p.tiles + tile;
  [[unroll]] for (uint r = 0; r < 4; ++r) {
    v[index] = t[r * 4 + 0] - t[r * 4 + 2];
    v[index + stride] = t[r * 4 + 1] + t[r * 4 + 2];
    v[index + 2 * stride] = t[r * 4 + 2] - t[r * 4 + 1];
    v[index + 3 * stride] = t[r * 4 + 1] - t[r * 4 + 3];
    index += 4 * stride;
  }
}
