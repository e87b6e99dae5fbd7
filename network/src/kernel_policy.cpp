#include "vkservo/network/kernel_policy.hpp"

#include <array>
#include <cstdlib>
#include <utility>
#include <vector>

#include "vkservo/core/error.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/runtime/device_info.hpp"

namespace vkservo::network {
namespace {

constexpr std::array<std::pair<Tuning, std::string_view>, 3> kTuningNames{
    {{Tuning::off, "off"}, {Tuning::records, "records"}, {Tuning::measure, "measure"}}};
constexpr std::array<std::pair<Precision, std::string_view>, 3> kPrecisionNames{
    {{Precision::fp32, "fp32"}, {Precision::fp16_weights, "fp16-weights"}, {Precision::fp16, "fp16"}}};

template <typename Names>
auto parse(const Names& names, std::string_view text, const std::string& what) {
  std::string accepted;
  for (const auto& [kernel, kernel_name] : names) {
    if (text == kernel_name) return kernel;
    accepted += (accepted.empty() ? "" : ", ") + std::string(kernel_name);
  }
  throw InputError(what + ": unknown value '" + std::string(text) + "' (one of " + accepted + ")");
}

template <typename Names, typename Kernel>
std::string_view lookup(const Names& names, Kernel kernel) {
  for (const auto& [k, kernel_name] : names)
    if (k == kernel) return kernel_name;
  return "?";
}

// "auto", then the op's variants as their descriptors name them (kernel_variants.cpp).
template <typename Kernel>
std::vector<std::pair<Kernel, std::string_view>> variant_names(VariantOp op) {
  std::vector<std::pair<Kernel, std::string_view>> names{{Kernel::automatic, "auto"}};
  for (const KernelVariant* v : variants_of(op)) names.emplace_back(static_cast<Kernel>(v->kernel), v->name);
  return names;
}
const auto& conv_names() {
  static const auto names = variant_names<ConvKernel>(VariantOp::conv2d);
  return names;
}
const auto& dense_names() {
  static const auto names = variant_names<DenseKernel>(VariantOp::dense);
  return names;
}
const auto& window_names() {  // LRN's and pooling's variants have the same names (a test holds them equal)
  static const auto names = variant_names<WindowKernel>(VariantOp::lrn);
  return names;
}

}  // namespace

std::string_view name(ConvKernel kernel) { return lookup(conv_names(), kernel); }
std::string_view name(DenseKernel kernel) { return lookup(dense_names(), kernel); }
std::string_view name(WindowKernel kernel) { return lookup(window_names(), kernel); }
WindowKernel parse_window_kernel(std::string_view text, const std::string& what) {
  return parse(window_names(), text, what);
}
ConvKernel parse_conv_kernel(std::string_view text, const std::string& what) { return parse(conv_names(), text, what); }
DenseKernel parse_dense_kernel(std::string_view text, const std::string& what) {
  return parse(dense_names(), text, what);
}
Tuning parse_tuning(std::string_view text, const std::string& what) { return parse(kTuningNames, text, what); }
std::string_view name(Precision precision) { return lookup(kPrecisionNames, precision); }
Precision parse_precision(std::string_view text, const std::string& what) { return parse(kPrecisionNames, text, what); }

bool runs_on(WindowKernel kernel, bool texel_buffers) { return kernel != WindowKernel::texel || texel_buffers; }

bool texel_reads_at(Precision precision, const runtime::DeviceInfo& device) {
  return device.texel_buffers && (precision != Precision::fp16 || device.texel_buffers_fp16);
}

std::string activation_limit(Precision precision, const runtime::DeviceInfo& device) {
  if (precision != Precision::fp16 || device.storage_buffer_16bit) return {};
  return "fp16 activations need storageBuffer16BitAccess, which " + device.name + " lacks";
}

WindowKernel resolve_window_kernel(WindowKernel wanted, bool texel_buffers, const std::string& layer,
                                   uint64_t input_texels, uint64_t max_texel_elements) {
  const bool fits = input_texels == 0 || input_texels <= max_texel_elements;
  if (wanted == WindowKernel::automatic) return texel_buffers && fits ? WindowKernel::texel : WindowKernel::portable;
  if (!runs_on(wanted, texel_buffers))
    throw ShaderError("layer " + layer + ": kernel 'texel' needs R32F uniform texel buffers, which this device lacks");
  if (wanted == WindowKernel::texel && !fits)
    throw ShaderError("layer " + layer + ": kernel 'texel' would bind its input of " + std::to_string(input_texels) +
                      " texels, past the device's maxTexelBufferElements " + std::to_string(max_texel_elements));
  return wanted;
}

KernelPolicy KernelPolicy::from_environment() {
  KernelPolicy policy;
  if (const char* conv = std::getenv("VKSERVO_CONV_KERNEL"))
    policy.conv = parse_conv_kernel(conv, "VKSERVO_CONV_KERNEL");
  if (const char* dense = std::getenv("VKSERVO_DENSE_KERNEL"))
    policy.dense = parse_dense_kernel(dense, "VKSERVO_DENSE_KERNEL");
  if (const char* window = std::getenv("VKSERVO_WINDOW_KERNEL"))
    policy.window = parse_window_kernel(window, "VKSERVO_WINDOW_KERNEL");
  if (const char* tuning = std::getenv("VKSERVO_TUNE")) policy.tuning = parse_tuning(tuning, "VKSERVO_TUNE");
  if (const char* fuse = std::getenv("VKSERVO_FUSE")) {
    if (std::string_view(fuse) != "0" && std::string_view(fuse) != "1")
      throw InputError("VKSERVO_FUSE: unknown value '" + std::string(fuse) + "' (one of 1, 0)");
    policy.fuse_layers = std::string_view(fuse) == "1";
  }
  if (const char* precision = std::getenv("VKSERVO_PRECISION"))
    policy.precision = parse_precision(precision, "VKSERVO_PRECISION");
  return policy;
}

}  // namespace vkservo::network
