#include <gtest/gtest.h>

#include "op_test_util.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/dense_layer.hpp"
#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::DenseParams;
using network::OpCase;
using network::Shape4;

std::vector<OpCase> cases() {
  std::vector<OpCase> result;
  for (uint32_t batch : {1u, 2u})
    for (OpCase op : network::paper_op_cases(2, batch))
      if (std::holds_alternative<DenseParams>(op.params)) {
        op.name += "_batch" + std::to_string(batch);
        result.push_back(op);
      }
  result.push_back({"odd_1001_to_37", {1, 1001, 1, 1}, DenseParams{37, false}});
  result.push_back({"flattened_4d_input", {2, 5, 3, 7}, DenseParams{65, true}});
  result.push_back({"batch3", {3, 130, 1, 1}, DenseParams{3, true}});
  result.push_back({"batch4_one_feature", {4, 1, 1, 1}, DenseParams{5, false}});
  // In multiples of 4, as the texel kernel takes them, with a tail past its 8-texel unroll.
  result.push_back({"batch3_132_to_9", {3, 132, 1, 1}, DenseParams{9, true}});
  result.push_back({"batch2_4d_input_36", {2, 4, 3, 3}, DenseParams{70, false}});
  result.push_back({"four_features_to_65", {1, 4, 1, 1}, DenseParams{65, true}});
  return result;
}

class Dense : public VulkanTest, public ::testing::WithParamInterface<OpCase> {};
TEST_P(Dense, MatchesReference) { expect_matches_reference(context(), GetParam(), seed()); }
INSTANTIATE_TEST_SUITE_P(Shapes, Dense, ::testing::ValuesIn(cases()), case_name);

// Each dense kernel forced: the texel GEMV on the cases whose inputs are a multiple of 4
// (it refuses the others, below), the portable kernel on all.
using DenseVariantCase = std::tuple<network::DenseKernel, OpCase>;
// Every dense descriptor (network/kernel_variants.hpp).
std::vector<network::DenseKernel> dense_variants() {
  std::vector<network::DenseKernel> kernels;
  for (const network::KernelVariant* v : network::variants_of(network::VariantOp::dense))
    kernels.push_back(static_cast<network::DenseKernel>(v->kernel));
  return kernels;
}
class DenseVariant : public VulkanTest, public ::testing::WithParamInterface<DenseVariantCase> {};
TEST_P(DenseVariant, MatchesReference) {
  const auto& [kernel, op] = GetParam();
  if (!network::DenseLayer::runs_on(kernel, context().info(), op.input.features(), op.input.elements()) ||
      (kernel == network::DenseKernel::texel && op.input.features() / 4 > context().info().max_texel_buffer_elements))
    GTEST_SKIP() << "the " << network::name(kernel) << " kernel cannot take " << op.input.features() << " features on "
                 << context().info().name << " (texel: multiples of 4, with texel buffers)";
  network::KernelPolicy policy;
  policy.dense = kernel;
  expect_matches_reference(context(), op, seed(), kFp32Tolerance, policy);
}
INSTANTIATE_TEST_SUITE_P(Shapes, DenseVariant,
                         ::testing::Combine(::testing::ValuesIn(dense_variants()), ::testing::ValuesIn(cases())),
                         [](const ::testing::TestParamInfo<DenseVariantCase>& info) {
                           return std::string(network::name(std::get<0>(info.param))) + "_" +
                                  std::get<1>(info.param).name;
                         });

class DenseKernelChoice : public VulkanTest {};

TEST_F(DenseKernelChoice, TexelWhereTheInputsAreAMultipleOf4AndRefusedWhenForcedOtherwise) {
  if (!context().info().texel_buffers) GTEST_SKIP() << context().info().name << " has no texel buffers";
  network::WeightArena weights(context());
  const network::DenseLayer texel(context(), weights, "fc_texel", DenseParams{3, false}, std::vector<float>(3 * 8, 1.f),
                                  {});
  EXPECT_EQ(texel.kernel(), network::DenseKernel::texel);
  const network::DenseLayer odd(context(), weights, "fc_odd", DenseParams{3, false}, std::vector<float>(3 * 7, 1.f),
                                {});
  EXPECT_EQ(odd.kernel(), network::DenseKernel::portable);
  try {
    network::DenseLayer forced(context(), weights, "fc_forced", DenseParams{3, false}, std::vector<float>(3 * 7, 1.f),
                               {}, network::DenseKernel::texel);
    FAIL() << "the texel kernel was accepted for 7 inputs";
  } catch (const ShaderError& error) {
    EXPECT_NE(std::string(error.what()).find("layer fc_forced (Dense): kernel 'texel' cannot run on 7 inputs"),
              std::string::npos)
        << error.what();
  }
}

