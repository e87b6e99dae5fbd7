#include "vkservo/network/lrn_layer.hpp"

#include <cmath>

#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/sequence.hpp"

namespace vkservo::network {
namespace {

constexpr uint32_t kLocalSize = 64;

struct LrnPush {  // matches lrn.comp
  uint32_t elements, channels, plane, size;
  float alpha, beta, bias;
};

}  // namespace

LrnLayer::LrnLayer(runtime::Context& context, std::string name, const LrnParams& params)
    : Layer(context, std::move(name)), params_(params) {
  if (params_.size == 0) fail("size must be positive");
  if (!std::isfinite(params_.alpha) || !std::isfinite(params_.beta) || !std::isfinite(params_.bias) ||
      params_.bias <= 0 || params_.alpha < 0)
    fail("alpha must be >= 0 and bias > 0 and all finite");
}

Shape4 LrnLayer::reshape(const Shape4& input) {
  if (input.elements() == 0) fail("empty input " + input.str());
  if (input.elements() > UINT32_MAX) fail("input " + input.str() + " has more than 2^32 elements");
  shape_ = input;
  pipeline_ = &context_.pipeline({shaders::ShaderId::lrn, 2, sizeof(LrnPush), {kLocalSize, 1, 1}, {}});
  return shape_;
}

void LrnLayer::bind(runtime::DescriptorArena& arena, const TensorView& input, const TensorView& output) {
  if (!pipeline_) fail("bind() before reshape()");
  check_bound(input, shape_, "input");
  check_bound(output, shape_, "output");
  input_slice_ = input.slice.sub(0, shape_.bytes());
  output_slice_ = output.slice.sub(0, shape_.bytes());
  const runtime::BufferSlice bindings[] = {input_slice_, output_slice_};
  set_ = arena.allocate(*pipeline_, bindings);
}

void LrnLayer::record(runtime::Sequence& sequence) const {
  const LrnPush push{static_cast<uint32_t>(shape_.elements()), shape_.c, shape_.h * shape_.w, params_.size,
                     params_.alpha, params_.beta, params_.bias};
  sequence.dispatch(*pipeline_, set_, push, runtime::linear_grid(shape_.elements(), kLocalSize, context_.info()),
                    {input_slice_}, {output_slice_}, name_);
}

double LrnLayer::flops() const { return static_cast<double>(shape_.elements()) * (2.0 * params_.size + 4); }

}  // namespace vkservo::network
