#include "vkservo/network/lrn_maxpool_layer.hpp"

#include "vkservo/network/kernel_shader.hpp"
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

bool LrnMaxPoolLayer::fusable(const MaxPool2dParams& pool, const runtime::DeviceInfo& device, Precision precision,
                              const Shape4& input) {
  return texel_reads_at(precision, device) && activation_limit(precision, device).empty() &&
         pool.kernel_h <= kMaxWindow && pool.kernel_w <= kMaxWindow &&
         input.elements() <= device.max_texel_buffer_elements;
}

LrnMaxPoolLayer::LrnMaxPoolLayer(runtime::Context& context, std::string name, const LrnParams& lrn,
                                 const MaxPool2dParams& pool, const Shape4& largest_input, Precision precision)
    : Layer(context, std::move(name), precision), lrn_(lrn), pool_(pool) {
  check_activation_support();
  check_lrn(name_, lrn_);
  check_maxpool2d(name_, pool_);
  if (!fusable(pool_, context_.info(), precision_, largest_input))
    fail("LRN and max pooling cannot run fused on " + context_.info().name +
         " (R32F/R16F texel reads of the input, a window of at most 7x7)");
}

Shape4 LrnMaxPoolLayer::output_shape(const Shape4& input) const {
  return maxpool2d_output(name_, pool_, lrn_output(name_, lrn_, input));
}

void LrnMaxPoolLayer::record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
                             const TensorView& output, const runtime::BufferSlice& /*workspace: none*/) const {
  const auto [in, out] = check_tensors(input, output);
  const bool half = fp16_activations();
  const runtime::ComputePipeline& pipeline = context_.pipeline(
      {kernel_shader(half ? shaders::ShaderId::lrn_maxpool_texel_h16 : shaders::ShaderId::lrn_maxpool_texel),
       {kLocalSize, 1, 1},
       {{"SIZE", lrn_.size},
        {"RUN", kChannelsPerInvocation},
        {"BETA_THREE_QUARTERS", lrn_.beta == 0.75f},
        {"KERNEL_H", pool_.kernel_h},
        {"KERNEL_W", pool_.kernel_w}},
       {half ? VK_FORMAT_R16_SFLOAT : VK_FORMAT_R32_SFLOAT}});
  const runtime::BufferSlice bindings[] = {in, out};
  const Shape4 &i = input.shape, &o = output.shape;
  const uint64_t invocations = uint64_t{i.n} * runtime::ceil_div(i.c, kChannelsPerInvocation) * o.h * o.w;
  runtime::PushConstants push(pipeline);
  push.set("invocations", invocations).set("channels", i.c).set("in_height", i.h).set("in_width", i.w);
  push.set("out_height", o.h).set("out_width", o.w).set("stride_h", pool_.stride_h).set("stride_w", pool_.stride_w);
  push.set("pad_top", pool_.pad_top).set("pad_left", pool_.pad_left);
  push.set("alpha_over_size", lrn_.alpha / static_cast<float>(lrn_.size)).set("beta", lrn_.beta).set("bias", lrn_.bias);
  sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), push,
                    runtime::linear_grid(invocations, kLocalSize, context_.info()), {in}, {out}, name_);
}

double LrnMaxPoolLayer::flops(const Shape4& input) const {
  const Shape4 out = output_shape(input);
  return static_cast<double>(out.elements()) * pool_.kernel_h * pool_.kernel_w * (2.0 * lrn_.size + 5);
}

}  // namespace vkservo::network
