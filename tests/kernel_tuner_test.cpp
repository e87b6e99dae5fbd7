// The kernel tuner: it measures every variant a device runs, keeps the fastest, records
// it per device, and a program built afterwards runs what the record says.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include "cpu_network.hpp"
#include "vkservo/network/conv2d_layer.hpp"
#include "vkservo/network/kernel_tuner.hpp"
#include "vkservo/network/siamese_program.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using network::KernelTuner;
using network::OpCase;

std::filesystem::path fresh_directory(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("vkservo-tuner-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

OpCase small_conv() { return {"conv", {1, 16, 13, 13}, network::square_conv(24, 3, 1, 1, 1, true)}; }

class KernelTunerTest : public VulkanTest {};

TEST_F(KernelTunerTest, KeepsTheFastestVariantItMeasuredAndRecordsIt) {
  const auto dir = fresh_directory("record");
  const OpCase op = small_conv();
  ASSERT_TRUE(KernelTuner::tunable(op, context().info())) << "lavapipe runs several convolution kernels";
  {
    KernelTuner tuner(context(), dir);
    EXPECT_EQ(tuner.recorded(op), nullptr);
    const network::TuningResult result = tuner.measure(op);
    ASSERT_GE(result.timings.size(), 2u);
    const auto fastest = std::min_element(result.timings.begin(), result.timings.end(),
                                          [](const auto& a, const auto& b) { return a.second < b.second; });
    EXPECT_EQ(result.variant, fastest->first);
    EXPECT_DOUBLE_EQ(result.milliseconds, fastest->second);
    EXPECT_GT(result.milliseconds, 0);
    tuner.save();
    ASSERT_TRUE(std::filesystem::exists(tuner.file())) << tuner.file();
  }
  KernelTuner reread(context(), dir);
  const network::TuningResult* result = reread.recorded(op);
  ASSERT_NE(result, nullptr);
  network::KernelPolicy policy;
  EXPECT_EQ(std::string(network::name(reread.apply(op, policy).conv)), result->variant);
  // A forced variant stays forced.
  policy.conv = network::ConvKernel::portable;
  EXPECT_EQ(reread.apply(op, policy).conv, network::ConvKernel::portable);
  // Another shape has no record.
  OpCase other = op;
  other.input.h = 14;
  EXPECT_EQ(reread.recorded(other), nullptr);
  std::filesystem::remove_all(dir);
}

TEST_F(KernelTunerTest, AVariantPastOneOfItsLimitsIsLeftOutNotFatal) {
  // A 300-input row is 75 RGBA32F texels: over a 64-texel limit the texel GEMV refuses the
  // layer, and the tuner keeps the portable kernel.
  runtime::ContextOptions options = validated_options(&messages_);
  options.limits.max_texel_buffer_elements = 64;
  runtime::Context limited(options);
  if (!limited.info().texel_buffers) GTEST_SKIP() << limited.info().name << " has no texel buffers";
  KernelTuner tuner(limited, {});
  const OpCase op{"fc", {1, 300, 1, 1}, network::DenseParams{5, false}};
  const network::TuningResult result = tuner.measure(op);
  ASSERT_EQ(result.timings.size(), 1u);
  EXPECT_EQ(result.variant, "portable");
  EXPECT_EQ(tuner.apply(op, network::KernelPolicy{}).dense, network::DenseKernel::portable);
}

TEST_F(KernelTunerTest, ARecordThatCannotBeReadIsIgnoredLineByLine) {
  const auto dir = fresh_directory("corrupt");
  KernelTuner first(context(), dir);
  const OpCase op = small_conv();
  first.measure(op);
  first.save();
  const OpCase unknown{"odd", {1, 1, 1, 1}, network::square_conv(1, 1, 1, 0, 1, false)};
  {
    std::ofstream out(first.file(), std::ios::app);
    out << "garbage without tabs\n" << KernelTuner::key(small_conv()) << "x\ttexel\tnot-a-number\n";
    out << KernelTuner::key(unknown) << "\tno-such-kernel\t1.0\n";
  }
  KernelTuner reread(context(), dir);
  ASSERT_NE(reread.recorded(op), nullptr);
  // An unknown variant name leaves the layer's own pick.
  ASSERT_NE(reread.recorded(unknown), nullptr);
  EXPECT_EQ(reread.apply(unknown, network::KernelPolicy{}).conv, network::ConvKernel::automatic);
  // The damaged lines are not kept: the next save rewrites the record without them.
  ASSERT_TRUE(reread.save());
  std::ifstream kept(first.file());
  const std::string text((std::istreambuf_iterator<char>(kept)), {});
  EXPECT_EQ(text.find("garbage"), std::string::npos) << text;
  EXPECT_EQ(text.find("not-a-number"), std::string::npos) << text;
  std::filesystem::remove_all(dir);
}

// A record that cannot be written is said (save() is false: `vkservo tune` exits 1).
TEST_F(KernelTunerTest, ARecordThatCannotBeWrittenIsSaid) {
  const auto dir = fresh_directory("unwritable");
  KernelTuner tuner(context(), dir);
  tuner.measure(small_conv());
  std::filesystem::create_directories(tuner.file());  // a directory where the record goes
  EXPECT_FALSE(tuner.save());
  std::filesystem::remove_all(dir);
}

// The tuner's bounds per layer: a layer past them keeps the automatic pick, untimed.
TEST(KernelTunerBounds, LayersPastTheBoundsAreNotTimed) {
  runtime::DeviceInfo device;
  device.texel_buffers = true;
  const OpCase huge{"huge", {1, 256, 4096, 4096}, network::square_conv(256, 3, 1, 1, 1, false)};
  EXPECT_GT(network::op_flops(huge), KernelTuner::kMaxTunedFlops);
  EXPECT_FALSE(KernelTuner::tunable(huge, device));
}

TEST_F(KernelTunerTest, AProgramMeasuresOnceThenRunsWhatTheRecordSaysAndStillMatchesTheReference) {
  const auto dir = fresh_directory("program");
  runtime::ContextOptions options = validated_options(&messages_);
  options.pipeline_cache_dir = dir;
  runtime::Context tuned_context(options);
  const network::NetworkDesc desc =
      network::paper_network(0.125f, 131, 131);  // 131x131: every layer, a third of the time
  network::KernelPolicy policy;
  policy.tuning = network::Tuning::measure;
  policy.fuse_layers = false;  // one layer per op, as the record holds them
  size_t progress_calls = 0, total = 0;
  policy.on_tuning_progress = [&](size_t, size_t t, const std::string&) { ++progress_calls, total = t; };
  std::mt19937 rng(seed());
  std::uniform_real_distribution<float> dist(-100, 100);
  std::vector<float> a(desc.image_shape().elements()), b(a.size());
  for (float& v : a) v = dist(rng);
  for (float& v : b) v = dist(rng);
  const std::vector<double> expected = reference::run_network(desc, a, b);
  {
    network::SiameseProgram program(tuned_context, desc, false, policy);
    EXPECT_GT(total, 0u);
    EXPECT_EQ(progress_calls, total + 1) << "one call per layer measured and one at the end";
    ASSERT_TRUE(std::filesystem::exists(program.tuning_file()));
    EXPECT_LE(reference::relative_error(program.run_pair(a, b), expected), 1e-4);
  }
  // Second program: nothing left to measure; every tunable layer runs the recorded variant.
  progress_calls = 0;
  network::SiameseProgram again(tuned_context, desc, false, policy);
  EXPECT_EQ(progress_calls, 0u);
  KernelTuner record(tuned_context, dir);
  const std::vector<OpCase> ops = network::tuning_cases(desc);
  const network::ProgramReport report = again.report();
  ASSERT_EQ(ops.size(), report.arm.size() + report.head.size());
  // The record was measured at batch 1; the program's arm runs at batch 2. Under lower
  // device limits (VKSERVO_LIMITS) a recorded texel variant may not bind the larger input:
  // the layer then runs the automatic pick instead (and the result still matches).
  network::Shape4 input = desc.image_shape(2);
  for (size_t i = 0; i < ops.size(); ++i) {
    const bool arm = i < report.arm.size();
    const network::ProgramReport::Row& row = arm ? report.arm[i] : report.head[i - report.arm.size()];
    if (!arm) input = {1, static_cast<uint32_t>(ops[i].input.features()), 1, 1};
    if (const network::TuningResult* result = record.recorded(ops[i])) {
      bool fits = true;
      const runtime::DeviceInfo& device = tuned_context.info();
      if (const auto* conv = std::get_if<network::Conv2dParams>(&ops[i].params))
        fits = network::Conv2dLayer::texel_limit(network::parse_conv_kernel(result->variant, "record"), device, *conv,
                                                 input.c / conv->groups, input)
                   .empty();
      else if (result->variant == "texel" && !std::holds_alternative<network::DenseParams>(ops[i].params))
        fits = input.elements() <= device.max_texel_buffer_elements;
      if (fits) EXPECT_EQ(row.kernel, result->variant) << row.name;
      else EXPECT_NE(row.kernel, result->variant) << row.name << ": the recorded variant cannot bind " << input.str();
    }
    if (arm) input = row.output;
  }
  EXPECT_LE(reference::relative_error(again.run_pair(a, b), expected), 1e-4);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vkservo::testing
