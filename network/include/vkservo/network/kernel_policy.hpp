#pragma once
// Which kernel variant a layer runs. `automatic` lets the layer pick for the device (what
// it can run, and what ran fastest where it was measured: docs/benchmarks.md); the others
// force one variant, for tests that cover every variant and for benchmarks that compare
// them. A forced variant the device cannot run is a ShaderError naming the layer.
#include <string>
#include <string_view>

namespace vkservo::network {

enum class ConvKernel {
  automatic,
  portable,  // conv2d.comp: storage buffers only
  subgroup,  // conv2d_subgroup.comp: weights broadcast across 8 lanes
  texel,     // conv2d_texel.comp: operands through uniform texel buffers, re-packed weights
};
enum class DenseKernel {
  automatic,
  portable,  // dense.comp: storage buffers, weights split over bindings
  texel,     // dense_texel.comp: one output row per invocation through RGBA32F texels
};

struct KernelPolicy {
  ConvKernel conv = ConvKernel::automatic;
  DenseKernel dense = DenseKernel::automatic;

  // VKSERVO_CONV_KERNEL=auto|portable|subgroup|texel, VKSERVO_DENSE_KERNEL=auto|portable|texel
  // (unset: auto); InputError naming the variable and the value otherwise.
  static KernelPolicy from_environment();
};

std::string_view name(ConvKernel kernel);
std::string_view name(DenseKernel kernel);
// InputError naming `what` and the accepted names.
ConvKernel parse_conv_kernel(std::string_view text, const std::string& what);
DenseKernel parse_dense_kernel(std::string_view text, const std::string& what);

}  // namespace vkservo::network
