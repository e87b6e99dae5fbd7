// The body of lrn.comp and lrn_texel.comp, which differ only in how they read
// their input: each defines `float load_input(uint index)` before including this.
//
// Each invocation normalises RUN consecutive channels of one pixel: their windows overlap,
// so it reads RUN + SIZE - 1 inputs where one channel per invocation read RUN x SIZE.
// beta = 0.75 (every CaffeNet/AlexNet LRN) takes s^-0.75 = rsqrt(s) * sqrt(rsqrt(s)): two
// native vector instructions where pow() is a log2 and an exp2 on a CPU driver.
layout(constant_id = 3) const uint SIZE = 5;    // the window, at most 63 (LrnLayer checks)
layout(constant_id = 4) const uint RUN = 4;     // channels per invocation
layout(constant_id = 5) const bool BETA_THREE_QUARTERS = true;
const int BEFORE = int(SIZE - 1) / 2;           // channels of the window before c; SIZE / 2 after

layout(push_constant) uniform Params {
  uint invocations;  // batch * ceil(channels / RUN) * plane
  uint channels;
  uint plane;        // height * width
  float alpha_over_size, beta, bias;
} p;

layout(set = 0, binding = 1) writeonly restrict buffer Output { act_t y[]; };

#include "include/linear_index.glsl"

void main() {
  const uint index = linear_invocation_index();
  if (index >= p.invocations) return;
  const uint pixel = index % p.plane;
  const uint blocks = (p.channels + RUN - 1) / RUN;
  const uint block = (index / p.plane) % blocks;
  const uint n = index / p.plane / blocks;
  const uint base = n * p.channels * p.plane + pixel;
  const int c0 = int(block * RUN);

  float x[RUN + SIZE - 1];  // channels c0 - BEFORE ..., zero outside
  [[unroll]] for (uint t = 0; t < RUN + SIZE - 1; ++t) {
    const int c = c0 - BEFORE + int(t);
    const float v = load_input(base + uint(clamp(c, 0, int(p.channels) - 1)) * p.plane);
    x[t] = (c >= 0 && c < int(p.channels)) ? v : 0.0;
  }
  [[unroll]] for (uint r = 0; r < RUN; ++r) {
    const uint c = uint(c0) + r;
    if (c >= p.channels) break;
    float sum = 0.0;
    [[unroll]] for (uint j = 0; j < SIZE; ++j) sum += x[r + j] * x[r + j];
    const float s = p.bias + p.alpha_over_size * sum;
    float scale;
    if (BETA_THREE_QUARTERS) {
      const float r2 = inversesqrt(s);
      scale = r2 * sqrt(r2);
    } else {
      scale = pow(s, -p.beta);
    }
    y[base + c * p.plane] = act_t(x[r + uint(BEFORE)] * scale);
  }
}
