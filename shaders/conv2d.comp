#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "include/storage_types.glsl"
// 2-D convolution, NCHW fp32, weights [C_out][C_in / groups][KH][KW], with bias and an
// optional fused ReLU. Covers strided, padded (asymmetric), dilated and grouped
// convolutions, and 1x1 channel reductions.
//
// Grid: x = blocks of output tiles (a tile: PIXELS_PER_INVOCATION neighbouring pixels of
// one output row), y = blocks of OC_PER_INVOCATION output channels (never straddling a
// group), z = batch. Each invocation accumulates an OC x PIXELS register tile, so every
// input value loaded serves OC channels and every weight PIXELS pixels: on a CPU driver
// (lavapipe) loads, not arithmetic, bound a direct convolution. All invocations of a
// workgroup share their output channels, so the weight reads are uniform.

// Specialisation constants (ids 0-2 are the local size).
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint OC_PER_INVOCATION = 4;     // output channels per invocation
layout(constant_id = 4) const bool RELU = false;              // fused max(0, y)
layout(constant_id = 5) const uint PIXELS_PER_INVOCATION = 4;  // neighbouring output pixels of a row

#include "include/conv2d_interface.glsl"

void main() {
  const uint tiles_per_row = (p.out_width + PIXELS_PER_INVOCATION - 1) / PIXELS_PER_INVOCATION;
  const uint tile = gl_GlobalInvocationID.x;
  const uint n = gl_GlobalInvocationID.z;
  const uint in_per_group = p.in_channels / p.groups;
  const uint out_per_group = p.out_channels / p.groups;
  const uint blocks_per_group = (out_per_group + OC_PER_INVOCATION - 1) / OC_PER_INVOCATION;
  const uint group = gl_GlobalInvocationID.y / blocks_per_group;
  const uint first_in_group = (gl_GlobalInvocationID.y % blocks_per_group) * OC_PER_INVOCATION;
  if (tile >= tiles_per_row * p.out_height || n >= p.batch || group >= p.groups) return;
  const uint oc0 = group * out_per_group + first_in_group;
  const uint count = min(OC_PER_INVOCATION, out_per_group - first_in_group);

  const int oh = int(tile / tiles_per_row);
  const int ow0 = int((tile % tiles_per_row) * PIXELS_PER_INVOCATION);
  const int ih0 = oh * int(p.stride_h) - int(p.pad_top);
  const int iw0 = ow0 * int(p.stride_w) - int(p.pad_left);
  const uint kernel_size = p.kernel_h * p.kernel_w;

  float acc[OC_PER_INVOCATION * PIXELS_PER_INVOCATION];
  [[unroll]] for (uint j = 0; j < OC_PER_INVOCATION * PIXELS_PER_INVOCATION; ++j) acc[j] = 0.0;

  for (uint ic = 0; ic < in_per_group; ++ic) {
    const uint in_base = (n * p.in_channels + group * in_per_group + ic) * p.in_height * p.in_width;
    const uint w_base = (oc0 * in_per_group + ic) * kernel_size;
    for (uint kh = 0; kh < p.kernel_h; ++kh) {
      const int ih = ih0 + int(kh * p.dilation_h);
      if (ih < 0 || ih >= int(p.in_height)) continue;  // the same row for the whole tile
      const uint row = in_base + uint(ih) * p.in_width;
      for (uint kw = 0; kw < p.kernel_w; ++kw) {
        float v[PIXELS_PER_INVOCATION];
        [[unroll]] for (uint q = 0; q < PIXELS_PER_INVOCATION; ++q) {
          // Padding reads a clamped (valid) address and counts as zero: no divergent branch.
          const int iw = iw0 + int(q * p.stride_w + kw * p.dilation_w);
          const bool inside = iw >= 0 && iw < int(p.in_width);
          v[q] = inside ? float(x[row + uint(clamp(iw, 0, int(p.in_width) - 1))]) : 0.0;
        }
        const uint k = kh * p.kernel_w + kw;
        [[unroll]] for (uint j = 0; j < OC_PER_INVOCATION; ++j) {
          // Channels past `count` re-read the last valid row; their sums are dropped.
          const float weight = float(w[w_base + min(j, count - 1) * in_per_group * kernel_size + k]);
          [[unroll]] for (uint q = 0; q < PIXELS_PER_INVOCATION; ++q) acc[j * PIXELS_PER_INVOCATION + q] += v[q] * weight;
        }
      }
    }
  }

  const uint out_pixels = p.out_height * p.out_width;
  [[unroll]] for (uint j = 0; j < OC_PER_INVOCATION; ++j) {
    if (j >= count) break;
    const uint out_base = (n * p.out_channels + oc0 + j) * out_pixels + uint(oh) * p.out_width;
    [[unroll]] for (uint q = 0; q < PIXELS_PER_INVOCATION; ++q) {
      if (uint(ow0) + q >= p.out_width) break;
      float value = acc[j * PIXELS_PER_INVOCATION + q] + b[oc0 + j];
      if (RELU) value = max(value, 0.0);
      y[out_base + uint(ow0) + q] = act_t(value);
    }
  }
}
