#include "vkservo/network/conv2d_layer.hpp"

#include <algorithm>

#include "conv2d_winograd.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/kernel_shader.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/layer_checks.hpp"
#include "vkservo/network/op_case.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/sequence.hpp"

namespace vkservo::network {
namespace {

// The direct variants' register tiles are their descriptors' (kernel_variants.cpp): portable
// 4 channels x 4 pixels keeps 16 sums in registers on an 8-wide CPU driver for 8 loads;
// subgroup 8 (one channel per lane, then broadcast) x 8; texel 8 or 16 channels x up to 8
// pixels of a row.
constexpr uint32_t kTilesPerWorkgroup = 64;

// The push constants every convolution kernel takes (conv2d_interface.glsl, conv2d_texel.comp).
runtime::PushConstants conv_push(const runtime::ComputePipeline& pipeline, const Shape4& i, const Shape4& o,
                                 const Conv2dParams& p) {
  runtime::PushConstants push(pipeline);
  push.set("batch", i.n).set("in_channels", i.c).set("in_height", i.h).set("in_width", i.w);
  push.set("out_channels", o.c).set("out_height", o.h).set("out_width", o.w);
  push.set("stride_h", p.stride_h).set("pad_top", p.pad_top).set("pad_left", p.pad_left);
  push.set("dilation_h", p.dilation_h).set("groups", p.groups);
  return push;
}

// The variant for `wanted` on this device; ShaderError when a forced one cannot run.
ConvKernel choose_kernel(const runtime::DeviceInfo& device, ConvKernel wanted, const Conv2dParams& params,
                         uint32_t in_per_group, const std::string& layer, const Shape4& input, Precision precision) {
  auto refuse = [&](const std::string& why) -> ConvKernel {
    throw ShaderError("layer " + layer + " (Conv2d): kernel '" + std::string(name(wanted)) + "' cannot run on " +
                      device.name + ": " + why);
  };
  // A variant the device can run and whose texel views fit its limits.
  auto usable = [&](ConvKernel k) {
    return Conv2dLayer::runs_on(k, device, params, precision) &&
           Conv2dLayer::texel_limit(k, device, params, in_per_group, input).empty();
  };
  if (wanted != ConvKernel::automatic) {
    if (usable(wanted)) return wanted;
    if (Conv2dLayer::runs_on(wanted, device, params) &&
        !Conv2dLayer::precision_limit(wanted, device, precision).empty())
      return refuse(Conv2dLayer::precision_limit(wanted, device, precision));
    if (Conv2dLayer::runs_on(wanted, device, params))
      return refuse(Conv2dLayer::texel_limit(wanted, device, params, in_per_group, input));
    if (wanted == ConvKernel::subgroup) return refuse("it needs subgroups of 8 or more lanes that broadcast");
    if (!Conv2dLayer::takes(wanted, params)) return refuse("it takes 3x3 kernels of stride 1 without dilation only");
    return refuse("it needs R32F and RGBA32F uniform texel buffers");
  }
  const uint32_t out_per_group = params.out_channels / params.groups;
  // Winograd F(2,3) for wide 3x3 layers: 1.4-2.2x the direct texel kernels at the paper's
  // conv3-5 (192-256 input channels per group) on both lavapipe generations, but 1.1-1.4x
  // slower at the shipped width-0.25 model's (48-64), where its three passes' fixed cost
  // and short sums do not pay (docs/benchmarks.md).
  if (usable(ConvKernel::winograd) && in_per_group >= 128 && out_per_group >= 64) return ConvKernel::winograd;
  // Texel operands are vector gathers where storage-buffer loads are lane loops (lavapipe);
  // with fewer than 4 channels per group (depthwise) most of a tile would be dropped.
  if (usable(ConvKernel::texel) && out_per_group >= 4) return ConvKernel::texel;
  // With fewer than 8 channels per group most of the subgroup kernel's lanes would compute
  // channels that are dropped.
  if (Conv2dLayer::runs_on(ConvKernel::subgroup, device, params, precision) &&
      out_per_group >= variant_of(ConvKernel::subgroup).tile_channels)
    return ConvKernel::subgroup;
  if (Conv2dLayer::runs_on(ConvKernel::portable, device, params, precision)) return ConvKernel::portable;
  // fp16 weights on a device with RGBA16F texels but no 16-bit storage: a texel kernel
  // with some of its tile dropped still beats refusing.
  if (usable(ConvKernel::texel)) return ConvKernel::texel;
  throw ShaderError("layer " + layer + " (Conv2d): precision " + std::string(name(precision)) + " cannot run on " +
                    device.name + ": " + Conv2dLayer::precision_limit(ConvKernel::portable, device, precision) +
                    ", and " + Conv2dLayer::precision_limit(ConvKernel::texel, device, precision));
}

// A direct texel variant's channels as RGBA vectors: its tile's, but one vector for a layer
// of 4 or fewer channels per group (the rest of a larger tile would be dropped).
uint32_t texel_channel_vecs(const KernelVariant& variant, uint32_t out_per_group) {
  return out_per_group <= 4 ? 1 : variant.tile_channels / 4;
}

// [C_out][C_in/groups][KH][KW] -> RGBA32F texels [block][ic][kh][kw][channel_vecs], a block
// being channel_vecs x 4 consecutive output channels of one group, zero past its end.
std::vector<float> pack_texel_weights(const std::vector<float>& weight, const Conv2dParams& p, uint32_t in_per_group,
                                      uint32_t channel_vecs) {
  const uint32_t out_per_group = p.out_channels / p.groups;
  const uint32_t block_channels = channel_vecs * 4;
  const uint32_t blocks_per_group = runtime::ceil_div(out_per_group, block_channels);
  const size_t taps = size_t{p.kernel_h} * p.kernel_w;
  std::vector<float> packed(size_t{p.groups} * blocks_per_group * in_per_group * taps * block_channels, 0.0f);
  for (uint32_t oc = 0; oc < p.out_channels; ++oc) {
    const uint32_t group = oc / out_per_group, in_group = oc % out_per_group;
    const size_t block = size_t{group} * blocks_per_group + in_group / block_channels;
    const uint32_t lane = in_group % block_channels;
    for (uint32_t ic = 0; ic < in_per_group; ++ic)
      for (size_t tap = 0; tap < taps; ++tap)
        packed[((block * in_per_group + ic) * taps + tap) * block_channels + lane] =
            weight[(size_t{oc} * in_per_group + ic) * taps + tap];
  }
  return packed;
}

}  // namespace

bool Conv2dLayer::takes(ConvKernel kernel, const Conv2dParams& params) {
  return kernel == ConvKernel::automatic || serves(variant_of(kernel), OpParams{params});
}

std::string Conv2dLayer::texel_limit(ConvKernel kernel, const runtime::DeviceInfo& device, const Conv2dParams& p,
                                     uint32_t in_per_group, const Shape4& input) {
  std::vector<std::pair<const char*, uint64_t>> views;
  const uint32_t out_per_group = p.out_channels / p.groups;
  if (kernel != ConvKernel::automatic && variant_of(kernel).tile_channels > 0 && variant_of(kernel).texel_weights) {
    const uint32_t vecs = texel_channel_vecs(variant_of(kernel), out_per_group);
    views.push_back({"weights", uint64_t{p.groups} * runtime::ceil_div(out_per_group, vecs * 4) * in_per_group *
                                    p.kernel_h * p.kernel_w * vecs});
  } else if (kernel == ConvKernel::winograd) {
    views.push_back({"transformed weights", winograd::weight_texels(p, in_per_group)});
    if (input.elements() > 0)
      views.push_back({"transformed input", winograd::transformed_texels(p, in_per_group, input,
                                                                         network::output_shape(OpParams{p}, input))});
  } else {
    return {};
  }
  if (input.elements() > 0) views.push_back({"input", input.elements()});
  for (const auto& [what, texels] : views)
    if (texels > device.max_texel_buffer_elements)
      return std::string("its ") + what + " would be a texel view of " + std::to_string(texels) +
             " texels, past the device's maxTexelBufferElements " + std::to_string(device.max_texel_buffer_elements);
  return {};
}

std::string Conv2dLayer::precision_limit(ConvKernel kernel, const runtime::DeviceInfo& device, Precision precision) {
  return network::precision_limit(variant_of(kernel == ConvKernel::automatic ? ConvKernel::portable : kernel), device,
                                  precision);
}

bool Conv2dLayer::runs_on(ConvKernel kernel, const runtime::DeviceInfo& device, const Conv2dParams& params,
                          Precision precision) {
  // Automatic picks a variant the precision allows (or says why none can).
  if (kernel == ConvKernel::automatic) return true;
  const KernelVariant& variant = variant_of(kernel);
  return serves(variant, OpParams{params}) && device_has(variant, device) &&
         network::precision_limit(variant, device, precision).empty();
}

Conv2dLayer::Conv2dLayer(runtime::Context& context, WeightArena& weights, std::string name, const Conv2dParams& params,
                         std::vector<float> weight, std::vector<float> bias, ConvKernel kernel,
                         const Shape4& largest_input, Precision precision)
    : Layer(context, std::move(name), precision), weights_(weights), params_(params), weight_count_(weight.size()) {
  const Conv2dParams& p = params_;
  check_conv2d(name_, p, weight.size(), bias.size());
  const uint64_t per_input_channel = uint64_t{p.out_channels} * p.kernel_h * p.kernel_w;
  if (bias.empty()) bias.assign(p.out_channels, 0.0f);
  in_per_group_ = static_cast<uint32_t>(weight.size() / per_input_channel);
  kernel_ = choose_kernel(context_.info(), kernel, p, in_per_group_, name_, largest_input, precision_);
  const KernelVariant& variant = variant_of(kernel_);
  if (kernel_ == ConvKernel::winograd) weight = winograd::transform_weights(weight, p, in_per_group_);
  if (variant.tile_channels > 0 && variant.texel_weights) {
    channel_vecs_ = texel_channel_vecs(variant, p.out_channels / p.groups);
    weight = pack_texel_weights(weight, p, in_per_group_, channel_vecs_);
  }
  weight_ = weights_.add(name_ + ".weight", std::move(weight), holds_fp16_weights(precision_));
  bias_ = weights_.add(name_ + ".bias", std::move(bias));
}

Shape4 Conv2dLayer::output_shape(const Shape4& input) const {
  return conv2d_output(name_, params_, weight_count_, input);
}

void Conv2dLayer::record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
                         const TensorView& output, const runtime::BufferSlice& workspace) const {
  const auto [in, out] = check_tensors(input, output);
  const Conv2dParams& p = params_;
  const uint32_t out_per_group = p.out_channels / p.groups;
  const Shape4& i = input.shape;
  const Shape4& o = output.shape;
  const runtime::BufferSlice weight = weights_.slice(weight_), bias = weights_.slice(bias_);
  const bool fp16 = holds_fp16_weights(precision_), half = fp16_activations();
  const KernelVariant& variant = variant_of(kernel_);
  const runtime::ShaderCode shader = kernel_shader(shader_at(variant, precision_));
  if (kernel_ == ConvKernel::winograd) {
    winograd::record(context_, sequence, arena, p, in_per_group_, i, o,
                     {in, weight, bias, out, check_workspace(workspace, i)}, name_, precision_);
    return;
  }
  if (channel_vecs_ > 0) {
    // As few pixels per invocation as keep the tiles of a row at ceil(width / 8): 13 wide
    // rows take 2 tiles of 7, not 2 of 8 with 3 computed and dropped.
    const uint32_t pixels = runtime::ceil_div(o.w, runtime::ceil_div(o.w, variant.tile_pixels));
    const uint64_t tiles = uint64_t{o.h} * runtime::ceil_div(o.w, pixels);
    const runtime::ComputePipeline& pipeline =
        context_.pipeline({shader,
                           {kTilesPerWorkgroup, 1, 1},
                           {{"RELU", p.relu},
                            {"PIXELS", pixels},
                            {"CHANNEL_VECS", channel_vecs_},
                            {"KERNEL_H", p.kernel_h},
                            {"KERNEL_W", p.kernel_w},
                            {"STRIDE_W", p.stride_w},
                            {"DILATION_W", p.dilation_w},
                            {"IN_PER_GROUP", in_per_group_}},
                           {half ? VK_FORMAT_R16_SFLOAT : VK_FORMAT_R32_SFLOAT,
                            fp16 ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R32G32B32A32_SFLOAT}});
    const runtime::BufferSlice bindings[] = {in, weight, bias, out};
    const runtime::PushConstants push = conv_push(pipeline, i, o, p);
    const std::array<uint32_t, 3> groups{runtime::ceil_div(tiles, kTilesPerWorkgroup),
                                         p.groups * runtime::ceil_div(out_per_group, channel_vecs_ * 4), o.n};
    sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), push, groups, {in, weight, bias}, {out}, name_);
    return;
  }
  const bool subgroup = variant.needs & kNeedsSubgroupBroadcast8;
  const uint32_t pixels = variant.tile_pixels;
  const uint32_t channels = subgroup ? variant.tile_channels : std::min(variant.tile_channels, out_per_group);
  const uint64_t tiles = uint64_t{o.h} * runtime::ceil_div(o.w, pixels);
  // Every lane of conv2d_subgroup.comp runs (lanes past the end repeat the last tile), so a
  // small map gets a smaller workgroup, whole groups of 8 lanes.
  const uint32_t local =
      subgroup
          ? static_cast<uint32_t>(std::min<uint64_t>(kTilesPerWorkgroup, runtime::ceil_div(tiles, channels) * channels))
          : kTilesPerWorkgroup;
  const runtime::ComputePipeline& pipeline =
      subgroup
          ? context_.pipeline({shader,
                               {local, 1, 1},
                               {{"RELU", p.relu},
                                {"PIXELS", pixels},
                                {"KERNEL_W", p.kernel_w},
                                {"STRIDE_W", p.stride_w},
                                {"DILATION_W", p.dilation_w}}})
          : context_.pipeline({shader,
                               {kTilesPerWorkgroup, 1, 1},
                               {{"OC_PER_INVOCATION", channels}, {"RELU", p.relu}, {"PIXELS_PER_INVOCATION", pixels}}});
  const runtime::BufferSlice bindings[] = {in, weight, bias, out};
  runtime::PushConstants push = conv_push(pipeline, i, o, p);
  push.set("kernel_h", p.kernel_h)
      .set("kernel_w", p.kernel_w)
      .set("stride_w", p.stride_w)
      .set("dilation_w", p.dilation_w);
  const std::array<uint32_t, 3> groups{runtime::ceil_div(tiles, local),
                                       p.groups * runtime::ceil_div(out_per_group, channels), o.n};
  sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), push, groups, {in, weight, bias}, {out}, name_);
}

uint64_t Conv2dLayer::workspace_bytes(const Shape4& input) const {
  if (kernel_ != ConvKernel::winograd) return 0;
  return winograd::workspace_bytes(context_, params_, in_per_group_, input, output_shape(input));
}

double Conv2dLayer::flops(const Shape4& input) const {
  return 2.0 * static_cast<double>(output_shape(input).elements()) * static_cast<double>(in_per_group_) *
         params_.kernel_h * params_.kernel_w;
}

}  // namespace vkservo::network
