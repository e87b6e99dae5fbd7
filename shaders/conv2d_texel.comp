#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
#include "include/storage_types.glsl"
// 2-D convolution as conv2d.comp computes it (NCHW fp32 activations, bias, fused ReLU,
// grouped, strided, padded, dilated), with both operands read through uniform texel
// buffers. On a CPU driver (lavapipe 22.3) a storage-buffer load is a loop over the SIMD
// lanes with a branch per lane, where a texel fetch is one vector gather: the operands
// this kernel reads per multiply-add cost a fraction of conv2d_subgroup.comp's, and it
// needs no subgroup operations at all, so it runs on any device with texel buffers.
//
// Register tile: CHANNEL_VECS x 4 output channels, the same for the whole workgroup (its
// weights are lane-uniform fetches), x PIXELS neighbouring pixels of one output row per
// invocation (a sliding window of the input row, fetched once per kernel row).
//
// Weights are re-packed once when the layer is built (Conv2dLayer::pack_texel_weights):
// RGBA32F texels [block][ic][kh][kw][CHANNEL_VECS], a block being CHANNEL_VECS x 4
// consecutive output channels of one group, zero past the group's last channel.
//
// Grid: x = blocks of output tiles, y = channel blocks (never straddling a group),
// z = batch.

// Specialisation constants (ids 0-2 are the local size).
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const bool RELU = false;        // fused max(0, y)
layout(constant_id = 4) const uint PIXELS = 8;          // neighbouring output pixels of a row
layout(constant_id = 5) const uint CHANNEL_VECS = 2;    // output channels / 4 per invocation
layout(constant_id = 6) const uint KERNEL_H = 3;
layout(constant_id = 7) const uint KERNEL_W = 3;
layout(constant_id = 8) const uint STRIDE_W = 1;
layout(constant_id = 9) const uint DILATION_W = 1;
layout(constant_id = 10) const uint IN_PER_GROUP = 1;   // input channels of a group
const uint WINDOW = (PIXELS - 1) * STRIDE_W + (KERNEL_W - 1) * DILATION_W + 1;
const uint TAPS = KERNEL_H * KERNEL_W;
const bool UNROLL_ROWS = TAPS <= 25;

layout(push_constant) uniform Params {
  uint batch, in_channels, in_height, in_width;
  uint out_channels, out_height, out_width;
  uint stride_h, pad_top, pad_left, dilation_h;
  uint groups;
} p;

layout(set = 0, binding = 0) uniform textureBuffer x;  // R32F (R16F: fp16 activations), NCHW
layout(set = 0, binding = 1) uniform textureBuffer w;  // RGBA32F (RGBA16F: fp16 weights), packed as above
layout(set = 0, binding = 2) readonly restrict buffer Bias { float b[]; };
layout(set = 0, binding = 3) writeonly restrict buffer Output { act_t y[]; };

// The register tile: module scope, so that the kernel-row function below adds to it.
vec4 acc[CHANNEL_VECS * PIXELS];

// Adds one kernel row (input row `row`, zero where `row_inside` is false) of one input
// channel to the tile; `w_index` walks the packed weights.
void accumulate_row(int row, bool row_inside, int iw0, inout int w_index) {
  float window[WINDOW];
  [[unroll]] for (uint t = 0; t < WINDOW; ++t) {
    // Padding fetches a clamped (valid) texel and counts as zero: no divergent branch.
    const int iw = iw0 + int(t);
    const float v = texelFetch(x, row + clamp(iw, 0, int(p.in_width) - 1)).r;
    window[t] = (row_inside && iw >= 0 && iw < int(p.in_width)) ? v : 0.0;
  }
  [[unroll]] for (uint kw = 0; kw < KERNEL_W; ++kw) {
    [[unroll]] for (uint c = 0; c < CHANNEL_VECS; ++c) {
      const vec4 weight = texelFetch(w, w_index + int(c));
      [[unroll]] for (uint q = 0; q < PIXELS; ++q)
        acc[c * PIXELS + q] += window[q * STRIDE_W + kw * DILATION_W] * weight;
    }
    w_index += int(CHANNEL_VECS);
  }
}

void main() {
  const uint tiles_per_row = (p.out_width + PIXELS - 1) / PIXELS;
  const uint tile = gl_GlobalInvocationID.x;
  const uint n = gl_GlobalInvocationID.z;
  const uint out_per_group = p.out_channels / p.groups;
  const uint block_channels = CHANNEL_VECS * 4;
  const uint blocks_per_group = (out_per_group + block_channels - 1) / block_channels;
  const uint block = gl_GlobalInvocationID.y;
  const uint group = block / blocks_per_group;
  if (tile >= tiles_per_row * p.out_height || group >= p.groups) return;
  const uint first_in_group = (block % blocks_per_group) * block_channels;
  const uint oc0 = group * out_per_group + first_in_group;
  const uint count = min(block_channels, out_per_group - first_in_group);

  const int oh = int(tile / tiles_per_row);
  const int ow0 = int((tile % tiles_per_row) * PIXELS);
  const int ih0 = oh * int(p.stride_h) - int(p.pad_top);
  const int iw0 = ow0 * int(STRIDE_W) - int(p.pad_left);

  [[unroll]] for (uint j = 0; j < CHANNEL_VECS * PIXELS; ++j) acc[j] = vec4(0.0);

  int in_base = int((n * p.in_channels + group * IN_PER_GROUP) * p.in_height * p.in_width);
  int w_index = int(block * IN_PER_GROUP * TAPS * CHANNEL_VECS);
  for (uint ic = 0; ic < IN_PER_GROUP; ++ic) {
    // Kernel rows unrolled for small kernels; a large one (conv1's 11x11) unrolled whole
    // ran 1.5x slower on lavapipe 22.3 (code size), and a small one rolled 1.4x slower.
    if (UNROLL_ROWS) {
      [[unroll]] for (uint kh = 0; kh < KERNEL_H; ++kh) {
        const int ih = ih0 + int(kh * p.dilation_h);
        accumulate_row(in_base + clamp(ih, 0, int(p.in_height) - 1) * int(p.in_width),
                       ih >= 0 && ih < int(p.in_height), iw0, w_index);
      }
    } else {
      [[dont_unroll]] for (uint kh = 0; kh < KERNEL_H; ++kh) {
        const int ih = ih0 + int(kh * p.dilation_h);
        accumulate_row(in_base + clamp(ih, 0, int(p.in_height) - 1) * int(p.in_width),
                       ih >= 0 && ih < int(p.in_height), iw0, w_index);
      }
    }
    in_base += int(p.in_height * p.in_width);
  }

  const uint out_pixels = p.out_height * p.out_width;
  [[unroll]] for (uint c = 0; c < CHANNEL_VECS; ++c) {
    [[unroll]] for (uint k = 0; k < 4; ++k) {
      const uint j = c * 4 + k;
      if (j >= count) break;
      const uint out_base = (n * p.out_channels + oc0 + j) * out_pixels + uint(oh) * p.out_width + uint(ow0);
      const float bias = b[oc0 + j];
      [[unroll]] for (uint q = 0; q < PIXELS; ++q) {
        if (uint(ow0) + q >= p.out_width) break;
        float value = acc[c * PIXELS + q][k] + bias;
        if (RELU) value = max(value, 0.0);
        y[out_base + q] = act_t(value);
      }
    }
  }
}
