// The head's tail of small dense layers as one dispatch (dense_chain.comp) against a
// double-precision reference computed here, and fp16 storage against the fp32 chain (the
// program fused against unfused: siamese_program_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "op_test_util.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/dense_chain_layer.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vkservo/runtime/device_info.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::DenseChainLayer;
using network::DenseParams;
using network::LayerDesc;
using network::Precision;

struct ChainCase {
  std::string name;
  uint32_t batch;
  std::vector<uint32_t> widths;  // the input, then each layer's output
};

// Widths past 4k (the padded texels), past the 256 lanes, and the paper's tails.
std::vector<ChainCase> chain_cases() {
  return {{"three_to_pose", 1, {64, 37, 20, 7}},
          {"paper_w025_tail", 1, {512, 256, 128, 64, 32, 7}},
          {"batch3_odd", 3, {36, 300, 5, 9}},
          {"eight_layers", 2, {8, 9, 10, 11, 12, 13, 14, 15, 7}},
          {"one_layer", 4, {1024, 7}}};
}

float half_value(float v) { return static_cast<float>(cv::float16_t(v)); }

std::vector<LayerDesc> random_layers(const ChainCase& c, uint32_t seed, bool half_values) {
  std::mt19937 rng(seed);
  std::vector<LayerDesc> layers;
  for (size_t l = 0; l + 1 < c.widths.size(); ++l) {
    std::uniform_real_distribution<float> dist(-1.0f / std::sqrt(float(c.widths[l])),
                                               1.0f / std::sqrt(float(c.widths[l])));
    LayerDesc layer{
        "fc" + std::to_string(l), DenseParams{c.widths[l + 1], l % 2 == 0 && l + 2 < c.widths.size()}, {}, {}};
    layer.weight.resize(size_t{c.widths[l]} * c.widths[l + 1]);
    layer.bias.resize(c.widths[l + 1]);
    for (float& w : layer.weight) w = half_values ? half_value(dist(rng)) : dist(rng);
    for (float& b : layer.bias) b = dist(rng);
    layers.push_back(std::move(layer));
  }
  return layers;
}

std::vector<double> reference(const std::vector<LayerDesc>& layers, uint32_t batch, std::vector<double> x) {
  for (const LayerDesc& layer : layers) {
    const auto& p = std::get<DenseParams>(layer.params);
    const size_t in = layer.weight.size() / p.out_features;
    std::vector<double> y(size_t{batch} * p.out_features);
    for (uint32_t s = 0; s < batch; ++s)
      for (uint32_t o = 0; o < p.out_features; ++o) {
        double sum = layer.bias[o];
        for (size_t i = 0; i < in; ++i) sum += double(layer.weight[o * in + i]) * x[s * in + i];
        y[s * p.out_features + o] = p.relu ? std::max(sum, 0.0) : sum;
      }
    x = std::move(y);
  }
  return x;
}

std::vector<float> run_chain(runtime::Context& context, const ChainCase& c, std::vector<LayerDesc> layers,
                             const std::vector<float>& input, Precision precision) {
  network::KernelPolicy policy;
  policy.tuning = network::Tuning::off;
  policy.precision = precision;
  network::LayerChain chain(context, {c.batch, c.widths.front(), 1, 1}, false, policy);
  chain.add<DenseChainLayer>(std::move(layers), precision);
  chain.build();
  return chain.run(input);
}

class DenseChain : public VulkanTest, public ::testing::WithParamInterface<ChainCase> {
 protected:
  void SetUp() override {
    VulkanTest::SetUp();
    if (IsSkipped()) return;
    // Two copies of the widest input in shared memory (the program fuses only what fits: DenseChainStart).
    const ChainCase& c = GetParam();
    uint32_t widest = 0;
    for (size_t l = 0; l + 1 < c.widths.size(); ++l) widest = std::max(widest, (c.widths[l] + 3) / 4);
    if (2ull * c.batch * widest * 16 > context().info().max_compute_shared_memory_size)
      GTEST_SKIP() << "this chain's activations do not fit the device's shared memory (VKSERVO_LIMITS)";
  }
};

