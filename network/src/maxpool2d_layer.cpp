#include "vkservo/network/maxpool2d_layer.hpp"

#include "vkservo/network/kernel_shader.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/layer_checks.hpp"
#include "vkservo/network/op_case.hpp"
#include "vkservo/network/window_size.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/sequence.hpp"

namespace vkservo::network {
namespace {

constexpr uint32_t kLocalSize = 64;

}  // namespace

MaxPool2dLayer::MaxPool2dLayer(runtime::Context& context, std::string name, const MaxPool2dParams& params,
                               WindowKernel kernel, const Shape4& largest_input, Precision precision)
    : Layer(context, std::move(name), precision), params_(params) {
  check_activation_support();
  kernel_ = resolve_window_kernel(kernel, texel_reads_at(precision_, context_.info()), name_ + " (MaxPool2d)",
                                  largest_input.elements(), context_.info().max_texel_buffer_elements);
  check_maxpool2d(name_, params_);
}

Shape4 MaxPool2dLayer::output_shape(const Shape4& input) const { return maxpool2d_output(name_, params_, input); }

void MaxPool2dLayer::record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
                            const TensorView& output, const runtime::BufferSlice& /*workspace: none*/) const {
  const auto [in, out] = check_tensors(input, output);
  const MaxPool2dParams& p = params_;
  const bool texel = kernel_ == WindowKernel::texel, half = fp16_activations();
  const runtime::ComputePipeline& pipeline = context_.pipeline(
      {kernel_shader(shader_at(variant_of(VariantOp::maxpool2d, kernel_), precision_)),
       {kLocalSize, 1, 1},
       {{"KERNEL_H", p.kernel_h}, {"KERNEL_W", p.kernel_w}},
       texel ? std::vector<VkFormat>{half ? VK_FORMAT_R16_SFLOAT : VK_FORMAT_R32_SFLOAT} : std::vector<VkFormat>{}});
  const runtime::BufferSlice bindings[] = {in, out};
  const Shape4& i = input.shape;
  const Shape4& o = output.shape;
  runtime::PushConstants push(pipeline);
  push.set("planes", i.n * i.c).set("in_height", i.h).set("in_width", i.w).set("out_height", o.h).set("out_width", o.w);
  push.set("stride_h", p.stride_h).set("stride_w", p.stride_w).set("pad_top", p.pad_top).set("pad_left", p.pad_left);
  sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), push,
                    runtime::linear_grid(o.elements(), kLocalSize, context_.info()), {in}, {out}, name_);
}

double MaxPool2dLayer::flops(const Shape4& input) const {
  return static_cast<double>(output_shape(input).elements()) * params_.kernel_h * params_.kernel_w;
}

}  // namespace vkservo::network
