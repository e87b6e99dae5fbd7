#pragma once
// Every kernel variant as data: one descriptor each, read by the kernel policy (names and
// parsing), the layers (shader per precision, what the device must offer, which shapes,
// the register tile), the tuner (what it times), `vkservo devices` and `vkservo kernels`,
// the tests' parameter lists and docs/reference.md's table (`vkservo kernels --markdown`).
//
// A new variant of an existing way of dispatching is its enum value (kernel_policy.hpp),
// one descriptor in kernel_variants.cpp and, if it needs one, its shader; the build makes
// the shader's fp16 forms (shaders/CMakeLists.txt, PRECISIONS). Tests fail when a
// descriptor has no shader at a precision, or is never offered to the tuner or tested.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/op_case.hpp"
#include "vkservo/shaders/shader_id.hpp"

namespace vkservo::runtime {
struct DeviceInfo;
}

namespace vkservo::network {

enum class VariantOp { conv2d, dense, lrn, maxpool2d };
std::string_view name(VariantOp op);
VariantOp variant_op(const OpParams& params);

// What a variant needs from the device beyond storage buffers (bits).
enum VariantNeed : uint32_t {
  kNeedsNothing = 0,
  kNeedsTexelBuffers = 1,        // R32F and RGBA32F uniform texel buffers
  kNeedsSubgroupBroadcast8 = 2,  // subgroup broadcast in compute, at least 8 lanes
};

// Which layers of its op it computes.
enum class VariantServes {
  every_layer,
  conv3x3_stride1,         // 3x3 kernels, stride 1, no dilation (Winograd F(2x2, 3x3))
  features_multiple_of_4,  // inputs read as RGBA texels
};

struct KernelVariant {
  VariantOp op;
  int kernel;                      // its ConvKernel, DenseKernel or WindowKernel value
  std::string_view name;           // as the policy, the environment and the tuning record spell it
  std::string_view shader;         // its shader; <shader>_w16 and _h16 are its fp16 builds
  std::string_view passes_before;  // shaders it runs first, the same at every precision (Winograd's two)
  bool texel_weights;              // weights through RGBA texel views (fp16: an RGBA16F view of the same shader)
  uint32_t needs;                  // VariantNeed bits
  VariantServes serves;
  // Direct convolutions: output channels and neighbouring pixels of one invocation (0: not a direct one).
  uint32_t tile_channels, tile_pixels;
  std::string_view tile;     // what one invocation computes, in words, where tile_channels does not say it
  std::string_view summary;  // one line: what it is for
};

// Every descriptor, grouped by op in the order the tuner tries them.
std::span<const KernelVariant> kernel_variants();
std::vector<const KernelVariant*> variants_of(VariantOp op);
const KernelVariant& variant_of(ConvKernel kernel);  // InputError for automatic
const KernelVariant& variant_of(DenseKernel kernel);
const KernelVariant& variant_of(VariantOp op, WindowKernel kernel);  // lrn or maxpool2d

// The shader this variant runs at `precision`: <shader>_h16 with fp16 activations,
// <shader>_w16 with fp16 weights from storage buffers, else <shader>. `shader` names
// another of its shaders (Winograd's passes). InputError naming it when the build lacks it.
shaders::ShaderId shader_at(const KernelVariant& variant, Precision precision, std::string_view shader = {});

// What one invocation computes: "16ch x 8px" from a direct convolution's tile, else `tile`.
std::string tile_text(const KernelVariant& variant);

// Whether the device offers what the variant needs (limits and precision aside), and the
// variant takes layers of these parameters.
bool device_has(const KernelVariant& variant, const runtime::DeviceInfo& device);
bool serves(const KernelVariant& variant, const OpParams& params, uint64_t in_features = 0);
// What the device lacks for the variant's weights and activations at `precision` (empty: nothing).
std::string precision_limit(const KernelVariant& variant, const runtime::DeviceInfo& device, Precision precision);

// The reference table of every variant (Markdown), as docs/reference.md holds it.
std::string variant_table_markdown();

}  // namespace vkservo::network
