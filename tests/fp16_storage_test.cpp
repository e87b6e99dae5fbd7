// --precision fp16-weights (conv and dense weights held as fp16) and fp16 (every
// activation too); arithmetic in fp32 in both.
//
// Two independent checks per kernel variant and precision, on fresh random data:
//  - exact semantics: with weights (and, at fp16, inputs) that are already fp16 values
//    (rounded here by OpenCV's cv::float16_t, not by the library's converter), holding
//    them as fp16 loses nothing: the device must match the CPU reference within the fp32
//    tolerance, plus at fp16 the rounding of the output itself (u = 2^-11 of its value).
//    A wrong conversion, a misread half or a texel format mix-up gives errors of order 1.
//  - the rounding bound: on values that are not fp16 values, each product w * x gains a
//    relative error of at most u per rounded factor, so the error is at most a few u
//    times the sum of the terms' magnitudes, the scale the comparison divides by.
// And the weights really take half the bytes (the biases stay fp32).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <span>
#include <utility>

#include "op_test_util.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/conv2d_layer.hpp"
#include "vkservo/network/dense_layer.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::Conv2dParams;
using network::DenseParams;
using network::LrnParams;
using network::OpCase;
using network::Precision;

constexpr double kHalfRoundoff = 1.0 / 2048;  // 2^-11

// Shapes that cover each variant's edges: tiles cut short, groups, strides, 11x11, 3x3
// stride 1 (Winograd), rows past the texel kernel's unroll, LRN windows past the channels.
std::vector<OpCase> conv_cases() {
  using network::square_conv;
  return {OpCase{"k5_s3_groups3", {1, 9, 21, 20}, square_conv(27, 5, 3, 2, 3, true)},
          OpCase{"k11_s4_like_conv1", {1, 3, 63, 61}, square_conv(24, 11, 4, 0, 1, false)},
          OpCase{"k3_s1_pad1_groups2", {2, 32, 11, 13}, square_conv(40, 3, 1, 1, 2, true)}};
}
std::vector<OpCase> dense_cases() {
  return {OpCase{"odd_1001_to_37", {1, 1001, 1, 1}, DenseParams{37, false}},
          OpCase{"batch2_1728_to_260", {2, 1728, 1, 1}, DenseParams{260, true}},
          OpCase{"batch3_132_to_9", {3, 132, 1, 1}, DenseParams{9, true}}};
}
std::vector<OpCase> window_cases() {
  return {OpCase{"pool3_s2_ceil", {2, 5, 13, 11}, network::square_pool(3, 2, true)},
          OpCase{"lrn5_strong_alpha", {2, 16, 7, 9}, LrnParams{5, 2.0f, 0.75f, 1.0f}},
          OpCase{"lrn7_beyond_channels", {1, 3, 9, 9}, LrnParams{7, 3.0f, 1.0f, 0.5f}}};
}

// Every descriptor (network/kernel_variants.hpp) at both fp16 precisions, on the cases of its op.
using network::KernelVariant;
using network::VariantOp;
struct Case {
  const KernelVariant* variant;
  OpCase op;
  Precision precision;
};
std::string kernel_name(const KernelVariant& v) { return std::string(name(v.op)) + "_" + std::string(v.name); }
bool is_dense(const KernelVariant& v) { return v.op == VariantOp::dense; }
bool is_window(const KernelVariant& v) { return v.op == VariantOp::lrn || v.op == VariantOp::maxpool2d; }
bool is_winograd(const KernelVariant& v) { return &v == &network::variant_of(network::ConvKernel::winograd); }

std::vector<Case> cases() {
  std::vector<Case> result;
  for (const KernelVariant& v : network::kernel_variants()) {
    // LRN and pooling hold no weights: fp16 activations only.
    for (Precision precision : {Precision::fp16_weights, Precision::fp16}) {
      if (is_window(v) && precision == Precision::fp16_weights) continue;
      const std::vector<OpCase> ops = v.op == VariantOp::conv2d ? conv_cases()
                                      : is_dense(v)             ? dense_cases()
                                                                : window_cases();
      for (const OpCase& op : ops)
        if (network::variant_op(op.params) == v.op && network::serves(v, op.params, op.input.features()))
          result.push_back({&v, op, precision});
    }
  }
  return result;
}

network::KernelPolicy policy_for(const KernelVariant& v, Precision precision) {
  network::KernelPolicy policy;
  policy.tuning = network::Tuning::off;
  policy.precision = precision;
  if (is_dense(v)) policy.dense = static_cast<network::DenseKernel>(v.kernel);
  else if (is_window(v)) policy.window = static_cast<network::WindowKernel>(v.kernel);
  else policy.conv = static_cast<network::ConvKernel>(v.kernel);
  return policy;
}