// A device whose maxStorageBufferRange (portable kernel) or maxTexelBufferElements (texel
// kernel) is smaller than the weights: the layer splits them by rows into chunks, one
// binding and one dispatch each.
class DenseSplit : public ::testing::Test {
 protected:
  void check_split(uint64_t range, const OpCase& op, size_t expected_chunks) {
    check_split(range, op, expected_chunks, network::DenseKernel::portable);
    check_split(range, op, expected_chunks, network::DenseKernel::texel);
  }
  // `range` in bytes; the texel kernel gets range / 16 RGBA32F texels.
  void check_split(uint64_t range, const OpCase& op, size_t expected_chunks, network::DenseKernel kernel) {
    SCOPED_TRACE(std::string(network::name(kernel)) + " kernel");
    runtime::ContextOptions options = validated_options(&messages_);
    options.limits.max_storage_buffer_range = range;
    options.limits.max_texel_buffer_elements = range / 16;
    std::unique_ptr<runtime::Context> context;
    try {
      context = std::make_unique<runtime::Context>(options);
    } catch (const DeviceError& error) {
      VKSERVO_SKIP_WITHOUT_DEVICE(error.what());
    }
    EXPECT_EQ(context->info().max_storage_buffer_range, range);
    const reference::OpData data = reference::random_op_data(op, 0x5eed + static_cast<uint32_t>(range));
    network::KernelPolicy policy;
    policy.dense = kernel;
    const reference::OpCheck check = reference::check_op(*context, op, data, 1, policy);
    EXPECT_EQ(check.dispatches, expected_chunks);
    EXPECT_LE(check.comparison.max_error, kFp32Tolerance) << check.comparison.str();
    for (const std::string& message : messages_) ADD_FAILURE() << message;
  }
  std::vector<std::string> messages_;
};

TEST_F(DenseSplit, Fc6OverALowered16MiBLimitRunsInSevenChunks) {
  // 4096 x 6912 floats = 108 MiB; 16 MiB holds 606 rows of 27 648 bytes, so
  // ceil(4096 / 606) = 7 chunks, the rows spread evenly (586 at most).
  check_split(16ull << 20, {"fc6_split", {2, 6912, 1, 1}, DenseParams{4096, true}}, 7);
}

TEST_F(DenseSplit, UnevenRowsOverATinyLimit) {
  // 101 rows of 300 floats (1200 bytes); 10 000 bytes hold 8 rows: 13 chunks.
  check_split(10000, {"uneven_split", {1, 300, 1, 1}, DenseParams{101, false}}, 13);
}

TEST_F(DenseSplit, ARowLargerThanTheLimitIsRefused) {
  runtime::ContextOptions options = validated_options(&messages_);
  options.limits.max_storage_buffer_range = 1024;
  std::unique_ptr<runtime::Context> context;
  try {
    context = std::make_unique<runtime::Context>(options);
  } catch (const DeviceError& error) {
    VKSERVO_SKIP_WITHOUT_DEVICE(error.what());
  }
  network::WeightArena weights(*context);
  try {
    network::DenseLayer layer(*context, weights, "wide", DenseParams{2, false}, std::vector<float>(2 * 300, 1.0f), {},
                              network::DenseKernel::portable);
    FAIL() << "a 1200-byte row was accepted under a 1024-byte limit";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("maxStorageBufferRange"), std::string::npos) << error.what();
  }
  options.limits.max_texel_buffer_elements = 64;
  runtime::Context texel_limited(options);
  network::WeightArena texel_weights(texel_limited);
  try {
    network::DenseLayer layer(texel_limited, texel_weights, "wide", DenseParams{2, false},
                              std::vector<float>(2 * 300, 1.0f), {}, network::DenseKernel::texel);
    FAIL() << "a 75-texel row was accepted under a 64-texel limit";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("maxTexelBufferElements"), std::string::npos) << error.what();
  }
}

class DenseErrors : public VulkanTest {};

TEST_F(DenseErrors, WrongFeatureCountIsRefused) {
  network::LayerChain chain(context(), {1, 100, 1, 1});
  chain.add<network::DenseLayer>("fc_bad", DenseParams{4, false}, std::vector<float>(4 * 99, 0.1f),
                                 std::vector<float>{});
  try {
    chain.build();
    FAIL() << "100 features were accepted by weights for 99";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("fc_bad"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("99"), std::string::npos) << error.what();
  }
}

TEST_F(DenseErrors, BatchOverFourIsRefused) {
  network::LayerChain chain(context(), {5, 8, 1, 1});
  chain.add<network::DenseLayer>("fc_batch", DenseParams{2, false}, std::vector<float>(16, 0.1f), std::vector<float>{});
  EXPECT_THROW(chain.build(), InputError);
}

TEST_F(DenseErrors, WeightsThatDoNotFormRowsAreRefused) {
  network::WeightArena weights(context());
  EXPECT_THROW(network::DenseLayer(context(), weights, "fc", DenseParams{3, false}, std::vector<float>(10, 0.f), {}),
               InputError);
  EXPECT_THROW(network::DenseLayer(context(), weights, "fc", DenseParams{0, false}, std::vector<float>(10, 0.f), {}),
               InputError);
}

TEST_F(DenseErrors, WrongInputSizeAtRunIsRefused) {
  network::LayerChain chain(context(), {1, 8, 1, 1});
  chain.add<network::DenseLayer>("fc", DenseParams{2, false}, std::vector<float>(16, 0.1f), std::vector<float>{});
  std::vector<float> input(7, 1.0f);
  EXPECT_THROW(chain.run(input), InputError);
}

}  // namespace
}  // namespace vkservo::testing
