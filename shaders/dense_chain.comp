#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_samplerless_texture_functions : require
#include "include/storage_types.glsl"
// A run of small dense layers in one dispatch, one workgroup: y = layer_L(... layer_1(x)),
// each layer y[b][o] = sum_i W[o][i] x[b][i] + bias[o] with an optional ReLU, as
// dense_texel.comp computes one. On lavapipe a dispatch costs ~100 us whatever it does
// (bench: roofline/dispatch), more than the head's last small layers compute: one
// dispatch for the tail instead of one per layer. The layers hand each other their
// activations in shared memory (fp32: at precision fp16 only the chain's input and output
// are rounded), with a barrier between layers.
//
// The shapes are specialization constants, so every loop bound and offset is a constant
// for the driver. W: each layer's [OUT][ceil(IN / 4)] RGBA texels (PyTorch's [out][in],
// zero-padded to a multiple of 4 inputs), layer after layer; biases likewise.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint BATCH = 1;     // rows of x, 1 to 4
layout(constant_id = 4) const uint LAYERS = 1;    // 1 to 8
layout(constant_id = 5) const uint MAX_VECS = 1;  // the widest layer input, in texels of 4
layout(constant_id = 6) const uint RELU_MASK = 0; // bit l: layer l has a ReLU
layout(constant_id = 10) const uint IN0 = 4;      // in features of layer 0 (a multiple of 4) ...
layout(constant_id = 11) const uint IN1 = 4;
layout(constant_id = 12) const uint IN2 = 4;
layout(constant_id = 13) const uint IN3 = 4;
layout(constant_id = 14) const uint IN4 = 4;
layout(constant_id = 15) const uint IN5 = 4;
layout(constant_id = 16) const uint IN6 = 4;
layout(constant_id = 17) const uint IN7 = 4;
layout(constant_id = 20) const uint OUT0 = 4;     // ... and out features
layout(constant_id = 21) const uint OUT1 = 4;
layout(constant_id = 22) const uint OUT2 = 4;
layout(constant_id = 23) const uint OUT3 = 4;
layout(constant_id = 24) const uint OUT4 = 4;
layout(constant_id = 25) const uint OUT5 = 4;
layout(constant_id = 26) const uint OUT6 = 4;
layout(constant_id = 27) const uint OUT7 = 4;
// Layer l's shape; l is a constant once the layer loop is unrolled, and so are these.
uint in_of(uint l) {
  return l == 0 ? IN0 : l == 1 ? IN1 : l == 2 ? IN2 : l == 3 ? IN3 : l == 4 ? IN4 : l == 5 ? IN5 : l == 6 ? IN6 : IN7;
}
uint out_of(uint l) {
  return l == 0 ? OUT0 : l == 1 ? OUT1 : l == 2 ? OUT2 : l == 3 ? OUT3 : l == 4 ? OUT4 : l == 5 ? OUT5 : l == 6 ? OUT6 : OUT7;
}

layout(set = 0, binding = 0) uniform textureBuffer x;  // RGBA32F (RGBA16F: fp16 activations), [BATCH][IN0 / 4]
layout(set = 0, binding = 1) uniform textureBuffer w;  // RGBA32F (RGBA16F: fp16 weights), every layer's
layout(set = 0, binding = 2) readonly restrict buffer Bias { float b[]; };
layout(set = 0, binding = 3) writeonly restrict buffer Output { act_t y[]; };  // [BATCH][OUT[LAYERS - 1]]

shared vec4 acts[2][BATCH * MAX_VECS];

void main() {
  const uint lane = gl_LocalInvocationID.x, lanes = gl_WorkGroupSize.x;
  for (uint i = lane; i < BATCH * (IN0 / 4); i += lanes)
    acts[0][i / (IN0 / 4) * MAX_VECS + i % (IN0 / 4)] = texelFetch(x, int(i));
  barrier();
  uint w_base = 0, b_base = 0;
  [[unroll]] for (uint l = 0; l < 8; ++l) {
    if (l < LAYERS) {
      const uint in_vecs = (in_of(l) + 3) / 4, outs = out_of(l), from = l % 2;
      const bool last = l + 1 == LAYERS, relu = ((RELU_MASK >> l) & 1u) != 0;
      // Rows up to a multiple of 4 are written (zero past OUT) so the next layer reads whole texels.
      const uint rows = last ? outs : (outs + 3) / 4 * 4;
      for (uint row = lane; row < rows; row += lanes) {
        vec4 acc[BATCH];
        [[unroll]] for (uint s = 0; s < BATCH; ++s) acc[s] = vec4(0.0);
        if (row < outs) {
          const int w_row = int(w_base + row * in_vecs);
          for (uint i = 0; i < in_vecs; ++i) {
            const vec4 weight = texelFetch(w, w_row + int(i));
            [[unroll]] for (uint s = 0; s < BATCH; ++s) acc[s] += weight * acts[from][s * MAX_VECS + i];
          }
        }
        [[unroll]] for (uint s = 0; s < BATCH; ++s) {
          float v = row < outs ? acc[s].x + acc[s].y + acc[s].z + acc[s].w + b[b_base + row] : 0.0;
          if (relu) v = max(v, 0.0);
          if (last) y[s * outs + row] = act_t(v);
          else acts[1 - from][s * MAX_VECS + row / 4][row % 4] = v;
        }
      }
      w_base += outs * in_vecs;
      b_base += outs;
      barrier();
    }
  }
}
