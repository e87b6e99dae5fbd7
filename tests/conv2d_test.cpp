#include <gtest/gtest.h>

#include "op_test_util.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/conv2d_layer.hpp"
#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vkservo/runtime/sequence.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::Conv2dParams;
using network::OpCase;
using network::Shape4;

Conv2dParams conv(uint32_t out, uint32_t kh, uint32_t kw, uint32_t stride, std::array<uint32_t, 4> pads,
                  uint32_t groups = 1, bool relu = false, uint32_t dilation = 1) {
  Conv2dParams p;
  p.out_channels = out;
  p.kernel_h = kh;
  p.kernel_w = kw;
  p.stride_h = p.stride_w = stride;
  p.pad_top = pads[0];
  p.pad_left = pads[1];
  p.pad_bottom = pads[2];
  p.pad_right = pads[3];
  p.groups = groups;
  p.relu = relu;
  p.dilation_h = p.dilation_w = dilation;
  return p;
}

std::vector<OpCase> paper_convs(uint32_t batch) {
  std::vector<OpCase> cases;
  for (OpCase op : network::paper_op_cases(batch))
    if (std::holds_alternative<Conv2dParams>(op.params)) {
      op.name += "_batch" + std::to_string(batch);
      cases.push_back(op);
    }
  return cases;
}

class PaperConv : public VulkanTest, public ::testing::WithParamInterface<OpCase> {};
TEST_P(PaperConv, MatchesReference) { expect_matches_reference(context(), GetParam(), seed()); }
INSTANTIATE_TEST_SUITE_P(Batch1, PaperConv, ::testing::ValuesIn(paper_convs(1)), case_name);
INSTANTIATE_TEST_SUITE_P(Batch2, PaperConv, ::testing::ValuesIn(paper_convs(2)), case_name);

// Odd sizes, pixel counts and channel counts that are not multiples of the workgroup
// (64 tiles) or of the 4 or 8 channels an invocation computes, asymmetric padding, every
// stride and group count the paper uses and some it does not. The geometry cases have at
// least 8 channels per group, so every variant computes whole tiles of them; k3_s1_pad1,
// depthwise and batch3_groups2 (fewer) cover tiles cut short by the group's end.
std::vector<OpCase> odd_convs() {
  return {OpCase{"k3_s1_pad1", {1, 3, 17, 23}, conv(5, 3, 3, 1, {1, 1, 1, 1})},
          OpCase{"k3_s2_asymmetric_pad", {2, 4, 19, 13}, conv(10, 3, 3, 2, {1, 0, 2, 1}, 1, true)},
          OpCase{"k5_s3_groups3", {1, 9, 21, 20}, conv(27, 5, 5, 3, {2, 2, 2, 2}, 3, true)},
          OpCase{"k11_s4_like_conv1", {1, 3, 63, 61}, conv(11, 11, 11, 4, {0, 0, 0, 0})},
          OpCase{"k1_s2_reduction", {2, 10, 9, 11}, conv(11, 1, 1, 2, {0, 0, 0, 0}, 1, true)},
          OpCase{"k2x4_rectangular", {1, 5, 8, 15}, conv(9, 2, 4, 1, {0, 1, 1, 2})},
          OpCase{"dilation2", {1, 4, 16, 16}, conv(18, 3, 3, 1, {2, 2, 2, 2}, 2, false, 2)},
          OpCase{"depthwise", {2, 6, 7, 9}, conv(6, 3, 3, 1, {1, 1, 1, 1}, 6)},
          OpCase{"one_pixel_output", {1, 8, 5, 5}, conv(130, 5, 5, 1, {0, 0, 0, 0})},
          OpCase{"batch3_groups2", {3, 8, 11, 10}, conv(10, 3, 3, 1, {1, 1, 1, 1}, 2, true)},
          OpCase{"groups2_17_channels_each", {1, 6, 9, 30}, conv(34, 3, 3, 1, {1, 1, 1, 1}, 2, true)},
          // 3x3 stride 1 (the Winograd variant's layers): odd output sizes, so tiles of 2x2
          // hang over the edge; asymmetric padding; one output pixel.
          OpCase{"k3_s1_unpadded_odd", {2, 7, 12, 9}, conv(13, 3, 3, 1, {0, 0, 0, 0}, 1, true)},
          OpCase{"k3_s1_asymmetric_pad", {1, 5, 6, 11}, conv(9, 3, 3, 1, {0, 1, 2, 0})},
          OpCase{"k3_s1_one_pixel", {1, 4, 3, 3}, conv(8, 3, 3, 1, {0, 0, 0, 0})}};
}

