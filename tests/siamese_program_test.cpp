// The whole network on the device against the CPU reference: small and full-size
// versions of both architectures, the cached-reference path, and the memory it takes.
#include <gtest/gtest.h>

#include <malloc.h>

#include <cmath>
#include <random>

#include "cpu_network.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/siamese_program.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::NetworkDesc;
using network::SiameseProgram;

// Twelve fp32 layers deep: each adds ~1e-6 relative (see op_test_util.hpp), and the
// outputs are compared with the largest of them as the scale.
constexpr double kNetworkTolerance = 1e-4;

std::vector<float> random_image(const NetworkDesc& desc, uint32_t seed, float low, float high) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(low, high);
  std::vector<float> image(desc.image_shape().elements());
  for (float& v : image) v = dist(rng);
  return image;
}

// n values uniform in [-1, 1): weights of the hand-made networks below.
std::vector<float> uniform_values(std::mt19937& rng, size_t n) {
  std::uniform_real_distribution<float> dist(-1, 1);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

class SiameseProgramTest : public VulkanTest {
 protected:
  // Runs `desc` as a pair and as encode + estimate, and checks both against the CPU.
  void check_network(const NetworkDesc& desc, float low, float high) {
    const uint32_t s = seed();
    const auto a = random_image(desc, s, low, high), b = random_image(desc, s + 1, low, high);
    const std::vector<double> expected = reference::run_network(desc, a, b);
    SiameseProgram program(context(), desc);
    const network::PoseVector pair = program.run_pair(a, b);
    EXPECT_LE(reference::relative_error(pair, expected), kNetworkTolerance);
    program.encode_reference(a);
    const network::PoseVector cached = program.estimate(b);
    // The same kernels on the same data in the same order: bit-identical in practice;
    // 1e-6 relative is what the issue asks.
    std::vector<double> pair_double(pair.begin(), pair.end());
    EXPECT_LE(reference::relative_error(cached, pair_double), 1e-6);
    // Features once, then the head alone (the evaluation path).
    const std::vector<float> fa = program.encode_features(a), fb = program.encode_features(b);
    EXPECT_LE(reference::relative_error(program.run_head(fa, fb), pair_double), 1e-6);
    program.encode_reference(a);
    // A second current image against the same cached reference.
    const auto c = random_image(desc, s + 2, low, high);
    EXPECT_LE(reference::relative_error(program.estimate(c), reference::run_network(desc, a, c)), kNetworkTolerance);
  }
};

TEST_F(SiameseProgramTest, SmallPaperNetworkMatchesTheReference) {
  check_network(network::paper_network(0.125f), -120.0f, 130.0f);
}

TEST_F(SiameseProgramTest, SmallVsnetMatchesTheReference) {
  check_network(network::vsnet_network(0.125f, 120, 160), 0.0f, 1.0f);
}

TEST_F(SiameseProgramTest, FeaturesOfBFirstSwapTheImages) {
  NetworkDesc desc = network::paper_network(0.125f);
  NetworkDesc swapped = desc;
  swapped.features_b_first = true;
  const auto a = random_image(desc, seed(), -100, 100), b = random_image(desc, seed() + 1, -100, 100);
  SiameseProgram program(context(), desc), swapped_program(context(), swapped);
  const network::PoseVector straight = program.run_pair(b, a);
  const network::PoseVector crossed = swapped_program.run_pair(a, b);
  EXPECT_LE(reference::relative_error(crossed, std::vector<double>(straight.begin(), straight.end())), 1e-6);
}

// One convolution per arm (3 input channels, size x size images), flattened, and one
// dense layer to the pose, with random weights.
NetworkDesc one_conv_network(uint32_t size, const network::Conv2dParams& conv, uint32_t seed) {
  NetworkDesc desc;
  desc.architecture = "one_conv";
  desc.height = desc.width = size;
  std::mt19937 rng(seed);
  const size_t taps = size_t{conv.kernel_h} * conv.kernel_w;
  desc.arm.push_back(
      {"conv", conv, uniform_values(rng, conv.out_channels * 3 * taps), uniform_values(rng, conv.out_channels)});
  const network::Shape4 features = network::output_shape(conv, desc.image_shape());
  desc.head.push_back(
      {"fc", network::DenseParams{7, false}, uniform_values(rng, 7 * 2 * features.features()), uniform_values(rng, 7)});
  return desc;
}

TEST_F(SiameseProgramTest, FeatureSlotAtAnUnbindableOffsetIsCopied) {
  // 5 features per image (20 bytes): the second slot's offset is not a legal binding
  // offset, so the single-image recordings copy the arm's output into place.
  network::Conv2dParams conv;
  conv.out_channels = 5;
  conv.kernel_h = conv.kernel_w = 3;
  conv.relu = true;
  check_network(one_conv_network(3, conv, seed()), -1, 1);
}

TEST_F(SiameseProgramTest, AOneLayerArmWithAWideOutputRuns) {
  // A 1x1 convolution per arm, flattened (4 x 32 x 32 features), then a dense layer to
  // the pose: valid for ONNX and OpenCV, and was refused as "range ... lies outside
  // activations" when the batch-2 output was sliced from the one-image feature tensor.
  network::Conv2dParams conv;
  conv.out_channels = 4;
  check_network(one_conv_network(32, conv, seed()), -1, 1);
}

TEST_F(SiameseProgramTest, EstimateWithoutAReferenceAndWrongImageSizesAreRefused) {
  SiameseProgram program(context(), network::paper_network(0.125f));
  std::vector<float> image(program.image_shape().elements(), 0.0f), short_image(10, 0.0f);
  EXPECT_THROW(program.estimate(image), InputError);
  try {
    program.run_pair(image, short_image);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("1x3x227x227"), std::string::npos) << error.what();
  }
}

