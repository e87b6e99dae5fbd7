#include "op_check.hpp"

#include <cmath>

#include "vkservo/network/layer_chain.hpp"

namespace vkservo::reference {
namespace {

std::vector<float> uniform(size_t count, float limit, std::mt19937& rng) {
  std::uniform_real_distribution<float> dist(-limit, limit);
  std::vector<float> values(count);
  for (float& v : values) v = dist(rng);
  return values;
}

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;  // clang 14 does not deduce aggregates by itself

}  // namespace

OpData random_op_data(const network::OpCase& op, uint32_t seed) {
  std::mt19937 rng(seed);
  OpData data;
  data.input = uniform(op.input.elements(), 1.0f, rng);
  std::visit(Overloaded{
                 [&](const network::Conv2dParams& p) {
                   const uint64_t fan_in = uint64_t{op.input.c / p.groups} * p.kernel_h * p.kernel_w;
                   data.weight = uniform(p.out_channels * fan_in, 1.0f / std::sqrt(float(fan_in)), rng);
                   data.bias = uniform(p.out_channels, 0.1f, rng);
                 },
                 [&](const network::DenseParams& p) {
                   const uint64_t fan_in = op.input.features();
                   data.weight = uniform(p.out_features * fan_in, 1.0f / std::sqrt(float(fan_in)), rng);
                   data.bias = uniform(p.out_features, 0.1f, rng);
                 },
                 [](const auto&) {},
             },
             op.params);
  return data;
}

Result reference_output(const network::OpCase& op, const OpData& d) {
  return std::visit(Overloaded{
                        [&](const network::Conv2dParams& p) { return conv2d(op.input, d.input, p, d.weight, d.bias); },
                        [&](const network::MaxPool2dParams& p) { return maxpool2d(op.input, d.input, p); },
                        [&](const network::LrnParams& p) { return lrn(op.input, d.input, p); },
                        [&](const network::DenseParams& p) { return dense(op.input, d.input, p, d.weight, d.bias); },
                    },
                    op.params);
}

OpCheck check_op(runtime::Context& context, const network::OpCase& op, const OpData& data, int runs,
                 const network::KernelPolicy& policy) {
  network::LayerChain chain(context, op.input, /*timestamps=*/true, policy);
  chain.add(network::LayerDesc{op.name, op.params, data.weight, data.bias});
  chain.build();
  OpCheck check;
  for (int i = 0; i < std::max(runs, 1); ++i) check.output = chain.run(data.input);
  check.comparison = compare(reference_output(op, data), check.output);
  check.device_milliseconds = chain.sequence().total_milliseconds();
  check.flops = chain.layers().front()->flops(op.input);
  check.weight_bytes = chain.layers().front()->weight_bytes();
  check.stored_weight_bytes = chain.weights().bytes();
  check.variant = chain.layers().front()->variant();
  check.dispatches = chain.sequence().command_count();
  return check;
}

}  // namespace vkservo::reference