class OddConv : public VulkanTest, public ::testing::WithParamInterface<OpCase> {};
TEST_P(OddConv, MatchesReference) { expect_matches_reference(context(), GetParam(), seed()); }
INSTANTIATE_TEST_SUITE_P(Shapes, OddConv, ::testing::ValuesIn(odd_convs()), case_name);

// Every convolution kernel variant, forced, on the odd and the paper's cases: whichever a
// device picks (or a tuning record chooses) has been compared with the CPU reference here.
// A variant this device cannot run is skipped with a message (lavapipe runs them all).
using ConvVariantCase = std::tuple<network::ConvKernel, OpCase>;
class ConvVariant : public VulkanTest, public ::testing::WithParamInterface<ConvVariantCase> {};
TEST_P(ConvVariant, MatchesReference) {
  const auto& [kernel, op] = GetParam();
  const runtime::DeviceInfo& device = context().info();
  const Conv2dParams& params = std::get<Conv2dParams>(op.params);
  if (!network::Conv2dLayer::runs_on(kernel, device, params))
    GTEST_SKIP() << device.name << " cannot run the " << network::name(kernel) << " kernel: it is not tested here";
  // Under lower limits (VKSERVO_LIMITS) a variant declares what it needs and is not picked.
  const std::string limit =
      network::Conv2dLayer::texel_limit(kernel, device, params, op.input.c / params.groups, op.input);
  if (!limit.empty()) GTEST_SKIP() << "the " << network::name(kernel) << " kernel cannot run this case here: " << limit;
  network::KernelPolicy policy;
  policy.conv = kernel;
  expect_matches_reference(context(), op, seed(), kFp32Tolerance, policy);
}
std::string variant_case_name(const ::testing::TestParamInfo<ConvVariantCase>& info) {
  return std::string(network::name(std::get<0>(info.param))) + "_" + std::get<1>(info.param).name;
}
// Every descriptor (network/kernel_variants.hpp) with every case it takes (winograd: the 3x3 stride-1 ones).
std::vector<ConvVariantCase> variant_cases(const std::vector<OpCase>& ops) {
  std::vector<ConvVariantCase> cases;
  for (const network::KernelVariant* variant : network::variants_of(network::VariantOp::conv2d))
    for (const OpCase& op : ops)
      if (network::serves(*variant, op.params))
        cases.emplace_back(static_cast<network::ConvKernel>(variant->kernel), op);
  return cases;
}
INSTANTIATE_TEST_SUITE_P(Shapes, ConvVariant, ::testing::ValuesIn(variant_cases(odd_convs())), variant_case_name);
INSTANTIATE_TEST_SUITE_P(Paper, ConvVariant, ::testing::ValuesIn(variant_cases(paper_convs(2))), variant_case_name);

// Which kernel a convolution records for a policy.
std::string recorded_conv_shader(runtime::Context& context, network::ConvKernel kernel, uint32_t out_channels = 8) {
  network::WeightArena weights(context);
  network::Conv2dLayer layer(context, weights, "conv", conv(out_channels, 3, 3, 1, {1, 1, 1, 1}),
                             std::vector<float>(out_channels * 2 * 9, 0.1f), {}, kernel);
  const Shape4 in{1, 2, 6, 6};
  const Shape4 out = layer.output_shape(in);
  weights.upload();
  runtime::Buffer input(context, in.bytes(), runtime::MemoryUse::device, "in");
  runtime::Buffer output(context, out.bytes(), runtime::MemoryUse::device, "out");
  runtime::DescriptorArena arena(context, 1, 4);
  runtime::Sequence sequence(context);
  layer.record(sequence, arena, {runtime::BufferSlice::whole(input), in}, {runtime::BufferSlice::whole(output), out},
               {});
  const std::vector<std::string_view> shaders = sequence.dispatched_shaders();
  return shaders.size() == 1 ? std::string(shaders[0]) : "(" + std::to_string(shaders.size()) + " dispatches)";
}

