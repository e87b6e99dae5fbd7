#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
#include "include/storage_types.glsl"
// Dense (fully connected) layer as dense.comp computes it, y[b][o] = sum_i W[o][i] x[b][i]
// + bias[o] for a batch of BATCH rows with an optional fused ReLU, for in_features a
// multiple of 4: one output row per invocation, both operands read through RGBA32F
// uniform texel buffers. At batch 1-2 a dense layer streams its weights once; on a CPU
// driver (lavapipe 22.3) a texel fetch is one vector gather where a storage-buffer load
// is a loop over the lanes, and this kernel needs no shared memory and no barrier.
//
// W is PyTorch's own [out][in] row-major layout seen as texels of 4 inputs. Large weights
// are split by rows into chunks that each fit one texel buffer (maxTexelBufferElements);
// a dispatch covers rows [row_begin, row_begin + row_count) and binds only that chunk.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint BATCH = 1;   // rows of x, 1 to 4
layout(constant_id = 4) const bool RELU = false;
layout(constant_id = 5) const uint IN_VECS = 1;  // in_features / 4
const uint UNROLL = 8;                           // texels of a row per loop trip

layout(push_constant) uniform Params {
  uint out_features, row_begin, row_count;
} p;

layout(set = 0, binding = 0) uniform textureBuffer x;  // RGBA32F (RGBA16F: fp16 activations), [BATCH][IN_VECS]
layout(set = 0, binding = 1) uniform textureBuffer w;  // RGBA32F (RGBA16F: fp16 weights), [row_count][IN_VECS]
layout(set = 0, binding = 2) readonly restrict buffer Bias { float b[]; };
layout(set = 0, binding = 3) writeonly restrict buffer Output { act_t y[]; };

void main() {
  const uint row = gl_GlobalInvocationID.x;
  if (row >= p.row_count) return;
  vec4 acc[BATCH];
  [[unroll]] for (uint s = 0; s < BATCH; ++s) acc[s] = vec4(0.0);
  const int row_base = int(row * IN_VECS);
  const uint whole = IN_VECS / UNROLL * UNROLL;
  for (uint i = 0; i < whole; i += UNROLL) {
    [[unroll]] for (uint u = 0; u < UNROLL; ++u) {
      const vec4 weight = texelFetch(w, row_base + int(i + u));
      [[unroll]] for (uint s = 0; s < BATCH; ++s) acc[s] += weight * texelFetch(x, int(s * IN_VECS + i + u));
    }
  }
  for (uint i = whole; i < IN_VECS; ++i) {
    const vec4 weight = texelFetch(w, row_base + int(i));
    [[unroll]] for (uint s = 0; s < BATCH; ++s) acc[s] += weight * texelFetch(x, int(s * IN_VECS + i));
  }
  const uint o = p.row_begin + row;
  const float bias = b[o];
  [[unroll]] for (uint s = 0; s < BATCH; ++s) {
    float v = acc[s].x + acc[s].y + acc[s].z + acc[s].w + bias;
    if (RELU) v = max(v, 0.0);
    y[s * p.out_features + o] = act_t(v);
  }
}
