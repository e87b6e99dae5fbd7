#pragma once
// Tests that touch Vulkan share one Context per test program, created with the
// Khronos validation layer (synchronisation validation included). Any validation
// message during a test fails it. Without a Vulkan device the tests skip with a
// message, or fail under VKSERVO_REQUIRE_DEVICE=1 (CI, which always has lavapipe).
#include <gtest/gtest.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "vkservo/runtime/context.hpp"

namespace vkservo::testing {

// VKSERVO_REQUIRE_DEVICE=1 (set by .ci/run): a missing device or validation layer fails
// the tests that need one instead of skipping them, so such a machine cannot pass.
bool device_required();
#define VKSERVO_SKIP_WITHOUT_DEVICE(why)                                                                              \
  do {                                                                                                                \
    if (::vkservo::testing::device_required()) FAIL() << "VKSERVO_REQUIRE_DEVICE=1, but no Vulkan device: " << (why); \
    GTEST_SKIP() << "no Vulkan device: " << (why);                                                                    \
  } while (0)

// Options for a validated context whose messages land in `sink`.
runtime::ContextOptions validated_options(std::vector<std::string>* sink);

class VulkanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite();
  static void TearDownTestSuite();
  void SetUp() override;
  void TearDown() override;

  runtime::Context& context() { return *context_; }
  // A seed for fresh random inputs: random per run, printed so a failure can be rerun
  // with VKSERVO_TEST_SEED=<seed>.
  uint32_t seed();

  static inline std::unique_ptr<runtime::Context> context_;
  static inline std::vector<std::string> messages_;
  static inline std::string unavailable_;
};

}  // namespace vkservo::testing