class ConvKernelChoice : public VulkanTest {};

TEST_F(ConvKernelChoice, TexelKernelWhereTheDeviceHasTexelBuffersThenSubgroupThenPortable) {
  using network::ConvKernel;
  const runtime::DeviceInfo& device = context().info();
  const bool subgroup = device.subgroup_broadcast && device.subgroup_size >= 8;
  EXPECT_EQ(recorded_conv_shader(context(), ConvKernel::automatic), device.texel_buffers ? "conv2d_texel"
                                                                    : subgroup           ? "conv2d_subgroup"
                                                                                         : "conv2d");
  // Depthwise-like layers (under 4 channels per group) keep the storage-buffer kernels.
  EXPECT_EQ(recorded_conv_shader(context(), ConvKernel::automatic, 3), "conv2d");
  EXPECT_EQ(recorded_conv_shader(context(), ConvKernel::portable), "conv2d");
  if (device.texel_buffers) {
    EXPECT_EQ(recorded_conv_shader(context(), ConvKernel::texel), "conv2d_texel");
  }
  if (subgroup) {
    EXPECT_EQ(recorded_conv_shader(context(), ConvKernel::subgroup), "conv2d_subgroup");
  }
  if (device.name.find("llvmpipe") != std::string::npos) {
    EXPECT_TRUE(device.texel_buffers) << device.name;
  }
}

TEST_F(ConvKernelChoice, AForcedVariantTheDeviceCannotRunIsRefusedNamingTheLayer) {
  runtime::ContextOptions options = validated_options(&messages_);
  options.limits.subgroup_size = 0;  // the device now reports no subgroup broadcast
  runtime::Context no_subgroups(options);
  EXPECT_EQ(recorded_conv_shader(no_subgroups, network::ConvKernel::portable), "conv2d");
  try {
    recorded_conv_shader(no_subgroups, network::ConvKernel::subgroup);
    FAIL() << "the subgroup kernel was recorded on a context without subgroup broadcast";
  } catch (const ShaderError& error) {
    EXPECT_NE(std::string(error.what()).find("layer conv (Conv2d): kernel 'subgroup' cannot run"), std::string::npos)
        << error.what();
  }
}

// A device with subgroups of 4 lanes (VKSERVO_LIMITS subgroup=4): the subgroup kernel
// needs 8, says so when forced, and the automatic pick is another variant that runs.
TEST_F(ConvKernelChoice, SubgroupsNarrowerThanTheKernelNeedsMakeTheProgramPickAnother) {
  runtime::ContextOptions options = validated_options(&messages_);
  options.limits.subgroup_size = 4;
  options.limits.texel_buffers = false;  // else the texel kernel is the pick anyway
  runtime::Context narrow(options);
  ASSERT_LE(narrow.info().subgroup_size, 4u);
  EXPECT_EQ(recorded_conv_shader(narrow, network::ConvKernel::automatic), "conv2d");
  try {
    recorded_conv_shader(narrow, network::ConvKernel::subgroup);
    FAIL() << "the subgroup kernel was recorded on 4-lane subgroups";
  } catch (const ShaderError& error) {
    EXPECT_NE(std::string(error.what()).find("subgroups of 8 or more lanes"), std::string::npos) << error.what();
  }
}

// An input or weights past maxTexelBufferElements: the texel kernels are not picked (the
// automatic choice runs and matches), and forcing one names the view and the limit.
TEST_F(ConvKernelChoice, TexelViewsPastTheDeviceLimitFallBackOrAreRefusedNamingTheLimit) {
  runtime::ContextOptions options = validated_options(&messages_);
  options.limits.max_texel_buffer_elements = 64;  // the 2x2x6x6 input is 144 texels
  runtime::Context small(options);
  if (!small.info().texel_buffers) GTEST_SKIP() << small.info().name << " has no texel buffers";
  const Conv2dParams params = conv(8, 3, 3, 1, {1, 1, 1, 1});
  EXPECT_NE(network::Conv2dLayer::texel_limit(network::ConvKernel::texel, small.info(), params, 2, {2, 2, 6, 6}), "");
  network::KernelPolicy policy;
  policy.tuning = network::Tuning::off;
  network::LayerChain chain(small, {2, 2, 6, 6}, false, policy);
  network::Conv2dLayer& layer = static_cast<network::Conv2dLayer&>(
      chain.add(network::LayerDesc{"conv", params, std::vector<float>(8 * 2 * 9, 0.1f), {}}));
  EXPECT_NE(layer.kernel(), network::ConvKernel::texel);
  EXPECT_NE(layer.kernel(), network::ConvKernel::texel16);
  network::WeightArena weights(small);
  try {
    network::Conv2dLayer forced(small, weights, "forced", params, std::vector<float>(8 * 2 * 9, 0.1f), {},
                                network::ConvKernel::texel, {2, 2, 6, 6});
    FAIL() << "a texel view past the limit was accepted";
  } catch (const ShaderError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("its input would be a texel view of 144 texels, past the device's "
                        "maxTexelBufferElements 64"),
              std::string::npos)
        << error.what();
  }
}

