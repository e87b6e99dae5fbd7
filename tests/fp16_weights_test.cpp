// --precision fp16-weights: conv and dense weights held as fp16, arithmetic in fp32.
//
// Two independent checks per kernel variant, on fresh random data:
//  - exact semantics: with weights that are already fp16 values (rounded here by OpenCV's
//    cv::float16_t, not by the library's converter), holding them as fp16 loses nothing,
//    so the device must match the fp32 CPU reference within the fp32 tolerance. A wrong
//    conversion, a misread half or a texel format mix-up gives errors of order 1.
//  - the rounding bound: on weights that are not fp16 values, each product w * x gains a
//    relative error of at most u = 2^-11 (fp16's unit roundoff), so the error is at most
//    u times the sum of the terms' magnitudes, the scale the comparison divides by.
// And the weights really take half the bytes (the biases stay fp32).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "op_test_util.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/conv2d_layer.hpp"
#include "vkservo/network/dense_layer.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::Conv2dParams;
using network::DenseParams;
using network::OpCase;
using network::Precision;

constexpr double kHalfRoundoff = 1.0 / 2048;  // 2^-11

Conv2dParams conv(uint32_t out, uint32_t k, uint32_t stride, uint32_t pad, uint32_t groups = 1, bool relu = false) {
  Conv2dParams p;
  p.out_channels = out;
  p.kernel_h = p.kernel_w = k;
  p.stride_h = p.stride_w = stride;
  p.pad_top = p.pad_left = p.pad_bottom = p.pad_right = pad;
  p.groups = groups;
  p.relu = relu;
  return p;
}

// Shapes that cover each variant's edges: tiles cut short, groups, strides, 11x11, 3x3
// stride 1 (Winograd), fc-like rows split by the texel kernel's unroll.
std::vector<OpCase> conv_cases() {
  return {OpCase{"k5_s3_groups3", {1, 9, 21, 20}, conv(27, 5, 3, 2, 3, true)},
          OpCase{"k11_s4_like_conv1", {1, 3, 63, 61}, conv(24, 11, 4, 0)},
          OpCase{"k3_s1_pad1_groups2", {2, 32, 11, 13}, conv(40, 3, 1, 1, 2, true)}};
}
std::vector<OpCase> dense_cases() {
  return {OpCase{"odd_1001_to_37", {1, 1001, 1, 1}, DenseParams{37, false}},
          OpCase{"batch2_1728_to_260", {2, 1728, 1, 1}, DenseParams{260, true}},
          OpCase{"batch3_132_to_9", {3, 132, 1, 1}, DenseParams{9, true}}};
}

enum class Kernel { conv_portable, conv_subgroup, conv_texel, conv_texel16, conv_winograd, dense_portable, dense_texel };
struct Case {
  Kernel kernel;
  OpCase op;
};
std::string kernel_name(Kernel k) {
  constexpr const char* names[] = {"conv_portable", "conv_subgroup", "conv_texel", "conv_texel16",
                                   "conv_winograd", "dense_portable", "dense_texel"};
  return names[static_cast<int>(k)];
}
network::ConvKernel conv_kernel(Kernel k) {
  constexpr network::ConvKernel kernels[] = {network::ConvKernel::portable, network::ConvKernel::subgroup,
                                             network::ConvKernel::texel, network::ConvKernel::texel16,
                                             network::ConvKernel::winograd};
  return kernels[static_cast<int>(k)];
}
bool is_dense(Kernel k) { return k == Kernel::dense_portable || k == Kernel::dense_texel; }

std::vector<Case> cases() {
  std::vector<Case> result;
  for (Kernel k : {Kernel::conv_portable, Kernel::conv_subgroup, Kernel::conv_texel, Kernel::conv_texel16,
                   Kernel::conv_winograd})
    for (const OpCase& op : conv_cases())
      if (network::Conv2dLayer::takes(conv_kernel(k), std::get<Conv2dParams>(op.params))) result.push_back({k, op});
  for (Kernel k : {Kernel::dense_portable, Kernel::dense_texel})
    for (const OpCase& op : dense_cases())
      if (k == Kernel::dense_portable || op.input.features() % 4 == 0) result.push_back({k, op});
  return result;
}

network::KernelPolicy policy_for(Kernel k, Precision precision) {
  network::KernelPolicy policy;
  policy.tuning = network::Tuning::off;
  policy.precision = precision;
  if (is_dense(k)) policy.dense = k == Kernel::dense_texel ? network::DenseKernel::texel : network::DenseKernel::portable;
  else policy.conv = conv_kernel(k);
  return policy;
}

float to_half_and_back(float v) { return static_cast<float>(cv::float16_t(v)); }

class Fp16Weights : public VulkanTest, public ::testing::WithParamInterface<Case> {
 protected:
  void SetUp() override {
    VulkanTest::SetUp();
    if (IsSkipped()) return;
    const Case& c = GetParam();
    const runtime::DeviceInfo& device = context().info();
    const bool runs =
        is_dense(c.kernel)
            ? network::DenseLayer::runs_on(policy_for(c.kernel, Precision::fp32).dense, device,
                                           c.op.input.features(), c.op.input.elements(), Precision::fp16_weights)
            : network::Conv2dLayer::runs_on(conv_kernel(c.kernel), device, std::get<Conv2dParams>(c.op.params),
                                            Precision::fp16_weights);
    if (!runs) GTEST_SKIP() << device.name << " cannot hold " << kernel_name(c.kernel) << "'s weights as fp16 (vkservo devices says why)";
  }
};

