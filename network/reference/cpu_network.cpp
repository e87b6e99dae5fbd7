#include "cpu_network.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cpu_ops.hpp"

namespace vkservo::reference {
namespace {

Result apply(const network::LayerDesc& layer, const Shape4& shape, std::span<const float> x) {
  struct {
    const network::LayerDesc& layer;
    const Shape4& shape;
    std::span<const float> x;
    Result operator()(const network::Conv2dParams& p) const { return conv2d(shape, x, p, layer.weight, layer.bias); }
    Result operator()(const network::MaxPool2dParams& p) const { return maxpool2d(shape, x, p); }
    Result operator()(const network::LrnParams& p) const { return lrn(shape, x, p); }
    Result operator()(const network::DenseParams& p) const { return dense(shape, x, p, layer.weight, layer.bias); }
  } visitor{layer, shape, x};
  return std::visit(visitor, layer.params);
}

std::vector<float> run_arm(const network::NetworkDesc& desc, std::span<const float> image) {
  Shape4 shape = desc.image_shape(1);
  std::vector<float> x(image.begin(), image.end());
  for (const network::LayerDesc& layer : desc.arm) {
    Result r = apply(layer, shape, x);
    shape = r.shape;
    x = r.as_float();  // the device also stores fp32 between layers
  }
  return x;
}

}  // namespace

std::vector<double> run_network(const network::NetworkDesc& desc, std::span<const float> image_a,
                                std::span<const float> image_b) {
  std::vector<float> first = run_arm(desc, desc.features_b_first ? image_b : image_a);
  const std::vector<float> second = run_arm(desc, desc.features_b_first ? image_a : image_b);
  first.insert(first.end(), second.begin(), second.end());
  Shape4 shape{1, static_cast<uint32_t>(first.size()), 1, 1};
  std::vector<float> x = std::move(first);
  Result r;
  for (const network::LayerDesc& layer : desc.head) {
    r = apply(layer, shape, x);
    shape = r.shape;
    x = r.as_float();
  }
  return r.value;
}

double relative_error(std::span<const float> got, std::span<const double> expected) {
  if (got.size() != expected.size()) return std::numeric_limits<double>::infinity();
  double scale = 0, error = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    scale = std::max(scale, std::abs(expected[i]));
    const double e = std::abs(double{got[i]} - expected[i]);
    error = std::isnan(e) ? std::numeric_limits<double>::infinity() : std::max(error, e);
  }
  return scale > 0 ? error / scale : error;
}

}  // namespace vkservo::reference
