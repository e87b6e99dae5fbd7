#version 450
// Dense (fully connected) layer, y[b][o] = sum_i W[o][i] x[b][i] + bias[o], for a batch
// of BATCH rows, with an optional fused ReLU. W is [out][in] row-major (PyTorch Linear /
// ONNX Gemm with transB = 1).
//
// One workgroup reduces one output row at a time: the invocations stride over the input
// (coalesced weight reads), then a shared-memory tree sums their partials. Large weights
// are split by rows into chunks that each fit maxStorageBufferRange; a dispatch covers
// rows [row_begin, row_begin + row_count) and binds only that chunk of W.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint BATCH = 1;   // rows of x, 1 to 4
layout(constant_id = 4) const bool RELU = false;

layout(push_constant) uniform Params {
  uint in_features, out_features, row_begin, row_count;
} p;

layout(set = 0, binding = 0) readonly restrict buffer Input { float x[]; };
layout(set = 0, binding = 1) readonly restrict buffer Weight { float w[]; };
layout(set = 0, binding = 2) readonly restrict buffer Bias { float b[]; };
layout(set = 0, binding = 3) writeonly restrict buffer Output { float y[]; };

// The local size must be a power of two (the host checks it).
shared float partial[gl_WorkGroupSize.x * BATCH];

void main() {
  const uint lane = gl_LocalInvocationID.x;
  const uint lanes = gl_WorkGroupSize.x;
  for (uint row = gl_WorkGroupID.x; row < p.row_count; row += gl_NumWorkGroups.x) {
    float acc[BATCH];
    for (uint s = 0; s < BATCH; ++s) acc[s] = 0.0;
    const uint w_base = row * p.in_features;
    for (uint i = lane; i < p.in_features; i += lanes) {
      const float weight = w[w_base + i];
      for (uint s = 0; s < BATCH; ++s) acc[s] += weight * x[s * p.in_features + i];
    }
    for (uint s = 0; s < BATCH; ++s) partial[s * lanes + lane] = acc[s];
    barrier();
    for (uint stride = lanes / 2; stride > 0; stride /= 2) {
      if (lane < stride) {
        for (uint s = 0; s < BATCH; ++s) partial[s * lanes + lane] += partial[s * lanes + lane + stride];
      }
      barrier();
    }
    if (lane == 0) {
      const uint o = p.row_begin + row;
      for (uint s = 0; s < BATCH; ++s) {
        float v = partial[s * lanes] + b[o];
        if (RELU) v = max(v, 0.0);
        y[s * p.out_features + o] = v;
      }
    }
    barrier();  // partial[] is reused by the next row
  }
}
