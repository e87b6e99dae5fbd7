// The body of lrn.comp and lrn_texel.comp, which differ only in how they read
// their input: each defines `float load_input(uint index)` before including this.
layout(push_constant) uniform Params {
  uint elements;  // batch * channels * height * width
  uint channels;
  uint plane;     // height * width
  uint size;
  float alpha, beta, bias;
} p;

layout(set = 0, binding = 1) writeonly restrict buffer Output { float y[]; };

#include "include/linear_index.glsl"

void main() {
  const uint index = linear_invocation_index();
  if (index >= p.elements) return;
  const int c = int((index / p.plane) % p.channels);
  const uint plane_offset = index - uint(c) * p.plane;  // element at channel 0
  const int first = max(0, c - int((p.size - 1) / 2));
  const int last = min(int(p.channels) - 1, c + int(p.size / 2));
  float sum = 0.0;
  for (int i = first; i <= last; ++i) {
    const float v = load_input(plane_offset + uint(i) * p.plane);
    sum += v * v;
  }
  y[index] = load_input(index) * pow(p.bias + p.alpha / float(p.size) * sum, -p.beta);
}