TEST_F(ConvKernelChoice, WinogradRecordsItsThreePassesAndIsRefusedOtherKernelShapes) {
  if (!context().info().texel_buffers) GTEST_SKIP() << context().info().name << " has no texel buffers";
  network::KernelPolicy policy;
  policy.conv = network::ConvKernel::winograd;
  network::LayerChain chain(context(), {1, 4, 9, 9}, false, policy);
  chain.add<network::Conv2dLayer>("conv3x3", conv(8, 3, 3, 1, {1, 1, 1, 1}), std::vector<float>(8 * 4 * 9, 0.1f),
                                  std::vector<float>{}, network::ConvKernel::winograd);
  chain.build();
  EXPECT_EQ(chain.sequence().dispatched_shaders(),
            (std::vector<std::string_view>{"winograd_input", "winograd_gemm", "winograd_output"}));
  EXPECT_GT(chain.layers()[0]->workspace_bytes({1, 4, 9, 9}), 0u);

  // Without a tuning record, winograd is picked for wide layers only (128 inputs and 64
  // outputs per group and more), the direct texel kernel for narrow ones like this.
  for (const auto& [in_channels, out_channels, expected] :
       {std::tuple<uint32_t, uint32_t, const char*>{128, 64, "winograd"}, {4, 8, "texel"}}) {
    network::KernelPolicy untuned;
    untuned.tuning = network::Tuning::off;
    network::LayerChain automatic(context(), {1, in_channels, 9, 9}, false, untuned);
    automatic.add<network::Conv2dLayer>("auto3x3", conv(out_channels, 3, 3, 1, {1, 1, 1, 1}),
                                        std::vector<float>(size_t{out_channels} * in_channels * 9, 0.1f),
                                        std::vector<float>{});
    EXPECT_EQ(automatic.layers()[0]->variant(), expected) << in_channels << " -> " << out_channels;
  }

  network::WeightArena weights(context());
  for (const Conv2dParams& other :
       {conv(8, 5, 5, 1, {2, 2, 2, 2}), conv(8, 3, 3, 2, {1, 1, 1, 1}), conv(8, 3, 3, 1, {2, 2, 2, 2}, 1, false, 2)}) {
    try {
      network::Conv2dLayer layer(context(), weights, "not3x3s1", other,
                                 std::vector<float>(size_t{8} * 4 * other.kernel_h * other.kernel_w, 0.1f), {},
                                 network::ConvKernel::winograd);
      FAIL() << "winograd was accepted for a " << other.kernel_h << "x" << other.kernel_w << " stride "
             << other.stride_h << " dilation " << other.dilation_h << " layer";
    } catch (const ShaderError& error) {
      EXPECT_NE(std::string(error.what()).find("layer not3x3s1 (Conv2d): kernel 'winograd' cannot run"),
                std::string::npos)
          << error.what();
      EXPECT_NE(std::string(error.what()).find("3x3"), std::string::npos) << error.what();
    }
  }
}

