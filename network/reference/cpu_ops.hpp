#pragma once
// CPU reference of every op: plain loops that accumulate in double, written from the
// ONNX definitions independently of the shaders (shapes included). Each result carries,
// per element, the sum of the magnitudes of what was added up: the natural scale of
// fp32 rounding error, so comparisons stay meaningful where the result cancels to ~0.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "vkservo/network/op_params.hpp"
#include "vkservo/network/shape.hpp"

namespace vkservo::reference {

using network::Shape4;

struct Result {
  Shape4 shape;
  std::vector<double> value;
  std::vector<double> scale;  // >= |value|; the error of a float implementation is relative to it

  std::vector<float> as_float() const;
};

Result conv2d(const Shape4& input, std::span<const float> x, const network::Conv2dParams& params,
              std::span<const float> weight, std::span<const float> bias);
Result maxpool2d(const Shape4& input, std::span<const float> x, const network::MaxPool2dParams& params);
Result lrn(const Shape4& input, std::span<const float> x, const network::LrnParams& params);
// x is [n][in_features] (any 4-D shape flattened); weight [out][in].
Result dense(const Shape4& input, std::span<const float> x, const network::DenseParams& params,
             std::span<const float> weight, std::span<const float> bias);

struct Comparison {
  double max_error = 0;  // max over elements of |got - value| / scale
  size_t worst = 0;      // index of that element
  double worst_got = 0, worst_expected = 0;
  bool same_size = true;
  std::string str() const;
};
Comparison compare(const Result& expected, std::span<const float> got);

}  // namespace vkservo::reference