float to_half_and_back(float v) { return static_cast<float>(cv::float16_t(v)); }

class Fp16Storage : public VulkanTest, public ::testing::WithParamInterface<Case> {
 protected:
  void SetUp() override {
    VulkanTest::SetUp();
    if (IsSkipped()) return;
    const Case& c = GetParam();
    const runtime::DeviceInfo& device = context().info();
    const network::KernelPolicy policy = policy_for(*c.variant, c.precision);
    bool runs = true;
    if (is_dense(*c.variant))
      runs =
          network::DenseLayer::runs_on(policy.dense, device, c.op.input.features(), c.op.input.elements(), c.precision);
    else if (!is_window(*c.variant))
      runs = network::Conv2dLayer::runs_on(policy.conv, device, std::get<Conv2dParams>(c.op.params), c.precision);
    else
      runs =
          network::device_has(*c.variant, device) && network::precision_limit(*c.variant, device, c.precision).empty();
    if (!runs)
      GTEST_SKIP() << device.name << " cannot run " << kernel_name(*c.variant) << " at precision "
                   << network::name(c.precision) << " (vkservo devices says why)";
  }
};

// The weight bytes the layer holds at `precision` (made, not run: no pipeline is built).
uint64_t stored_weight_bytes(runtime::Context& context, const Case& c, const reference::OpData& data,
                             Precision precision) {
  network::WeightArena arena(context);
  const network::KernelPolicy policy = policy_for(*c.variant, precision);
  if (is_dense(*c.variant))
    network::DenseLayer(context, arena, c.op.name, std::get<DenseParams>(c.op.params), data.weight, data.bias,
                        policy.dense, c.op.input, precision);
  else
    network::Conv2dLayer(context, arena, c.op.name, std::get<Conv2dParams>(c.op.params), data.weight, data.bias,
                         policy.conv, c.op.input, precision);
  return arena.bytes();
}

// The bound on the error (relative to the sum of the terms' magnitudes) of holding values
// as fp16, in units of u: one rounding per weight; at fp16 also one per input and one of
// the output (|y| <= the scale): 1u and 3u. Winograd rounds U = G g G^T (and, at fp16,
// its inputs before V = B^T d B), sums the output transform adds back with coefficients
// up to 1: the same argument over its own sums gives a few u; 4u holds with a margin over
// the largest errors measured (0.93u and 0.51u). LRN, y = x (k + a sum x^2)^-beta, gains
// (1 + 2 beta) u from its rounded inputs and u from its own rounding: 4u at beta = 1
// (measured 1.9u); a max is exact on rounded inputs: 1u (measured 0.95u). The direct
// kernels measured under 0.35u (fp16-weights) and 0.6u (fp16).
double rounding_bound(const Case& c) {
  const bool activations = c.precision == Precision::fp16;
  if (is_window(*c.variant)) return std::holds_alternative<LrnParams>(c.op.params) ? 4 : 1;
  if (is_winograd(*c.variant)) return 4;
  return activations ? 3 : 1;
}

// The largest error as a share of what fp16 storage allows, <= 1 to pass: `relative`
// (in u) of each element's scale, plus the fp32 tolerance, plus at fp16 an absolute
// 2 x 2^-24: fp16 holds values under 2^-14 (subnormals) on a fixed step of 2^-24, not a
// relative one, so a tiny input or output is off by up to half that step (LRN's gain on
// its input is at most 1 / bias^beta = 2 here). Also names the worst element.
std::pair<double, std::string> share_of_bound(const reference::Result& expected, std::span<const float> got,
                                              double relative, bool fp16_activations) {
  const double absolute = fp16_activations ? 2.0 / (1 << 24) : 0.0;
  double worst = 0;
  std::string where;
  for (size_t i = 0; i < got.size() && i < expected.value.size(); ++i) {
    const double allowed = (relative * kHalfRoundoff + kFp32Tolerance) * expected.scale[i] + absolute;
    const double share = std::abs(got[i] - expected.value[i]) / allowed;
    if (!(share <= worst)) {
      worst = share;
      where = "element " + std::to_string(i) + ": got " + std::to_string(got[i]) + ", expected " +
              std::to_string(expected.value[i]) + " (scale " + std::to_string(expected.scale[i]) + ")";
    }
  }
  if (got.size() != expected.value.size()) return {INFINITY, "the output has the wrong size"};
  return {worst, where};
}