TEST_F(ConvKernelChoice, AWinogradLayerRecordedWithoutItsWorkspaceIsRefusedNamingIt) {
  if (!context().info().texel_buffers) GTEST_SKIP() << context().info().name << " has no texel buffers";
  network::WeightArena weights(context());
  network::Conv2dLayer layer(context(), weights, "no_workspace", conv(8, 3, 3, 1, {1, 1, 1, 1}),
                             std::vector<float>(8 * 2 * 9, 0.1f), {}, network::ConvKernel::winograd);
  const Shape4 in{1, 2, 6, 6};
  const Shape4 out = layer.output_shape(in);
  weights.upload();
  runtime::Buffer input(context(), in.bytes(), runtime::MemoryUse::device, "in");
  runtime::Buffer output(context(), out.bytes(), runtime::MemoryUse::device, "out");
  runtime::DescriptorArena arena(context(), 3, 8);
  runtime::Sequence sequence(context());
  try {
    layer.record(sequence, arena, {runtime::BufferSlice::whole(input), in}, {runtime::BufferSlice::whole(output), out},
                 {});
    FAIL() << "a Winograd layer was recorded without a workspace";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("layer no_workspace (Conv2d): the workspace"), std::string::npos)
        << error.what();
  }
}

class ConvErrors : public VulkanTest {};

TEST_F(ConvErrors, InputChannelsThatDoNotMatchTheWeightsAreRefused) {
  network::LayerChain chain(context(), {1, 5, 8, 8});
  chain.add<network::Conv2dLayer>("conv_bad", conv(4, 3, 3, 1, {1, 1, 1, 1}), std::vector<float>(4 * 3 * 9, 0.1f),
                                  std::vector<float>{});
  try {
    chain.build();
    FAIL() << "a 5-channel input was accepted by 3-channel weights";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("conv_bad"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("1x5x8x8"), std::string::npos) << error.what();
  }
}

TEST_F(ConvErrors, KernelLargerThanThePaddedInputIsRefused) {
  network::LayerChain chain(context(), {1, 1, 4, 4});
  chain.add<network::Conv2dLayer>("too_big", conv(1, 7, 7, 1, {1, 1, 1, 1}), std::vector<float>(49, 0.1f),
                                  std::vector<float>{});
  EXPECT_THROW(chain.build(), InputError);
}

TEST_F(ConvErrors, ChannelsThatDoNotDivideIntoGroupsAreRefused) {
  network::WeightArena weights(context());
  EXPECT_THROW(network::Conv2dLayer(context(), weights, "groups", conv(5, 1, 1, 1, {0, 0, 0, 0}, 2),
                                    std::vector<float>(10, 0.1f), {}),
               InputError);
  EXPECT_THROW(network::Conv2dLayer(context(), weights, "weights", conv(4, 3, 3, 1, {0, 0, 0, 0}),
                                    std::vector<float>(4 * 9 + 1, 0.1f), {}),
               InputError);
  EXPECT_THROW(network::Conv2dLayer(context(), weights, "bias", conv(4, 1, 1, 1, {0, 0, 0, 0}),
                                    std::vector<float>(4, 0.1f), std::vector<float>(3, 0.f)),
               InputError);
  EXPECT_THROW(network::Conv2dLayer(context(), weights, "stride", conv(4, 1, 1, 0, {0, 0, 0, 0}),
                                    std::vector<float>(4, 0.1f), {}),
               InputError);
}

TEST_F(ConvErrors, OutputBufferTooSmallOrOfTheWrongShapeIsRefused) {
  network::WeightArena weights(context());
  network::Conv2dLayer layer(context(), weights, "small_out", conv(4, 3, 3, 1, {1, 1, 1, 1}),
                             std::vector<float>(4 * 2 * 9, 0.1f), {});
  const Shape4 in{1, 2, 6, 6};
  const Shape4 out = layer.output_shape(in);
  weights.upload();
  runtime::Buffer input(context(), in.bytes(), runtime::MemoryUse::device, "in");
  runtime::Buffer output(context(), out.bytes() - 4, runtime::MemoryUse::device, "out");
  runtime::DescriptorArena arena(context(), 2, 8);
  runtime::Sequence sequence(context());
  try {
    layer.record(sequence, arena, {runtime::BufferSlice::whole(input), in}, {runtime::BufferSlice::whole(output), out},
                 {});
    FAIL() << "an output buffer 4 bytes short was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("small_out"), std::string::npos) << error.what();
  }
  EXPECT_THROW(layer.record(sequence, arena, {runtime::BufferSlice::whole(input), in},
                            {runtime::BufferSlice::whole(input), Shape4{1, 4, 3, 3}}, {}),
               InputError);
}

}  // namespace
}  // namespace vkservo::testing