TEST_F(SiameseProgramTest, AHeadThatDoesNotEndInSevenIsAModelError) {
  NetworkDesc desc = network::paper_network(0.125f);
  desc.head.pop_back();
  EXPECT_THROW(SiameseProgram(context(), desc), ModelError);
}

// Host memory in use by the allocator now (glibc's count; 0 where a sanitizer replaces
// the allocator: LeakSanitizer checks the same program at exit there).
#if defined(__SANITIZE_ADDRESS__)
#define VKSERVO_REPLACED_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VKSERVO_REPLACED_ALLOCATOR 1
#endif
#endif
size_t heap_in_use() {
#ifdef VKSERVO_REPLACED_ALLOCATOR
  return 0;
#else
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;
#endif
}

// A robot runs estimates for hours: with validation off (as deployed), 200 estimates
// after a warm-up leave the heap where it was (within 64 KiB: the allocator's own
// bookkeeping), and destroying the program gives every byte of device memory back.
// `vkservo info`'s plan: the same layers, variants, shapes and memory as the program
// built, with no weight uploaded and no buffer allocated.
TEST_F(SiameseProgramTest, ThePlannedReportIsTheBuiltProgramsWithoutAllocatingAnything) {
  for (const NetworkDesc& desc : {network::paper_network(0.25f), network::vsnet_network(0.125f, 120, 160)}) {
    const uint64_t before = context().allocated_bytes();
    const network::ProgramReport planned = SiameseProgram::plan_report(context(), desc);
    EXPECT_EQ(context().allocated_bytes(), before) << "planning allocated device memory";
    const network::ProgramReport built = SiameseProgram(context(), desc).report();
    EXPECT_EQ(planned.str(), built.str()) << desc.architecture;
    EXPECT_GE(planned.weight_bytes, desc.weight_bytes()) << desc.architecture;
  }
}

// The fused layers (an LRN with its pooling, the head's small tail as one dispatch) give
// the pose of the same program unfused: the same sums in the same order, so 1e-5 of the
// largest output.
TEST_F(SiameseProgramTest, FusedLayersGiveTheUnfusedPose) {
  const NetworkDesc desc = network::paper_network(0.25f);
  network::KernelPolicy plain;
  plain.tuning = network::Tuning::off;
  plain.fuse_layers = false;
  network::KernelPolicy fused = plain;
  fused.fuse_layers = true;
  SiameseProgram a(context(), desc, false, plain), b(context(), desc, false, fused);
  const network::ProgramReport unfused_report = a.report(), fused_report = b.report();
  size_t pairs = 0;
  for (const auto& row : fused_report.arm) pairs += row.kind == "LRN+Pool";
  const bool chained = fused_report.head.back().kind == "DenseChain";
  if (pairs == 0 && !chained) GTEST_SKIP() << context().info().name << " fuses nothing (no texel buffers)";
  EXPECT_EQ(fused_report.arm.size() + pairs, unfused_report.arm.size());
  if (chained) {
    EXPECT_LT(fused_report.head.size(), unfused_report.head.size());
  }
  const auto x = random_image(desc, seed(), -100, 100), y = random_image(desc, seed() + 1, -100, 100);
  const network::PoseVector pa = a.run_pair(x, y);
  std::vector<double> expected(pa.begin(), pa.end());
  EXPECT_LE(reference::relative_error(b.run_pair(x, y), expected), 1e-5);
}

TEST(RepeatedEstimates, LeakNoHostOrDeviceMemory) {
  runtime::ContextOptions options = runtime::ContextOptions::from_environment();
  options.validation = false;
  options.pipeline_cache_dir.clear();
  std::unique_ptr<runtime::Context> context;
  try {
    context = std::make_unique<runtime::Context>(options);
  } catch (const DeviceError& error) {
    VKSERVO_SKIP_WITHOUT_DEVICE(error.what());
  }
  const uint64_t device_before = context->allocated_bytes();
  {
    const NetworkDesc desc = network::paper_network(0.125f);
    const auto a = random_image(desc, 41, -120, 130), b = random_image(desc, 42, -120, 130);
    SiameseProgram program(*context, desc);
    program.encode_reference(a);
    for (int i = 0; i < 20; ++i) program.estimate(b);
    const size_t heap_before = heap_in_use();
    network::PoseVector last{};
    for (int i = 0; i < 200; ++i) last = program.estimate(b);
    const size_t heap_after = heap_in_use();
    EXPECT_LE(heap_after, heap_before + (64u << 10)) << "the heap grew by " << heap_after - heap_before << " bytes";
    EXPECT_TRUE(std::isfinite(last[0]));
    EXPECT_GT(context->allocated_bytes(), device_before);
  }
  EXPECT_EQ(context->allocated_bytes(), device_before);
}

