#pragma once
// One op at one input shape: what the per-layer tests, benchmarks and `vkservo smoke`
// run. paper_op_cases() lists every layer shape of the paper's Siamese network at
// 227x227 (CaffeNet arm, 1x1 reduction 256 -> 96, fc6 on the 2 x 3456 concatenated
// features, fc7 and the head down to the 7-float pose).
#include <string>
#include <variant>
#include <vector>

#include "vkservo/network/op_params.hpp"
#include "vkservo/network/shape.hpp"

namespace vkservo::network {

using OpParams = std::variant<Conv2dParams, MaxPool2dParams, LrnParams, DenseParams>;

struct OpCase {
  std::string name;
  Shape4 input;
  OpParams params;
  uint32_t in_features() const { return static_cast<uint32_t>(input.features()); }
};

// `arm_batch` is the batch of the arm layers (2: both images at once); the head runs
// at `head_batch` pairs.
std::vector<OpCase> paper_op_cases(uint32_t arm_batch = 2, uint32_t head_batch = 1);

std::string op_kind(const OpParams& params);
// The output shape of an op for an input shape (0 sizes when a window does not fit);
// the layers add the checks against their weights.
Shape4 output_shape(const OpParams& params, const Shape4& input);
// Useful arithmetic of an op (2 per multiply-add; 0 for pooling and LRN) and the bytes it
// must move at least (input, output and weights once), from its shape alone.
double op_flops(const OpCase& op);
uint64_t op_bytes(const OpCase& op);

}  // namespace vkservo::network
