#include "vkservo/network/lrn_layer.hpp"

#include <cmath>

#include "vkservo/network/kernel_shader.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/layer_checks.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/sequence.hpp"

namespace vkservo::network {
namespace {

constexpr uint32_t kLocalSize = 64;
constexpr uint32_t kChannelsPerInvocation = 4;

}  // namespace

LrnLayer::LrnLayer(runtime::Context& context, std::string name, const LrnParams& params, WindowKernel kernel,
                   const Shape4& largest_input, Precision precision)
    : Layer(context, std::move(name), precision), params_(params) {
  check_activation_support();
  kernel_ = resolve_window_kernel(kernel, texel_reads_at(precision_, context_.info()), name_ + " (LRN)",
                                  largest_input.elements(), context_.info().max_texel_buffer_elements);
  check_lrn(name_, params_);
}

Shape4 LrnLayer::output_shape(const Shape4& input) const { return lrn_output(name_, params_, input); }

void LrnLayer::record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
                      const TensorView& output, const runtime::BufferSlice& /*workspace: none*/) const {
  const auto [in, out] = check_tensors(input, output);
  const bool texel = kernel_ == WindowKernel::texel, half = fp16_activations();
  const bool three_quarters = params_.beta == 0.75f;
  const runtime::ComputePipeline& pipeline = context_.pipeline(
      {kernel_shader(shader_at(variant_of(VariantOp::lrn, kernel_), precision_)),
       {kLocalSize, 1, 1},
       {{"SIZE", params_.size}, {"RUN", kChannelsPerInvocation}, {"BETA_THREE_QUARTERS", three_quarters}},
       texel ? std::vector<VkFormat>{half ? VK_FORMAT_R16_SFLOAT : VK_FORMAT_R32_SFLOAT} : std::vector<VkFormat>{}});
  const runtime::BufferSlice bindings[] = {in, out};
  const Shape4& shape = input.shape;
  const uint64_t invocations =
      uint64_t{shape.n} * runtime::ceil_div(shape.c, kChannelsPerInvocation) * shape.h * shape.w;
  runtime::PushConstants push(pipeline);
  push.set("invocations", invocations).set("channels", shape.c).set("plane", shape.h * shape.w);
  push.set("alpha_over_size", params_.alpha / static_cast<float>(params_.size)).set("beta", params_.beta);
  push.set("bias", params_.bias);
  sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), push,
                    runtime::linear_grid(invocations, kLocalSize, context_.info()), {in}, {out}, name_);
}

double LrnLayer::flops(const Shape4& input) const {
  return static_cast<double>(input.elements()) * (2.0 * params_.size + 4);
}

}  // namespace vkservo::network
