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

LrnLayer::LrnLayer(runtime::Context& context, std::string name, const LrnParams& params, WindowKernel kernel)
    : Layer(context, std::move(name)), params_(params) {
  kernel_ = resolve_window_kernel(kernel, context_.info().texel_buffers, name_ + " (LRN)");
  if (params_.size == 0) fail("size must be positive");
  if (!std::isfinite(params_.alpha) || !std::isfinite(params_.beta) || !std::isfinite(params_.bias) ||
      params_.bias <= 0 || params_.alpha < 0)
    fail("alpha must be >= 0 and bias > 0 and all finite");
}

Shape4 LrnLayer::output_shape(const Shape4& input) const {
  if (input.elements() == 0) fail("empty input " + input.str());
  if (input.elements() > UINT32_MAX) fail("input " + input.str() + " has more than 2^32 elements");
  return input;
}

void LrnLayer::record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
                      const TensorView& output) const {
  const auto [in, out] = check_tensors(input, output);
  const bool texel = kernel_ == WindowKernel::texel;
  const runtime::ComputePipeline& pipeline = context_.pipeline(
      {texel ? shaders::ShaderId::lrn_texel : shaders::ShaderId::lrn, 2, sizeof(LrnPush), {kLocalSize, 1, 1}, {},
       texel ? std::vector<VkFormat>{VK_FORMAT_R32_SFLOAT} : std::vector<VkFormat>{}});
  const runtime::BufferSlice bindings[] = {in, out};
  const Shape4& shape = input.shape;
  const LrnPush push{static_cast<uint32_t>(shape.elements()), shape.c, shape.h * shape.w, params_.size,
                     params_.alpha, params_.beta, params_.bias};
  sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), push,
                    runtime::linear_grid(shape.elements(), kLocalSize, context_.info()), {in}, {out}, name_);
}

double LrnLayer::flops(const Shape4& input) const { return static_cast<double>(input.elements()) * (2.0 * params_.size + 4); }

}  // namespace vkservo::network
