#version 450
#extension GL_GOOGLE_include_directive : require
#include "include/storage_types.glsl"
// Dense (fully connected) layer, y[b][o] = sum_i W[o][i] x[b][i] + bias[o], for a batch
// of BATCH rows, with an optional fused ReLU. W is [out][in] row-major (PyTorch Linear /
// ONNX Gemm with transB = 1).
//
// A workgroup reduces ROWS output rows at a time: its invocations stride over the input
// (coalesced weight reads, each x value reused for ROWS rows), then one shared-memory
// tree sums the partials of all ROWS x BATCH dot products, so the barriers are paid once
// per ROWS rows. Large weights are split by rows into chunks that each fit
// maxStorageBufferRange; a dispatch covers rows [row_begin, row_begin + row_count) and
// binds only that chunk of W.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint BATCH = 1;   // rows of x, 1 to 4
layout(constant_id = 4) const bool RELU = false;
layout(constant_id = 5) const uint ROWS = 4;    // output rows per workgroup pass

layout(push_constant) uniform Params {
  uint in_features, out_features, row_begin, row_count;
} p;

layout(set = 0, binding = 0) readonly restrict buffer Input { act_t x[]; };
layout(set = 0, binding = 1) readonly restrict buffer Weight { weight_t w[]; };
layout(set = 0, binding = 2) readonly restrict buffer Bias { float b[]; };
layout(set = 0, binding = 3) writeonly restrict buffer Output { act_t y[]; };

// The local size must be a power of two (the host checks it).
shared float partial[ROWS * BATCH * gl_WorkGroupSize.x];

void main() {
  const uint lane = gl_LocalInvocationID.x;
  const uint lanes = gl_WorkGroupSize.x;
  for (uint first = gl_WorkGroupID.x * ROWS; first < p.row_count; first += gl_NumWorkGroups.x * ROWS) {
    float acc[ROWS * BATCH];
    for (uint k = 0; k < ROWS * BATCH; ++k) acc[k] = 0.0;
    // Rows past the end re-read the last row; their sums are never stored.
    uint w_base[ROWS];
    for (uint r = 0; r < ROWS; ++r) w_base[r] = min(first + r, p.row_count - 1) * p.in_features;
    for (uint i = lane; i < p.in_features; i += lanes) {
      float xs[BATCH];
      for (uint s = 0; s < BATCH; ++s) xs[s] = float(x[s * p.in_features + i]);
      for (uint r = 0; r < ROWS; ++r) {
        const float weight = float(w[w_base[r] + i]);
        for (uint s = 0; s < BATCH; ++s) acc[r * BATCH + s] += weight * xs[s];
      }
    }
    for (uint k = 0; k < ROWS * BATCH; ++k) partial[k * lanes + lane] = acc[k];
    barrier();
    for (uint stride = lanes / 2; stride > 0; stride /= 2) {
      if (lane < stride) {
        for (uint k = 0; k < ROWS * BATCH; ++k) partial[k * lanes + lane] += partial[k * lanes + lane + stride];
      }
      barrier();
    }
    if (lane < ROWS * BATCH) {
      const uint r = lane / BATCH, s = lane % BATCH;
      if (first + r < p.row_count) {
        const uint o = p.row_begin + first + r;
        float v = partial[lane * lanes] + b[o];
        if (RELU) v = max(v, 0.0);
        y[s * p.out_features + o] = act_t(v);
      }
    }
    barrier();  // partial[] is reused by the next rows
  }
}
