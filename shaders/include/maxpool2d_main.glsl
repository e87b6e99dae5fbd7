// The body of maxpool2d.comp and maxpool2d_texel.comp, which differ only in how they read
// their input: each defines `float load_input(uint index)` before including this.
layout(push_constant) uniform Params {
  uint planes;  // batch * channels
  uint in_height, in_width, out_height, out_width;
  uint kernel_h, kernel_w, stride_h, stride_w, pad_top, pad_left;
} p;

layout(set = 0, binding = 1) writeonly restrict buffer Output { float y[]; };

#include "include/linear_index.glsl"

void main() {
  const uint index = linear_invocation_index();
  const uint out_pixels = p.out_height * p.out_width;
  if (index >= p.planes * out_pixels) return;
  const uint plane = index / out_pixels;
  const int oh = int((index % out_pixels) / p.out_width);
  const int ow = int(index % p.out_width);
  const uint base = plane * p.in_height * p.in_width;

  // The host guarantees every window overlaps the input, so `best` is always replaced.
  float best = uintBitsToFloat(0xff800000u);  // -infinity
  for (uint kh = 0; kh < p.kernel_h; ++kh) {
    const int ih = oh * int(p.stride_h) - int(p.pad_top) + int(kh);
    if (ih < 0 || ih >= int(p.in_height)) continue;
    for (uint kw = 0; kw < p.kernel_w; ++kw) {
      const int iw = ow * int(p.stride_w) - int(p.pad_left) + int(kw);
      if (iw < 0 || iw >= int(p.in_width)) continue;
      best = max(best, load_input(base + uint(ih) * p.in_width + uint(iw)));
    }
  }
  y[index] = best;
}
