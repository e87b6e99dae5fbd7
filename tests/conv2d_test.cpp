#include <gtest/gtest.h>

#include "op_test_util.hpp"
#include "vkservo/network/conv2d_layer.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vkservo/core/error.hpp"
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
// least 8 channels per group, so on a device with subgroup broadcast they run
// conv2d_subgroup.comp; k3_s1_pad1, depthwise and batch3_groups2 (fewer) run the
// portable kernel there.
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
          OpCase{"groups2_17_channels_each", {1, 6, 9, 30}, conv(34, 3, 3, 1, {1, 1, 1, 1}, 2, true)}};
}

class OddConv : public VulkanTest, public ::testing::WithParamInterface<OpCase> {};
TEST_P(OddConv, MatchesReference) { expect_matches_reference(context(), GetParam(), seed()); }
INSTANTIATE_TEST_SUITE_P(Shapes, OddConv, ::testing::ValuesIn(odd_convs()), case_name);

// The portable kernel (conv2d.comp), which devices without subgroup broadcast run, on the
// same cases: a second context with the subgroup kernels turned off. (On such a device
// both suites test conv2d.comp.)
class PortableConv : public VulkanTest, public ::testing::WithParamInterface<OpCase> {
 protected:
  // Made inside the first test, so its validation messages fail that test.
  runtime::Context& portable() {
    if (!portable_) {
      runtime::ContextOptions options = validated_options(&messages_);
      options.subgroup_kernels = false;
      portable_ = std::make_unique<runtime::Context>(options);
    }
    return *portable_;
  }
  // Destroyed with the suite (left to static destruction at exit, it outlives parts of the
  // driver and crashes there); a validation message on the way fails the program.
  static void TearDownTestSuite() {
    portable_.reset();
    for (const std::string& message : messages_) ADD_FAILURE() << "destroying the portable context: " << message;
    messages_.clear();
  }
  static inline std::unique_ptr<runtime::Context> portable_;
};
TEST_P(PortableConv, MatchesReference) {
  ASSERT_FALSE(portable().info().subgroup_broadcast);
  expect_matches_reference(portable(), GetParam(), seed());
}
INSTANTIATE_TEST_SUITE_P(Shapes, PortableConv, ::testing::ValuesIn(odd_convs()), case_name);
INSTANTIATE_TEST_SUITE_P(Paper, PortableConv, ::testing::ValuesIn(paper_convs(2)), case_name);

// Which kernel a convolution records: the subgroup one where the device broadcasts across
// at least 8 lanes (lavapipe does), the portable one elsewhere and when the options say so.
std::string recorded_conv_shader(runtime::Context& context) {
  network::WeightArena weights(context);
  network::Conv2dLayer layer(context, weights, "conv", conv(8, 3, 3, 1, {1, 1, 1, 1}), std::vector<float>(8 * 2 * 9, 0.1f),
                             {});
  const Shape4 in{1, 2, 6, 6};
  const Shape4 out = layer.output_shape(in);
  weights.upload();
  runtime::Buffer input(context, in.bytes(), runtime::MemoryUse::device, "in");
  runtime::Buffer output(context, out.bytes(), runtime::MemoryUse::device, "out");
  runtime::DescriptorArena arena(context, 1, 4);
  runtime::Sequence sequence(context);
  layer.record(sequence, arena, {runtime::BufferSlice::whole(input), in}, {runtime::BufferSlice::whole(output), out});
  const std::vector<std::string_view> shaders = sequence.dispatched_shaders();
  return shaders.size() == 1 ? std::string(shaders[0]) : "(" + std::to_string(shaders.size()) + " dispatches)";
}

class ConvKernelChoice : public VulkanTest {};

TEST_F(ConvKernelChoice, SubgroupKernelWhereTheDeviceBroadcastsPortableOtherwise) {
  const runtime::DeviceInfo& device = context().info();  // subgroup_broadcast cleared if the options say so
  const bool subgroup = device.subgroup_broadcast && device.subgroup_size >= 8;
  EXPECT_EQ(recorded_conv_shader(context()), subgroup ? "conv2d_subgroup" : "conv2d");
  runtime::ContextOptions options = validated_options(&messages_);
  options.subgroup_kernels = false;
  runtime::Context portable(options);
  EXPECT_FALSE(portable.info().subgroup_broadcast);
  EXPECT_EQ(recorded_conv_shader(portable), "conv2d");
  if (device.name.find("llvmpipe") != std::string::npos) {
    // lavapipe has broadcast; at 128-bit vectors (LP_NATIVE_VECTOR_WIDTH=128) its subgroups
    // are 4 wide and every test here runs the portable kernel only: say so.
    EXPECT_TRUE(context().all_devices().at(device.index).subgroup_broadcast) << device.name;
    if (device.subgroup_size < 8) GTEST_SKIP() << device.name << ": subgroups of " << device.subgroup_size
                                               << ", so conv2d_subgroup.comp is not tested on this device";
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
    layer.record(sequence, arena, {runtime::BufferSlice::whole(input), in}, {runtime::BufferSlice::whole(output), out});
    FAIL() << "an output buffer 4 bytes short was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("small_out"), std::string::npos) << error.what();
  }
  EXPECT_THROW(layer.record(sequence, arena, {runtime::BufferSlice::whole(input), in},
                            {runtime::BufferSlice::whole(input), Shape4{1, 4, 3, 3}}),
               InputError);
}

}  // namespace
}  // namespace vkservo::testing
