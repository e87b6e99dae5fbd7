#pragma once
// Runs an op on the device against the CPU reference, on fresh random data.
#include <gtest/gtest.h>

#include "op_check.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/op_case.hpp"
#include "vkservo/runtime/context.hpp"

namespace vkservo::network {
// How gtest prints a case (instead of its bytes).
inline void PrintTo(const OpCase& op, std::ostream* out) {
  *out << op.name << " " << op_kind(op.params) << " " << op.input.str();
}
}  // namespace vkservo::network

namespace vkservo::testing {

// fp32 accumulation of K terms in random order has an error near eps * sqrt(K) times the
// sum of the terms' magnitudes (eps = 6e-8): under 3e-6 even for fc6's K = 6912. 1e-5
// leaves room for a device's different summation order and is still far below any
// indexing or padding mistake, which shows up as errors of order 1.
inline constexpr double kFp32Tolerance = 1e-5;

inline reference::OpCheck expect_matches_reference(
    runtime::Context& context, const network::OpCase& op, uint32_t seed, double tolerance = kFp32Tolerance,
    const network::KernelPolicy& policy = network::KernelPolicy::from_environment()) {
  const reference::OpData data = reference::random_op_data(op, seed);
  reference::OpCheck check = reference::check_op(context, op, data, 1, policy);
  EXPECT_LE(check.comparison.max_error, tolerance) << op.name << " (" << network::op_kind(op.params) << ", input "
                                                   << op.input.str() << "): " << check.comparison.str();
  return check;
}

inline std::string case_name(const ::testing::TestParamInfo<network::OpCase>& info) { return info.param.name; }

// LRN and pooling in each of their variants (storage-buffer and texel reads).
using WindowVariantCase = std::tuple<network::WindowKernel, network::OpCase>;
// Every LRN descriptor (network/kernel_variants.hpp; pooling's have the same names, a test holds them equal).
inline std::vector<network::WindowKernel> window_variants() {
  std::vector<network::WindowKernel> kernels;
  for (const network::KernelVariant* v : network::variants_of(network::VariantOp::lrn))
    kernels.push_back(static_cast<network::WindowKernel>(v->kernel));
  return kernels;
}
inline const auto kWindowKernels = ::testing::ValuesIn(window_variants());
inline std::string window_case_name(const ::testing::TestParamInfo<WindowVariantCase>& info) {
  return std::string(network::name(std::get<0>(info.param))) + "_" + std::get<1>(info.param).name;
}
// Runs the case in its variant (skipped, saying so, where the device has no texel buffers).
inline void expect_variant_matches_reference(runtime::Context& context, const WindowVariantCase& param, uint32_t seed,
                                             double tolerance) {
  const auto& [kernel, op] = param;
  if (!network::runs_on(kernel, context.info().texel_buffers))
    GTEST_SKIP() << context.info().name << " has no R32F texel buffers: the texel variant is not tested here";
  if (kernel == network::WindowKernel::texel && op.input.elements() > context.info().max_texel_buffer_elements)
    GTEST_SKIP() << "the texel variant would bind " << op.input.elements() << " texels, past maxTexelBufferElements "
                 << context.info().max_texel_buffer_elements << " (VKSERVO_LIMITS)";
  network::KernelPolicy policy;
  policy.window = kernel;
  expect_matches_reference(context, op, seed, tolerance, policy);
}

}  // namespace vkservo::testing
