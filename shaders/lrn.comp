#version 450
// Local response normalisation across channels, NCHW fp32, as ONNX and Caffe define it:
//   y = x / (bias + alpha / size * sum_{window} x^2) ^ beta
// with the window [c - floor((size-1)/2), c + ceil((size-1)/2)] clipped to the channels.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(push_constant) uniform Params {
  uint elements;  // batch * channels * height * width
  uint channels;
  uint plane;     // height * width
  uint size;
  float alpha, beta, bias;
} p;

layout(set = 0, binding = 0) readonly restrict buffer Input { float x[]; };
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
    const float v = x[plane_offset + uint(i) * p.plane];
    sum += v * v;
  }
  y[index] = x[index] * pow(p.bias + p.alpha / float(p.size) * sum, -p.beta);
}
