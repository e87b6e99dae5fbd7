#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_EXT_control_flow_attributes : require
#include "include/storage_types.glsl"
// 2-D convolution exactly as conv2d.comp computes it (same layouts, push constants and
// bindings), for devices whose subgroups hold at least 8 invocations and can broadcast
// (Conv2dLayer picks it). On a CPU driver (lavapipe) every buffer load is a loop over the
// SIMD lanes, so loads, not arithmetic, bound a convolution; this kernel needs about a
// fifth of conv2d.comp's loads per multiply-add:
// - each lane loads the weight of one of the 8 output channels its subgroup computes, and
//   subgroupBroadcast hands every lane all 8 from registers;
// - each lane loads the input row segment its PIXELS outputs read once per kernel row (a
//   sliding window), not once per kernel column.
// Kernel width, stride and dilation along a row are specialisation constants, so the
// window stays in registers once the loops unroll.
//
// Grid: x = blocks of output tiles (a tile: PIXELS neighbouring pixels of one output row),
// y = blocks of 8 output channels (never straddling a group), z = batch. No invocation
// returns early: a broadcast needs its source lane active, so lanes past the last tile
// compute the last tile again and do not store it. Assumed, as drivers do, that a
// workgroup of 8..64 invocations fills subgroups from invocation 0, so lanes 0..7 exist.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const bool RELU = false;  // fused max(0, y)
layout(constant_id = 4) const uint PIXELS = 8;    // neighbouring output pixels of a row
layout(constant_id = 5) const uint KERNEL_W = 3;
layout(constant_id = 6) const uint STRIDE_W = 1;
layout(constant_id = 7) const uint DILATION_W = 1;
const uint CHANNELS = 8;  // output channels per subgroup: the broadcasts below are written out
const uint WINDOW = (PIXELS - 1) * STRIDE_W + (KERNEL_W - 1) * DILATION_W + 1;

#include "include/conv2d_interface.glsl"

// Adds channel j's weight (loaded by lane j) times the window at kernel column kw to the
// channel's sums (a macro: subgroupBroadcast takes a constant lane).
#define TAP(j)                                                                          \
  {                                                                                     \
    const float weight = subgroupBroadcast(lane_weight, j);                             \
    [[unroll]] for (uint q = 0; q < PIXELS; ++q)                                        \
      acc[j * PIXELS + q] += window[q * STRIDE_W + kw * DILATION_W] * weight;           \
  }

void main() {
  const uint tiles_per_row = (p.out_width + PIXELS - 1) / PIXELS;
  const uint tile_count = tiles_per_row * p.out_height;
  const uint tile = min(gl_GlobalInvocationID.x, tile_count - 1);
  const uint n = gl_GlobalInvocationID.z;
  const uint in_per_group = p.in_channels / p.groups;
  const uint out_per_group = p.out_channels / p.groups;
  const uint blocks_per_group = (out_per_group + CHANNELS - 1) / CHANNELS;
  const uint group = gl_GlobalInvocationID.y / blocks_per_group;
  const uint first_in_group = (gl_GlobalInvocationID.y % blocks_per_group) * CHANNELS;
  const uint oc0 = group * out_per_group + first_in_group;
  const uint count = min(CHANNELS, out_per_group - first_in_group);
  // The channel whose weights this lane loads; lanes past `count` repeat the last one.
  const uint lane_channel = oc0 + min(gl_SubgroupInvocationID % CHANNELS, count - 1);

  const int oh = int(tile / tiles_per_row);
  const int ow0 = int((tile % tiles_per_row) * PIXELS);
  const int ih0 = oh * int(p.stride_h) - int(p.pad_top);
  const int iw0 = ow0 * int(STRIDE_W) - int(p.pad_left);
  const uint kernel_size = p.kernel_h * KERNEL_W;

  float acc[CHANNELS * PIXELS];
  [[unroll]] for (uint j = 0; j < CHANNELS * PIXELS; ++j) acc[j] = 0.0;
  float window[WINDOW];

  for (uint ic = 0; ic < in_per_group; ++ic) {
    const uint in_base = (n * p.in_channels + group * in_per_group + ic) * p.in_height * p.in_width;
    const uint w_base = (lane_channel * in_per_group + ic) * kernel_size;
    for (uint kh = 0; kh < p.kernel_h; ++kh) {
      const int ih = ih0 + int(kh * p.dilation_h);
      const bool row_inside = ih >= 0 && ih < int(p.in_height);
      const uint row = in_base + uint(clamp(ih, 0, int(p.in_height) - 1)) * p.in_width;
      [[unroll]] for (uint t = 0; t < WINDOW; ++t) {
        // Padding reads a clamped (valid) address and counts as zero: no divergent branch.
        const int iw = iw0 + int(t);
        const float v = float(x[row + uint(clamp(iw, 0, int(p.in_width) - 1))]);
        window[t] = (row_inside && iw >= 0 && iw < int(p.in_width)) ? v : 0.0;
      }
      [[unroll]] for (uint kw = 0; kw < KERNEL_W; ++kw) {
        const float lane_weight = float(w[w_base + kh * KERNEL_W + kw]);
        TAP(0) TAP(1) TAP(2) TAP(3) TAP(4) TAP(5) TAP(6) TAP(7)
      }
    }
  }

  if (gl_GlobalInvocationID.x >= tile_count) return;
  const uint out_pixels = p.out_height * p.out_width;
  [[unroll]] for (uint j = 0; j < CHANNELS; ++j) {
    if (j >= count) break;
    const uint out_base = (n * p.out_channels + oc0 + j) * out_pixels + uint(oh) * p.out_width;
    [[unroll]] for (uint q = 0; q < PIXELS; ++q) {
      if (uint(ow0) + q >= p.out_width) break;
      float value = acc[j * PIXELS + q] + b[oc0 + j];
      if (RELU) value = max(value, 0.0);
      y[out_base + uint(ow0) + q] = act_t(value);
    }
  }
}
