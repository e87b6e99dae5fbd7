#include "vulkan_fixture.hpp"

#include <cstdlib>
#include <random>

#include "vkservo/core/error.hpp"

namespace vkservo::testing {

bool device_required() {
  const char* value = std::getenv("VKSERVO_REQUIRE_DEVICE");
  return value && std::string(value) != "0" && *value;
}

runtime::ContextOptions validated_options(std::vector<std::string>* sink) {
  runtime::ContextOptions options = runtime::ContextOptions::from_environment();
  options.validation = true;
  options.pipeline_cache_dir.clear();  // tests never touch the user's cache
  options.on_validation_message = [sink](const std::string& message) { sink->push_back(message); };
  return options;
}

void VulkanTest::SetUpTestSuite() {
  if (context_ || !unavailable_.empty()) return;
  try {
    context_ = std::make_unique<runtime::Context>(validated_options(&messages_));
  } catch (const DeviceError& error) {
    unavailable_ = error.what();
  }
}

void VulkanTest::TearDownTestSuite() {}

void VulkanTest::SetUp() {
  if (!context_) VKSERVO_SKIP_WITHOUT_DEVICE(unavailable_);
  messages_.clear();
}

void VulkanTest::TearDown() {
  if (!context_) return;
  for (const std::string& message : messages_) ADD_FAILURE() << message;
  messages_.clear();
}

uint32_t VulkanTest::seed() {
  static const uint32_t base = [] {
    if (const char* fixed = std::getenv("VKSERVO_TEST_SEED")) return static_cast<uint32_t>(std::stoul(fixed));
    return std::random_device{}();
  }();
  const uint32_t value =
      base +
      static_cast<uint32_t>(std::hash<std::string>{}(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  ::testing::Test::RecordProperty("seed", std::to_string(base));
  std::cout << "[ seed     ] VKSERVO_TEST_SEED=" << base << "\n";
  return value;
}

}  // namespace vkservo::testing
