#version 450
// LRN across channels followed by max pooling, in one pass: y = maxpool(lrn(x)), as
// lrn_texel.comp then maxpool2d_texel.comp compute them, without writing the LRN's output
// (the size of the conv before it) or a second dispatch. Each invocation pools RUN
// consecutive channels of one output pixel: at each window position it reads the
// RUN + SIZE - 1 channels the RUN normalisations need, normalises, and keeps the largest.
// An input pixel under several windows is normalised once per window (~2.25x for 3x3 of
// stride 2): arithmetic traded for the pass the unfused pair makes over memory.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
#include "include/storage_types.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint SIZE = 5;   // the LRN window, at most 63
layout(constant_id = 4) const uint RUN = 4;    // channels per invocation
layout(constant_id = 5) const bool BETA_THREE_QUARTERS = true;
layout(constant_id = 6) const uint KERNEL_H = 3;  // the pooling window, at most 7 x 7 (unrolled)
layout(constant_id = 7) const uint KERNEL_W = 3;
const int BEFORE = int(SIZE - 1) / 2;

layout(push_constant) uniform Params {
  uint invocations;  // batch * ceil(channels / RUN) * out_height * out_width
  uint channels, in_height, in_width, out_height, out_width;
  uint stride_h, stride_w, pad_top, pad_left;
  float alpha_over_size, beta, bias;
} p;

layout(set = 0, binding = 0) uniform textureBuffer x;  // R32F (R16F: fp16 activations), NCHW
layout(set = 0, binding = 1) writeonly restrict buffer Output { act_t y[]; };

#include "include/linear_index.glsl"

void main() {
  const uint index = linear_invocation_index();
  if (index >= p.invocations) return;
  const uint out_plane = p.out_height * p.out_width, in_plane = p.in_height * p.in_width;
  const uint out_pixel = index % out_plane;
  const uint blocks = (p.channels + RUN - 1) / RUN;
  const uint block = (index / out_plane) % blocks;
  const uint n = index / out_plane / blocks;
  const int c0 = int(block * RUN);
  const int oh = int(out_pixel / p.out_width), ow = int(out_pixel % p.out_width);
  const int ih0 = oh * int(p.stride_h) - int(p.pad_top), iw0 = ow * int(p.stride_w) - int(p.pad_left);
  const uint base = n * p.channels * in_plane;

  float best[RUN];
  [[unroll]] for (uint r = 0; r < RUN; ++r) best[r] = uintBitsToFloat(0xff800000u);  // -infinity
  [[unroll]] for (uint kh = 0; kh < KERNEL_H; ++kh) {
    [[unroll]] for (uint kw = 0; kw < KERNEL_W; ++kw) {
      // A position outside the input is skipped (the host guarantees each window overlaps it);
      // it reads a clamped, valid pixel and is not counted, so no lane branches.
      const int ih = ih0 + int(kh), iw = iw0 + int(kw);
      const bool inside = ih >= 0 && ih < int(p.in_height) && iw >= 0 && iw < int(p.in_width);
      const uint pixel = uint(clamp(ih, 0, int(p.in_height) - 1)) * p.in_width + uint(clamp(iw, 0, int(p.in_width) - 1));
      float v[RUN + SIZE - 1];  // channels c0 - BEFORE ..., zero outside
      [[unroll]] for (uint t = 0; t < RUN + SIZE - 1; ++t) {
        const int c = c0 - BEFORE + int(t);
        const float value = texelFetch(x, int(base + uint(clamp(c, 0, int(p.channels) - 1)) * in_plane + pixel)).r;
        v[t] = (c >= 0 && c < int(p.channels)) ? value : 0.0;
      }
      [[unroll]] for (uint r = 0; r < RUN; ++r) {
        float sum = 0.0;
        [[unroll]] for (uint j = 0; j < SIZE; ++j) sum += v[r + j] * v[r + j];
        const float s = p.bias + p.alpha_over_size * sum;
        float scale;
        if (BETA_THREE_QUARTERS) {
          const float r2 = inversesqrt(s);
          scale = r2 * sqrt(r2);
        } else {
          scale = pow(s, -p.beta);
        }
        best[r] = inside ? max(best[r], v[r + uint(BEFORE)] * scale) : best[r];
      }
    }
  }
  [[unroll]] for (uint r = 0; r < RUN; ++r) {
    const uint c = uint(c0) + r;
    if (c >= p.channels) break;
    y[(n * p.channels + c) * out_plane + out_pixel] = act_t(best[r]);
  }
}
