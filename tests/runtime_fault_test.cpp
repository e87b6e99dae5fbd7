// Faults injected into a context of its own (the shared one must stay usable): a fence
// that times out, a device lost at submission, and real work that outlives its timeout.
// Each ends in a DeviceError and a context that refuses work, and teardown neither
// crashes, hangs, nor destroys an object the device still uses (validation is on).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <thread>

#include "vkservo/core/error.hpp"
#include "vkservo/network/kernel_shader.hpp"
#include "vkservo/runtime/buffer.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/sequence.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using runtime::BufferSlice;

// A context, buffers and a sequence of `copies` ping-pong copies of `floats` floats each.
struct CopyWork {
  CopyWork(runtime::ContextOptions options, uint32_t floats, int copies) : context(std::move(options)) {
    const auto& pipeline = context.pipeline({network::kernel_shader(shaders::ShaderId::roofline_copy), {64, 1, 1}, {}});
    arena = std::make_unique<runtime::DescriptorArena>(context, 2, 4);
    for (int i = 0; i < 2; ++i)
      buffers.emplace_back(context, uint64_t{floats} * sizeof(float), runtime::MemoryUse::device, "buffer");
    sequence = std::make_unique<runtime::Sequence>(context);
    const BufferSlice forward[] = {BufferSlice::whole(buffers[0]), BufferSlice::whole(buffers[1])};
    const BufferSlice backward[] = {forward[1], forward[0]};
    const VkDescriptorSet sets[] = {arena->allocate(pipeline, forward), arena->allocate(pipeline, backward)};
    const uint32_t count = floats / 4;
    for (int i = 0; i < copies; ++i) {
      const auto& bindings = i % 2 ? backward : forward;
      sequence->dispatch(pipeline, sets[i % 2], runtime::PushConstants(pipeline).set("count", count),
                         runtime::linear_grid(count, 64, context.info()), {bindings[0]}, {bindings[1]}, "copy");
    }
  }
  runtime::Context context;
  std::unique_ptr<runtime::DescriptorArena> arena;
  std::vector<runtime::Buffer> buffers;
  std::unique_ptr<runtime::Sequence> sequence;
};

class FaultTest : public ::testing::Test {
 protected:
  runtime::ContextOptions options() {
    runtime::ContextOptions options = validated_options(&messages_);
    try {
      runtime::Context probe(options);
    } catch (const DeviceError& error) {
      skip_ = error.what();
    }
    return options;
  }
  // The error a run of the work ends in (fails the test if it ends in none).
  static DeviceError run_expecting_error(CopyWork& work) {
    try {
      work.sequence->run();
    } catch (const DeviceError& error) {
      return error;
    }
    ADD_FAILURE() << "the run did not fail";
    return DeviceError("none");
  }
  // A fault injected into every call named `call`.
  static std::function<VkResult(const char*)> fault_at(const char* call, VkResult result) {
    return [call, result](const char* made) { return std::strcmp(made, call) ? VK_SUCCESS : result; };
  }
  void TearDown() override {
    for (const std::string& message : messages_) ADD_FAILURE() << message;
  }
  std::vector<std::string> messages_;
  std::string skip_;
};

// A fence that times out, and a device lost at submission: each a DeviceError with its
// VkResult, the context lost, later work refused at once (instead of hanging or reusing
// the busy fence), teardown with no validation message.
TEST_F(FaultTest, AnInjectedFaultLosesTheContextAndLaterWorkIsRefused) {
  struct Case {
    const char* call;
    VkResult result;
    const char* said;
  };
  for (const Case& fault : {Case{"vkWaitForFences", VK_TIMEOUT, "did not finish within 120000 ms"},
                            Case{"vkQueueSubmit", VK_ERROR_DEVICE_LOST, "vkQueueSubmit"}}) {
    SCOPED_TRACE(fault.call);
    auto opts = options();
    if (!skip_.empty()) VKSERVO_SKIP_WITHOUT_DEVICE(skip_);
    opts.inject_fault = fault_at(fault.call, fault.result);
    {
      CopyWork work(opts, 4096, 2);
      const DeviceError error = run_expecting_error(work);
      EXPECT_EQ(error.result(), fault.result);
      EXPECT_NE(std::string(error.what()).find(fault.said), std::string::npos) << error.what();
      EXPECT_TRUE(work.context.lost());
      EXPECT_THROW(work.sequence->run(), DeviceError);
      EXPECT_THROW(work.context.pipeline({network::kernel_shader(shaders::ShaderId::roofline_copy), {32, 1, 1}, {}}),
                   DeviceError);
    }
    EXPECT_TRUE(messages_.empty());
  }
}