TEST_P(Fp16Storage, MatchesTheReferenceWithinHalfRounding) {
  const Case& c = GetParam();
  const bool activations = c.precision == Precision::fp16;
  const network::KernelPolicy policy = policy_for(*c.variant, c.precision);
  const reference::OpData data = reference::random_op_data(c.op, seed());
  const reference::OpCheck rounded = reference::check_op(context(), c.op, data, 1, policy);
  const auto [share, where] =
      share_of_bound(reference::reference_output(c.op, data), rounded.output, rounding_bound(c), activations);
  EXPECT_LE(share, 1.0) << "values as drawn, worst at " << where << "; " << rounded.comparison.str();
  // Winograd rounds its transformed weights, which are not half values even when the
  // kernel's are: the bound above is its check.
  if (!is_winograd(*c.variant)) {
    reference::OpData halves = data;
    for (float& w : halves.weight) w = to_half_and_back(w);
    if (activations)
      for (float& x : halves.input) x = to_half_and_back(x);
    const reference::OpCheck exact = reference::check_op(context(), c.op, halves, 1, policy);
    const auto [exact_share, exact_where] =
        share_of_bound(reference::reference_output(c.op, halves), exact.output, activations ? 1 : 0, activations);
    EXPECT_LE(exact_share, 1.0) << "half-valued weights and inputs, worst at " << exact_where << "; "
                                << exact.comparison.str();
  }
  if (is_window(*c.variant)) return;
  const uint64_t bias_bytes = data.bias.empty() ? 0 : data.bias.size() * sizeof(float);
  const uint64_t half = stored_weight_bytes(context(), c, data, c.precision);
  const uint64_t full = stored_weight_bytes(context(), c, data, Precision::fp32);
  EXPECT_EQ(half - bias_bytes, (full - bias_bytes) / 2) << "fp16: " << half << " bytes, fp32: " << full;
  EXPECT_EQ(rounded.stored_weight_bytes, half);
}

INSTANTIATE_TEST_SUITE_P(Variants, Fp16Storage, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.precision == Precision::fp16 ? "fp16_" : "fp16weights_") +
                                  kernel_name(*info.param.variant) + "_" + info.param.op.name;
                         });

class Fp16WeightErrors : public VulkanTest {};

TEST_F(Fp16WeightErrors, AWeightPastHalfRangeIsRefusedNamingIt) {
  if (!context().info().storage_buffer_16bit)
    GTEST_SKIP() << context().info().name << " has no 16-bit storage: the layer is refused before its weights";
  const OpCase op{"huge", {1, 8, 1, 1}, DenseParams{2, false}};
  reference::OpData data = reference::random_op_data(op, seed());
  data.weight[5] = 1e6f;
  try {
    reference::check_op(context(), op, data, 1,
                        policy_for(network::variant_of(network::DenseKernel::portable), Precision::fp16_weights));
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
  for (Precision precision : {Precision::fp16_weights, Precision::fp16})
    for (const KernelVariant* k :
         {&network::variant_of(network::ConvKernel::portable), &network::variant_of(network::DenseKernel::portable),
          &network::variant_of(VariantOp::lrn, network::WindowKernel::portable)}) {
      if (is_window(*k) && precision != Precision::fp16) continue;
      const OpCase op = is_dense(*k) ? dense_cases()[0] : is_window(*k) ? window_cases()[1] : conv_cases()[0];
      for (bool automatic : {true, false}) {
        network::KernelPolicy policy = policy_for(*k, precision);
        if (automatic) policy = network::KernelPolicy{}, policy.precision = precision;
        try {
          reference::check_op(*small, op, reference::random_op_data(op, seed()), 1, policy);
          ADD_FAILURE() << kernel_name(*k) << " ran at " << network::name(precision) << " without 16-bit storage";
        } catch (const ShaderError& e) {
          const std::string what = e.what();
          EXPECT_NE(what.find("layer " + op.name), std::string::npos) << what;
          EXPECT_NE(what.find("storageBuffer16BitAccess"), std::string::npos) << what;
          // Automatic looked at the texel variants too, and says what they lack.
          if (automatic && precision == Precision::fp16_weights) {
            EXPECT_NE(what.find("RGBA16F"), std::string::npos) << what;
          }
        }
      }
    }
}

TEST_F(Fp16WeightErrors, PrecisionNamesParseAndAnUnknownOneIsRefused) {
  EXPECT_EQ(network::parse_precision("fp16-weights", "--precision"), Precision::fp16_weights);
  EXPECT_EQ(network::parse_precision("fp32", "--precision"), Precision::fp32);
  EXPECT_EQ(network::parse_precision("fp16", "--precision"), Precision::fp16);
  EXPECT_EQ(network::name(Precision::fp16_weights), "fp16-weights");
  try {
    network::parse_precision("fp8", "--precision");
    FAIL() << "fp8 was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--precision: unknown value 'fp8' (one of fp32, fp16-weights, fp16)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vkservo::testing