// The weight bytes the layer holds at `precision` (made, not run: no pipeline is built).
uint64_t stored_weight_bytes(runtime::Context& context, const Case& c, const reference::OpData& data, Precision precision) {
  network::WeightArena arena(context);
  const network::KernelPolicy policy = policy_for(c.kernel, precision);
  if (is_dense(c.kernel))
    network::DenseLayer(context, arena, c.op.name, std::get<DenseParams>(c.op.params), data.weight, data.bias,
                        policy.dense, c.op.input, precision);
  else
    network::Conv2dLayer(context, arena, c.op.name, std::get<Conv2dParams>(c.op.params), data.weight, data.bias,
                         policy.conv, c.op.input, precision);
  return arena.bytes();
}

TEST_P(Fp16Weights, MatchesTheReferenceWithinHalfRoundingInHalfTheBytes) {
  const Case& c = GetParam();
  const network::KernelPolicy policy = policy_for(c.kernel, Precision::fp16_weights);
  const reference::OpData data = reference::random_op_data(c.op, seed());
  // Direct kernels: each weight once, so u bounds the error. Winograd rounds U = G g G^T,
  // whose terms (and V = B^T d B's) are sums the output transform adds back with
  // coefficients up to 1 in magnitude: the same argument over its own sums gives a few u;
  // 4u holds with a margin over the largest error measured here (0.93u; direct kernels 0.4u).
  const double bound = (c.kernel == Kernel::conv_winograd ? 4 : 1) * kHalfRoundoff + kFp32Tolerance;
  const reference::OpCheck rounded = reference::check_op(context(), c.op, data, 1, policy);
  EXPECT_LE(rounded.comparison.max_error, bound) << "weights as drawn: " << rounded.comparison.str();
  // Winograd rounds its transformed weights, which are not half values even when the
  // kernel's are: the bound above is its check.
  if (c.kernel != Kernel::conv_winograd) {
    reference::OpData halves = data;
    for (float& w : halves.weight) w = to_half_and_back(w);
    const reference::OpCheck exact = reference::check_op(context(), c.op, halves, 1, policy);
    EXPECT_LE(exact.comparison.max_error, kFp32Tolerance) << "half-valued weights: " << exact.comparison.str();
  }
  const uint64_t bias_bytes = data.bias.empty() ? 0 : data.bias.size() * sizeof(float);
  const uint64_t half = stored_weight_bytes(context(), c, data, Precision::fp16_weights);
  const uint64_t full = stored_weight_bytes(context(), c, data, Precision::fp32);
  EXPECT_EQ(half - bias_bytes, (full - bias_bytes) / 2) << "fp16: " << half << " bytes, fp32: " << full;
  EXPECT_EQ(rounded.stored_weight_bytes, half);
}

INSTANTIATE_TEST_SUITE_P(Variants, Fp16Weights, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return kernel_name(info.param.kernel) + "_" + info.param.op.name;
                         });

class Fp16WeightErrors : public VulkanTest {};

TEST_F(Fp16WeightErrors, AWeightPastHalfRangeIsRefusedNamingIt) {
  const OpCase op{"huge", {1, 8, 1, 1}, DenseParams{2, false}};
  reference::OpData data = reference::random_op_data(op, seed());
  data.weight[5] = 1e6f;
  try {
    reference::check_op(context(), op, data, 1, policy_for(Kernel::dense_portable, Precision::fp16_weights));
    FAIL() << "a weight of 1e6 was held as fp16";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("huge.weight[5]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("65504"), std::string::npos) << e.what();
  }
}

TEST_F(Fp16WeightErrors, ADeviceWithoutHalfStorageRefusesNamingWhatItLacks) {
  runtime::ContextOptions options = validated_options(&messages_);
  options.limits.fp16 = false;
  std::unique_ptr<runtime::Context> small;
  try {
    small = std::make_unique<runtime::Context>(options);
  } catch (const DeviceError& error) {
    VKSERVO_SKIP_WITHOUT_DEVICE(error.what());
  }
  EXPECT_FALSE(small->info().storage_buffer_16bit);
  EXPECT_FALSE(small->info().texel_buffers_fp16);
  for (Kernel k : {Kernel::conv_portable, Kernel::dense_portable}) {
    const OpCase op = is_dense(k) ? dense_cases()[0] : conv_cases()[0];
    for (bool automatic : {true, false}) {
      network::KernelPolicy policy = policy_for(k, Precision::fp16_weights);
      if (automatic) policy.conv = network::ConvKernel::automatic, policy.dense = network::DenseKernel::automatic;
      try {
        reference::check_op(*small, op, reference::random_op_data(op, seed()), 1, policy);
        ADD_FAILURE() << kernel_name(k) << " held fp16 weights on a device without 16-bit storage";
      } catch (const ShaderError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("layer " + op.name), std::string::npos) << what;
        EXPECT_NE(what.find("storageBuffer16BitAccess"), std::string::npos) << what;
        if (automatic) {
          EXPECT_NE(what.find("RGBA16F"), std::string::npos) << what;
        }
      }
    }
  }
}

TEST_F(Fp16WeightErrors, PrecisionNamesParseAndAnUnknownOneIsRefused) {
  EXPECT_EQ(network::parse_precision("fp16-weights", "--precision"), Precision::fp16_weights);
  EXPECT_EQ(network::parse_precision("fp32", "--precision"), Precision::fp32);
  EXPECT_EQ(network::name(Precision::fp16_weights), "fp16-weights");
  try {
    network::parse_precision("fp8", "--precision");
    FAIL() << "fp8 was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--precision: unknown value 'fp8' (one of fp32, fp16-weights)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vkservo::testing