// A device with only the workgroup limits Vulkan guarantees (128 invocations, 16 KiB of
// shared memory), and one below them (64, 2 KiB): the kernels adapt their workgroups
// (the portable dense kernel's 256 lanes and 16 KiB included) and the network still
// matches the reference.
TEST(SmallWorkgroupLimits, TheNetworkAdaptsItsKernelsAndMatchesTheReference) {
  for (const auto& [invocations, shared] : {std::pair<uint32_t, uint32_t>{128, 16384}, {64, 2048}}) {
    SCOPED_TRACE(std::to_string(invocations) + " invocations, " + std::to_string(shared) + " bytes shared");
    std::vector<std::string> messages;
    runtime::ContextOptions options = validated_options(&messages);
    options.limits.max_workgroup_invocations = invocations;
    options.limits.max_shared_memory_bytes = shared;
    std::unique_ptr<runtime::Context> context;
    try {
      context = std::make_unique<runtime::Context>(options);
    } catch (const DeviceError& error) {
      VKSERVO_SKIP_WITHOUT_DEVICE(error.what());
    }
    ASSERT_EQ(context->info().max_compute_workgroup_invocations, invocations);
    for (const network::DenseKernel dense : {network::DenseKernel::portable, network::DenseKernel::automatic}) {
      network::KernelPolicy policy;
      policy.dense = dense;
      const NetworkDesc desc = network::paper_network(0.125f);
      const auto a = random_image(desc, 31, -120, 130), b = random_image(desc, 32, -120, 130);
      SiameseProgram program(*context, desc, false, policy);
      EXPECT_LE(reference::relative_error(program.run_pair(a, b), reference::run_network(desc, a, b)),
                kNetworkTolerance);
    }
    for (const std::string& message : messages) ADD_FAILURE() << message;
  }
}

// Full size, random weights made here: the paper's network at 227x227 ...
TEST_F(SiameseProgramTest, FullPaperNetworkMatchesTheReference) {
  check_network(network::paper_network(1.0f), -120.0f, 130.0f);
}

// ... and VSNet on 640x480, whose first dense layer (51072 x 4096, 837 MB) is far over
// any maxStorageBufferRange (the portable kernel splits it; a texel buffer may hold it
// whole). Its own context, so that the peak is this program's.
TEST(FullVsnet, MatchesTheReferenceWithinOneAndAHalfTimesTheWeightsOfMemory) {
  std::vector<std::string> messages;
  std::unique_ptr<runtime::Context> context;
  try {
    context = std::make_unique<runtime::Context>(validated_options(&messages));
  } catch (const DeviceError& error) {
    VKSERVO_SKIP_WITHOUT_DEVICE(error.what());
  }
  const NetworkDesc desc = network::vsnet_network(1.0f);
  const auto a = random_image(desc, 11, 0, 1), b = random_image(desc, 12, 0, 1);
  const std::vector<double> expected = reference::run_network(desc, a, b);
  network::PoseVector pose{};
  {
    SiameseProgram program(*context, desc);
    const network::ProgramReport report = program.report();
    const network::ProgramReport::Row& fc1 = report.head.front();
    const runtime::DeviceInfo& device = context->info();
    const uint64_t limit =
        std::min(fc1.kernel == "texel" ? device.max_texel_buffer_elements * 16 : device.max_storage_buffer_range,
                 device.max_memory_allocation_size);
    EXPECT_GE(fc1.weight_chunks * limit, fc1.weight_bytes)
        << "fc1 (" << fc1.kernel << ") must be split to fit " << limit;
    EXPECT_EQ(fc1.weight_chunks > 1, fc1.weight_bytes > limit) << fc1.kernel;
    pose = program.run_pair(a, b);
    std::cout << report.str();
  }
  EXPECT_LE(reference::relative_error(pose, expected), kNetworkTolerance);
  const double weights = static_cast<double>(desc.weight_bytes());
  const double peak = static_cast<double>(context->peak_allocated_bytes());
  std::cout << "weights " << weights / 1048576 << " MiB, peak device memory " << peak / 1048576 << " MiB ("
            << peak / weights << "x)\n";
  EXPECT_LT(peak, 1.5 * weights);
  for (const std::string& message : messages) ADD_FAILURE() << message;
}

}  // namespace
}  // namespace vkservo::testing