// Work long enough to outlive a 1 ms timeout on any device: copies of 2 x 48 MB, as many
// as take ~100 ms here (timed on a short run first). A fixed count cannot serve both a
// fast GPU (40 copies: ~1.3 ms on an H100) and lavapipe under ASan (~0.9 s a copy).
constexpr uint32_t kLongFloats = 12u << 20;

int copies_lasting_100ms(const runtime::ContextOptions& options) {
  constexpr int kProbeCopies = 2;
  CopyWork probe(options, kLongFloats, kProbeCopies);
  probe.sequence->run();  // the first run pays for first-touch of the buffers
  const auto start = std::chrono::steady_clock::now();
  probe.sequence->run();
  const double seconds_each =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / kProbeCopies;
  return std::clamp(static_cast<int>(std::ceil(0.1 / seconds_each)), kProbeCopies, 8192);
}

TEST_F(FaultTest, WorkOutlivingItsTimeoutIsDestroyedOnlyOnceItEnds) {
  auto opts = options();
  if (!skip_.empty()) VKSERVO_SKIP_WITHOUT_DEVICE(skip_);
  const int copies = copies_lasting_100ms(opts);
  opts.fence_timeout = std::chrono::milliseconds(1);
  auto work = std::make_unique<CopyWork>(opts, kLongFloats, copies);
  EXPECT_EQ(run_expecting_error(*work).result(), VK_TIMEOUT);
  ASSERT_TRUE(work->context.work_in_flight());
  // Buffers, descriptors and the sequence go while the device still copies: their
  // destruction waits. Once the work ends, the next retirement destroys them all.
  work->sequence.reset();
  work->arena.reset();
  work->buffers.clear();
  for (int i = 0; i < 6000 && work->context.work_in_flight(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(work->context.work_in_flight());
  work.reset();
  EXPECT_TRUE(messages_.empty());
}

TEST_F(FaultTest, AContextDestroyedWhileItsWorkRunsLeaksInsteadOfCrashing) {
  auto opts = options();
  if (!skip_.empty()) VKSERVO_SKIP_WITHOUT_DEVICE(skip_);
  const int copies = copies_lasting_100ms(opts);
  opts.fence_timeout = std::chrono::milliseconds(1);
  auto work = std::make_unique<CopyWork>(opts, kLongFloats, copies);
  EXPECT_EQ(run_expecting_error(*work).result(), VK_TIMEOUT);
  ASSERT_TRUE(work->context.work_in_flight());
  ::testing::internal::CaptureStderr();
  work.reset();  // waits 1 ms more, then leaves the device's objects to the process's end
  const std::string said = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(said.find("leaving its Vulkan objects undestroyed"), std::string::npos) << said;
  EXPECT_TRUE(messages_.empty());
}

TEST(FenceTimeoutVariable, IsReadAndChecked) {
  ASSERT_EQ(setenv("VKSERVO_FENCE_TIMEOUT_MS", "2500", 1), 0);
  EXPECT_EQ(runtime::ContextOptions::from_environment().fence_timeout, std::chrono::milliseconds(2500));
  for (const char* bad : {"0", "-5", "1.5", "10s", "99999999999999999999"}) {
    ASSERT_EQ(setenv("VKSERVO_FENCE_TIMEOUT_MS", bad, 1), 0);
    try {
      runtime::ContextOptions::from_environment();
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(std::string("VKSERVO_FENCE_TIMEOUT_MS='") + bad + "'"),
                std::string::npos)
          << error.what();
    }
  }
  unsetenv("VKSERVO_FENCE_TIMEOUT_MS");
}

}  // namespace
}  // namespace vkservo::testing