TEST_P(DenseChain, MatchesADoublePrecisionReference) {
  const ChainCase& c = GetParam();
  if (!context().info().texel_buffers) GTEST_SKIP() << "the chain reads texel buffers";
  const auto layers = random_layers(c, seed(), false);
  std::mt19937 rng(seed() + 1);
  std::uniform_real_distribution<float> dist(-2, 2);
  std::vector<float> input(size_t{c.batch} * c.widths.front());
  for (float& v : input) v = dist(rng);
  const std::vector<double> expected = reference(layers, c.batch, {input.begin(), input.end()});
  const std::vector<float> got = run_chain(context(), c, layers, input, Precision::fp32);
  ASSERT_EQ(got.size(), expected.size());
  // Up to 8 fp32 layers of sums of <= 1024 terms of magnitude ~1: 1e-5 of the largest output.
  double largest = 0;
  for (double v : expected) largest = std::max(largest, std::abs(v));
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-5 * std::max(largest, 1.0)) << i;
}

// With half-valued weights and input, fp16 storage loses nothing until the output, rounded
// once (the chain hands fp32 activations between its layers): the fp32 chain's output
// rounded to fp16, within half a unit of fp16 plus the fp32 tolerance.
TEST_P(DenseChain, Fp16StorageRoundsOnlyTheOutput) {
  const ChainCase& c = GetParam();
  const runtime::DeviceInfo& device = context().info();
  if (!(device.texel_buffers && device.texel_buffers_fp16 && device.storage_buffer_16bit))
    GTEST_SKIP() << device.name << " cannot hold the chain's activations in fp16";
  const auto layers = random_layers(c, seed(), true);
  std::mt19937 rng(seed() + 1);
  std::uniform_real_distribution<float> dist(-2, 2);
  std::vector<float> input(size_t{c.batch} * c.widths.front());
  for (float& v : input) v = half_value(dist(rng));
  const std::vector<float> full = run_chain(context(), c, layers, input, Precision::fp32);
  const std::vector<float> half = run_chain(context(), c, layers, input, Precision::fp16);
  ASSERT_EQ(full.size(), half.size());
  for (size_t i = 0; i < full.size(); ++i)
    EXPECT_NEAR(half[i], full[i], std::abs(full[i]) / 2048 + 1e-5 + 1.0 / (1 << 24)) << i;
}

INSTANTIATE_TEST_SUITE_P(Shapes, DenseChain, ::testing::ValuesIn(chain_cases()),
                         [](const ::testing::TestParamInfo<ChainCase>& info) { return info.param.name; });

TEST(DenseChainStart, TakesTheTailOfSmallLayersFromAnInputOf4k) {
  runtime::DeviceInfo device;
  device.texel_buffers = true;
  device.max_compute_shared_memory_size = 32768;
  auto head = random_layers({"", 1, {6912, 1024, 512, 256, 130, 7}}, 1, false);
  // 6912 x 1024 is past the chain's bound: the tail from the 1024 -> 512 layer (512k
  // multiplies) is too, so the chain starts at 512 -> 256.
  EXPECT_EQ(DenseChainLayer::dense_chain_start(head, 1, device, Precision::fp32), 2u);
  device.texel_buffers = false;
  EXPECT_EQ(DenseChainLayer::dense_chain_start(head, 1, device, Precision::fp32), head.size());
  device.texel_buffers = true;
  device.max_compute_shared_memory_size = 2 * 64 * 16;  // two copies of 256 inputs fit, of 512 do not
  EXPECT_EQ(DenseChainLayer::dense_chain_start(head, 1, device, Precision::fp32), 3u);
  // A tail starting on 130 inputs (not 4k) starts one layer later, and one layer is no chain.
  auto odd = random_layers({"", 1, {512, 130, 7}}, 1, false);
  EXPECT_EQ(DenseChainLayer::dense_chain_start(odd, 1, device, Precision::fp32), odd.size());
}

class DenseChainErrors : public VulkanTest {};
TEST_F(DenseChainErrors, LayersThatDoNotJoinAreRefusedNamingThem) {
  auto layers = random_layers({"", 1, {8, 4, 7}}, 1, false);
  layers[1].weight.resize(5 * 7);  // takes 5 features where the layer before gives 4
  network::WeightArena arena(context());
  try {
    DenseChainLayer chain(context(), arena, layers);
    FAIL() << "a chain of 8 -> 4 then 5 -> 7 was made";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("fc1"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vkservo::testing
