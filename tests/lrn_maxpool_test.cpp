// LRN then max pooling fused into one pass (lrn_maxpool_texel.comp) against the CPU
// reference of the two ops in turn, and at fp16 against the unfused pair (the program
// fused against unfused: siamese_program_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cpu_ops.hpp"
#include "op_test_util.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vkservo/network/lrn_layer.hpp"
#include "vkservo/network/lrn_maxpool_layer.hpp"
#include "vkservo/network/maxpool2d_layer.hpp"
#include "vkservo/runtime/device_info.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::LrnMaxPoolLayer;
using network::LrnParams;
using network::MaxPool2dParams;
using network::Precision;
using network::Shape4;

struct FusedCase {
  std::string name;
  Shape4 input;
  LrnParams lrn;
  MaxPool2dParams pool;
};

MaxPool2dParams padded_pool() {
  MaxPool2dParams p = network::square_pool(3, 2, false);
  p.pad_top = p.pad_left = p.pad_bottom = p.pad_right = 1;
  return p;
}

// The paper's two pairs (after conv1 and conv2), windows past the channels, ceil-mode
// and padded pooling, beta other than 0.75, channels not a multiple of the 4 per invocation.
std::vector<FusedCase> cases() {
  return {{"paper_pool1", {2, 96, 55, 55}, {5, 1e-4f, 0.75f, 1.0f}, network::square_pool(3, 2, true)},
          {"paper_pool2", {1, 256, 27, 27}, {5, 1e-4f, 0.75f, 1.0f}, network::square_pool(3, 2, true)},
          {"strong_alpha_odd_channels", {2, 13, 11, 9}, {5, 2.0f, 0.75f, 1.0f}, network::square_pool(3, 2, true)},
          {"beta_one_window_past_channels", {1, 3, 9, 10}, {7, 3.0f, 1.0f, 0.5f}, network::square_pool(2, 2, false)},
          {"padded_pool_even_size", {1, 6, 8, 7}, {4, 1.5f, 0.6f, 2.0f}, padded_pool()}};
}

std::vector<float> run(runtime::Context& context, const FusedCase& c, const std::vector<float>& input,
                       Precision precision, bool fused) {
  network::KernelPolicy policy;
  policy.tuning = network::Tuning::off;
  policy.precision = precision;
  network::LayerChain chain(context, c.input, false, policy);
  if (fused) {
    chain.add<LrnMaxPoolLayer>("lrn+pool", c.lrn, c.pool, c.input, precision);
  } else {
    chain.add<network::LrnLayer>("lrn", c.lrn, network::WindowKernel::automatic, c.input, precision);
    chain.add<network::MaxPool2dLayer>("pool", c.pool, network::WindowKernel::automatic, c.input, precision);
  }
  chain.build();
  return chain.run(input);
}

class LrnMaxPool : public VulkanTest, public ::testing::WithParamInterface<FusedCase> {
 protected:
  void SetUp() override {
    VulkanTest::SetUp();
    if (IsSkipped()) return;
    if (!LrnMaxPoolLayer::fusable(GetParam().pool, context().info(), Precision::fp32, GetParam().input))
      GTEST_SKIP() << context().info().name << " cannot run the pair fused (texel reads, VKSERVO_LIMITS)";
  }
  std::vector<float> random_input() {
    std::mt19937 rng(seed());
    std::uniform_real_distribution<float> dist(-3, 3);
    std::vector<float> x(GetParam().input.elements());
    for (float& v : x) v = dist(rng);
    return x;
  }
};

// The same operations as the unfused kernels, so the same bound: the reference's scale
// times the fp32 tolerance.
TEST_P(LrnMaxPool, MatchesTheReferenceOfLrnThenPooling) {
  const FusedCase& c = GetParam();
  const std::vector<float> x = random_input();
  const reference::Result normalised = reference::lrn(c.input, x, c.lrn);
  const reference::Result expected = reference::maxpool2d(normalised.shape, normalised.as_float(), c.pool);
  const std::vector<float> got = run(context(), c, x, Precision::fp32, true);
  ASSERT_EQ(got.size(), expected.value.size());
  for (size_t i = 0; i < got.size(); ++i)
    ASSERT_NEAR(got[i], expected.value[i], kFp32Tolerance * expected.scale[i] + 1e-7) << c.name << " element " << i;
}

// At fp16 the unfused pair rounds the LRN's output before pooling and the fused pass does
// not: with the output's own rounding in both, they differ by at most one unit of fp16
// (2^-10 relative).
TEST_P(LrnMaxPool, Fp16DiffersFromTheUnfusedPairByOneRounding) {
  const FusedCase& c = GetParam();
  const runtime::DeviceInfo& device = context().info();
  if (!LrnMaxPoolLayer::fusable(c.pool, device, Precision::fp16, c.input))
    GTEST_SKIP() << device.name << " cannot hold fp16 activations through texels";
  const std::vector<float> x = random_input();
  const std::vector<float> fused = run(context(), c, x, Precision::fp16, true);
  const std::vector<float> pair = run(context(), c, x, Precision::fp16, false);
  ASSERT_EQ(fused.size(), pair.size());
  for (size_t i = 0; i < fused.size(); ++i)
    ASSERT_NEAR(fused[i], pair[i], std::abs(pair[i]) / 1024 + 1e-6) << c.name << " element " << i;
}

INSTANTIATE_TEST_SUITE_P(Shapes, LrnMaxPool, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<FusedCase>& info) { return info.param.name; });

class LrnMaxPoolErrors : public VulkanTest {};
TEST_F(LrnMaxPoolErrors, BadParametersAndAWindowPastSevenAreRefused) {
  EXPECT_THROW(LrnMaxPoolLayer(context(), "p", LrnParams{0, 1e-4f, 0.75f, 1.0f}, network::square_pool(3, 2, true)),
               InputError);
  EXPECT_THROW(LrnMaxPoolLayer(context(), "p", LrnParams{}, network::square_pool(9, 2, true)), InputError);
  EXPECT_FALSE(LrnMaxPoolLayer::fusable(network::square_pool(9, 2, true), context().info(), Precision::fp32, {}));
}

}  // namespace
}  // namespace vkservo::testing
