// The body of maxpool2d.comp and maxpool2d_texel.comp, which differ only in how they read
// their input: each defines `float load_input(uint index)` before including this.
//
// The window is a specialisation constant, unrolled up to 49 taps, and padding is a
// select on a clamped (valid) load rather than a branch: a CPU driver runs 8 lanes as one
// vector, where per-lane `continue`s over a window read from push constants became masked
// loops (pool1 at 2% of the device's roofline).
layout(constant_id = 3) const uint KERNEL_H = 3;
layout(constant_id = 4) const uint KERNEL_W = 3;
const bool UNROLL = KERNEL_H * KERNEL_W <= 49;

layout(push_constant) uniform Params {
  uint planes;  // batch * channels
  uint in_height, in_width, out_height, out_width;
  uint stride_h, stride_w, pad_top, pad_left;
} p;

layout(set = 0, binding = 1) writeonly restrict buffer Output { act_t y[]; };

#include "include/linear_index.glsl"

// The window's row `ih` (skipped when outside) folded into `best`.
float fold_row(float best, uint base, int ih, int iw0) {
  const bool row_inside = ih >= 0 && ih < int(p.in_height);
  const uint row = base + uint(clamp(ih, 0, int(p.in_height) - 1)) * p.in_width;
  if (UNROLL) {
    [[unroll]] for (uint kw = 0; kw < KERNEL_W; ++kw) {
      const int iw = iw0 + int(kw);
      const float v = load_input(row + uint(clamp(iw, 0, int(p.in_width) - 1)));
      best = (row_inside && iw >= 0 && iw < int(p.in_width)) ? max(best, v) : best;
    }
  } else {
    for (uint kw = 0; kw < KERNEL_W; ++kw) {
      const int iw = iw0 + int(kw);
      const float v = load_input(row + uint(clamp(iw, 0, int(p.in_width) - 1)));
      best = (row_inside && iw >= 0 && iw < int(p.in_width)) ? max(best, v) : best;
    }
  }
  return best;
}

void main() {
  const uint index = linear_invocation_index();
  const uint out_pixels = p.out_height * p.out_width;
  if (index >= p.planes * out_pixels) return;
  const uint plane = index / out_pixels;
  const int oh = int((index % out_pixels) / p.out_width);
  const int ow = int(index % p.out_width);
  const uint base = plane * p.in_height * p.in_width;
  const int ih0 = oh * int(p.stride_h) - int(p.pad_top), iw0 = ow * int(p.stride_w) - int(p.pad_left);

  // The host guarantees every window overlaps the input, so `best` is always replaced.
  float best = uintBitsToFloat(0xff800000u);  // -infinity
  if (UNROLL) {
    [[unroll]] for (uint kh = 0; kh < KERNEL_H; ++kh) best = fold_row(best, base, ih0 + int(kh), iw0);
  } else {
    for (uint kh = 0; kh < KERNEL_H; ++kh) best = fold_row(best, base, ih0 + int(kh), iw0);
  }
  y[index] = act_t(best);
}
