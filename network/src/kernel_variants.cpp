#include "vkservo/network/kernel_variants.hpp"

#include <algorithm>
#include <array>
#include <sstream>

#include "vkservo/core/error.hpp"
#include "vkservo/runtime/device_info.hpp"

namespace vkservo::network {
namespace {

constexpr int id(ConvKernel k) { return static_cast<int>(k); }
constexpr int id(DenseKernel k) { return static_cast<int>(k); }
constexpr int id(WindowKernel k) { return static_cast<int>(k); }

// The descriptors, one per variant. The tile fields of the direct convolutions are what
// their layer dispatches (conv2d_layer.cpp reads them), not a description of it.
constexpr std::array kVariants{
    KernelVariant{.op = VariantOp::conv2d,
                  .kernel = id(ConvKernel::portable),
                  .name = "portable",
                  .shader = "conv2d",
                  .passes_before = "",
                  .texel_weights = false,
                  .needs = kNeedsNothing,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 4,
                  .tile_pixels = 4,
                  .tile = "",
                  .summary = "storage buffers only: every device; 4 x 4 keeps 16 sums in registers for 8 loads"},
    KernelVariant{.op = VariantOp::conv2d,
                  .kernel = id(ConvKernel::subgroup),
                  .name = "subgroup",
                  .shader = "conv2d_subgroup",
                  .passes_before = "",
                  .texel_weights = false,
                  .needs = kNeedsSubgroupBroadcast8,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 8,
                  .tile_pixels = 8,
                  .tile = "",
                  .summary = "weights broadcast across 8 subgroup lanes: GPUs whose shared loads are slow"},
    KernelVariant{.op = VariantOp::conv2d,
                  .kernel = id(ConvKernel::texel),
                  .name = "texel",
                  .shader = "conv2d_texel",
                  .passes_before = "",
                  .texel_weights = true,
                  .needs = kNeedsTexelBuffers,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 8,
                  .tile_pixels = 8,
                  .tile = "",
                  .summary = "operands through texel buffers (vector gathers on lavapipe), weights re-packed"},
    KernelVariant{.op = VariantOp::conv2d,
                  .kernel = id(ConvKernel::texel16),
                  .name = "texel16",
                  .shader = "conv2d_texel",
                  .passes_before = "",
                  .texel_weights = true,
                  .needs = kNeedsTexelBuffers,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 16,
                  .tile_pixels = 8,
                  .tile = "",
                  .summary = "the texel kernel at 16 channels: fewer input fetches, more sums"},
    KernelVariant{.op = VariantOp::conv2d,
                  .kernel = id(ConvKernel::texel32),
                  .name = "texel32",
                  .shader = "conv2d_texel",
                  .passes_before = "",
                  .texel_weights = true,
                  .needs = kNeedsTexelBuffers,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 32,
                  .tile_pixels = 8,
                  .tile = "",
                  .summary = "the texel kernel at 32 channels: wide layers on devices with registers to spare"},
    KernelVariant{
        .op = VariantOp::conv2d,
        .kernel = id(ConvKernel::winograd),
        .name = "winograd",
        .shader = "winograd_output",
        .passes_before = "winograd_input winograd_gemm",
        .texel_weights = true,
        .needs = kNeedsTexelBuffers,
        .serves = VariantServes::conv3x3_stride1,
        .tile_channels = 0,
        .tile_pixels = 0,
        .tile = "8ch x 8 tiles of 2x2",
        .summary = "Winograd F(2x2, 3x3) in three passes (input, GEMM, output): 16 multiplies per 2x2 tile, not 36"},
    KernelVariant{.op = VariantOp::dense,
                  .kernel = id(DenseKernel::portable),
                  .name = "portable",
                  .shader = "dense",
                  .passes_before = "",
                  .texel_weights = false,
                  .needs = kNeedsNothing,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 0,
                  .tile_pixels = 0,
                  .tile = "4 rows / 256 lanes",
                  .summary = "storage buffers, a workgroup reduces 4 rows; weights past a binding's range split"},
    KernelVariant{.op = VariantOp::dense,
                  .kernel = id(DenseKernel::texel),
                  .name = "texel",
                  .shader = "dense_texel",
                  .passes_before = "",
                  .texel_weights = true,
                  .needs = kNeedsTexelBuffers,
                  .serves = VariantServes::features_multiple_of_4,
                  .tile_channels = 0,
                  .tile_pixels = 0,
                  .tile = "1 row",
                  .summary = "one output row per invocation through RGBA texels"},
    KernelVariant{.op = VariantOp::lrn,
                  .kernel = id(WindowKernel::portable),
                  .name = "portable",
                  .shader = "lrn",
                  .passes_before = "",
                  .texel_weights = false,
                  .needs = kNeedsNothing,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 0,
                  .tile_pixels = 0,
                  .tile = "4ch x 1px",
                  .summary = "storage buffers only"},
    KernelVariant{.op = VariantOp::lrn,
                  .kernel = id(WindowKernel::texel),
                  .name = "texel",
                  .shader = "lrn_texel",
                  .passes_before = "",
                  .texel_weights = false,
                  .needs = kNeedsTexelBuffers,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 0,
                  .tile_pixels = 0,
                  .tile = "4ch x 1px",
                  .summary = "the input through an R32F texel buffer"},
    KernelVariant{.op = VariantOp::maxpool2d,
                  .kernel = id(WindowKernel::portable),
                  .name = "portable",
                  .shader = "maxpool2d",
                  .passes_before = "",
                  .texel_weights = false,
                  .needs = kNeedsNothing,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 0,
                  .tile_pixels = 0,
                  .tile = "1px",
                  .summary = "storage buffers only"},
    KernelVariant{.op = VariantOp::maxpool2d,
                  .kernel = id(WindowKernel::texel),
                  .name = "texel",
                  .shader = "maxpool2d_texel",
                  .passes_before = "",
                  .texel_weights = false,
                  .needs = kNeedsTexelBuffers,
                  .serves = VariantServes::every_layer,
                  .tile_channels = 0,
                  .tile_pixels = 0,
                  .tile = "1px",
                  .summary = "the input through an R32F texel buffer"},
};

bool holds_weights(VariantOp op) { return op == VariantOp::conv2d || op == VariantOp::dense; }

const KernelVariant& find(VariantOp op, int kernel, std::string_view what) {
  for (const KernelVariant& v : kVariants)
    if (v.op == op && v.kernel == kernel) return v;
  throw InputError(std::string(what) + ": no kernel variant " + std::to_string(kernel) + " of " +
                   std::string(name(op)) + " (automatic is resolved by the layer, not a variant)");
}

std::string needs_text(uint32_t needs) {
  std::string text;
  if (needs & kNeedsTexelBuffers) text += "R32F/RGBA32F uniform texel buffers";
  if (needs & kNeedsSubgroupBroadcast8)
    text += std::string(text.empty() ? "" : ", ") + "subgroup broadcast, >= 8 lanes";
  return text.empty() ? "storage buffers" : text;
}

std::string serves_text(VariantServes serves) {
  switch (serves) {
    case VariantServes::every_layer: return "every layer";
    case VariantServes::conv3x3_stride1: return "3x3, stride 1, undilated";
    case VariantServes::features_multiple_of_4: return "inputs of 4k features";
  }
  return "?";
}

}  // namespace

std::string_view name(VariantOp op) {
  constexpr std::array<std::string_view, 4> names{"conv2d", "dense", "lrn", "maxpool2d"};
  return names[static_cast<size_t>(op)];
}

VariantOp variant_op(const OpParams& params) {
  struct {
    VariantOp operator()(const Conv2dParams&) const { return VariantOp::conv2d; }
    VariantOp operator()(const DenseParams&) const { return VariantOp::dense; }
    VariantOp operator()(const LrnParams&) const { return VariantOp::lrn; }
    VariantOp operator()(const MaxPool2dParams&) const { return VariantOp::maxpool2d; }
  } visitor;
  return std::visit(visitor, params);
}

std::span<const KernelVariant> kernel_variants() { return kVariants; }

std::vector<const KernelVariant*> variants_of(VariantOp op) {
  std::vector<const KernelVariant*> out;
  for (const KernelVariant& v : kVariants)
    if (v.op == op) out.push_back(&v);
  return out;
}

const KernelVariant& variant_of(ConvKernel kernel) { return find(VariantOp::conv2d, id(kernel), "conv"); }
const KernelVariant& variant_of(DenseKernel kernel) { return find(VariantOp::dense, id(kernel), "dense"); }
const KernelVariant& variant_of(VariantOp op, WindowKernel kernel) { return find(op, id(kernel), "window"); }

shaders::ShaderId shader_at(const KernelVariant& variant, Precision precision, std::string_view shader) {
  std::string wanted(shader.empty() ? variant.shader : shader);
  if (precision == Precision::fp16) wanted += "_h16";
  else if (precision == Precision::fp16_weights && holds_weights(variant.op) && !variant.texel_weights)
    wanted += "_w16";
  if (const auto found = shaders::find(wanted)) return *found;
  throw InputError("kernel variant " + std::string(name(variant.op)) + " " + std::string(variant.name) +
                   " at precision " + std::string(name(precision)) + " needs shader " + wanted +
                   ", which this build lacks (shaders/CMakeLists.txt, PRECISIONS)");
}

std::string tile_text(const KernelVariant& variant) {
  if (variant.tile_channels == 0) return std::string(variant.tile);
  return std::to_string(variant.tile_channels) + "ch x " + std::to_string(variant.tile_pixels) + "px";
}

bool device_has(const KernelVariant& variant, const runtime::DeviceInfo& device) {
  if ((variant.needs & kNeedsTexelBuffers) && !device.texel_buffers) return false;
  if ((variant.needs & kNeedsSubgroupBroadcast8) && !(device.subgroup_broadcast && device.subgroup_size >= 8))
    return false;
  return true;
}

bool serves(const KernelVariant& variant, const OpParams& params, uint64_t in_features) {
  switch (variant.serves) {
    case VariantServes::every_layer: return true;
    case VariantServes::conv3x3_stride1: {
      const auto* p = std::get_if<Conv2dParams>(&params);
      return p && p->kernel_h == 3 && p->kernel_w == 3 && p->stride_h == 1 && p->stride_w == 1 && p->dilation_h == 1 &&
             p->dilation_w == 1;
    }
    case VariantServes::features_multiple_of_4: return in_features % 4 == 0;
  }
  return false;
}

std::string precision_limit(const KernelVariant& variant, const runtime::DeviceInfo& device, Precision precision) {
  if (precision == Precision::fp32) return {};
  const bool texel_reads = variant.needs & kNeedsTexelBuffers;
  if (texel_reads && variant.texel_weights && !device.texel_buffers_fp16)
    return "its fp16 weights need RGBA16F uniform texel buffers, which the device lacks";
  if (precision == Precision::fp16 && !device.storage_buffer_16bit)
    return "its fp16 activations need storageBuffer16BitAccess, which the device lacks";
  if (precision == Precision::fp16 && texel_reads && !device.texel_buffers_fp16)
    return "its fp16 activations need R16F uniform texel buffers, which the device lacks";
  if (holds_weights(variant.op) && !variant.texel_weights && !device.storage_buffer_16bit)
    return "its fp16 weights need storageBuffer16BitAccess, which the device lacks";
  return {};
}

std::string variant_table_markdown() {
  std::ostringstream out;
  out << "| op | variant | shader | needs | takes | tile | what for |\n|---|---|---|---|---|---|---|\n";
  for (const KernelVariant& v : kVariants) {
    std::string shaders;
    for (std::string_view rest = v.passes_before; !rest.empty();) {
      const size_t end = std::min(rest.find(' '), rest.size());
      shaders += std::string(rest.substr(0, end)) + ".comp, ";
      rest.remove_prefix(std::min(end + 1, rest.size()));
    }
    shaders += std::string(v.shader) + ".comp";
    out << "| " << name(v.op) << " | " << v.name << " | " << shaders << " | " << needs_text(v.needs) << " | "
        << serves_text(v.serves) << " | " << tile_text(v) << " | " << v.summary << " |\n";
  }
  return out.str();
}

}  // namespace vkservo::network
