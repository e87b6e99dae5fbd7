#include <gtest/gtest.h>

#include <cstdlib>

#include "vkservo/runtime/buffer.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/device_info.hpp"
#include "vkservo/runtime/vk_check.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

using runtime::DeviceInfo;

DeviceInfo device(uint32_t index, std::string name, VkPhysicalDeviceType type, bool compute = true) {
  DeviceInfo d;
  d.index = index;
  d.name = std::move(name);
  d.type = type;
  d.compute_queue_family = compute ? 0 : UINT32_MAX;
  return d;
}

const std::vector<DeviceInfo> kDevices = {
    device(0, "llvmpipe (LLVM 15.0.6, 256 bits)", VK_PHYSICAL_DEVICE_TYPE_CPU),
    device(1, "Intel(R) UHD Graphics 620", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU),
    device(2, "NVIDIA GeForce RTX 3080", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU),
    device(3, "Virtual GPU", VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU),
};

TEST(ChooseDevice, PrefersDiscreteThenIntegratedThenVirtualThenCpu) {
  EXPECT_EQ(runtime::choose_device(kDevices, std::nullopt), 2u);
  EXPECT_EQ(runtime::choose_device({kDevices[0], kDevices[1], kDevices[3]}, std::nullopt), 1u);
  EXPECT_EQ(runtime::choose_device({kDevices[0], kDevices[3]}, std::nullopt), 3u);
  EXPECT_EQ(runtime::choose_device({kDevices[0]}, std::nullopt), 0u);
}

TEST(ChooseDevice, SkipsDevicesWithoutAComputeQueue) {
  const std::vector<DeviceInfo> devices = {device(0, "gpu", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, false),
                                           device(1, "cpu", VK_PHYSICAL_DEVICE_TYPE_CPU)};
  EXPECT_EQ(runtime::choose_device(devices, std::nullopt), 1u);
}

TEST(ChooseDevice, OverrideByIndexOrCaseInsensitiveName) {
  EXPECT_EQ(runtime::choose_device(kDevices, std::string("0")), 0u);
  EXPECT_EQ(runtime::choose_device(kDevices, std::string("3")), 3u);
  EXPECT_EQ(runtime::choose_device(kDevices, std::string("LLVMPIPE")), 0u);
  EXPECT_EQ(runtime::choose_device(kDevices, std::string("uhd")), 1u);
}

TEST(ChooseDevice, UnknownSelectorListsTheDevices) {
  try {
    runtime::choose_device(kDevices, std::string("radeon"));
    FAIL() << "an unknown device was chosen";
  } catch (const DeviceError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("radeon"), std::string::npos) << message;
    EXPECT_NE(message.find("NVIDIA GeForce RTX 3080"), std::string::npos) << message;
  }
  EXPECT_THROW(runtime::choose_device(kDevices, std::string("9")), DeviceError);
}

TEST(ChooseDevice, NoDeviceSaysHowToInstallLavapipe) {
  try {
    runtime::choose_device({}, std::nullopt);
    FAIL();
  } catch (const DeviceError& error) {
    EXPECT_NE(std::string(error.what()).find("mesa-vulkan-drivers"), std::string::npos) << error.what();
  }
}

TEST(ResultName, NamesVulkanCodes) {
  EXPECT_EQ(result_name(VK_SUCCESS), "VK_SUCCESS");
  EXPECT_EQ(result_name(VK_ERROR_OUT_OF_DEVICE_MEMORY), "VK_ERROR_OUT_OF_DEVICE_MEMORY");
  EXPECT_EQ(result_name(VK_ERROR_DEVICE_LOST), "VK_ERROR_DEVICE_LOST");
  EXPECT_EQ(result_name(static_cast<VkResult>(-123456)), "VkResult(-123456)");
}

TEST(Check, ThrowsWithTheCallAndTheCode) {
  EXPECT_NO_THROW(check(VK_SUCCESS, "vkFoo"));
  try {
    check(VK_ERROR_INITIALIZATION_FAILED, "vkCreateFoo");
    FAIL();
  } catch (const DeviceError& error) {
    EXPECT_EQ(error.result(), VK_ERROR_INITIALIZATION_FAILED);
    EXPECT_NE(std::string(error.what()).find("vkCreateFoo"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("VK_ERROR_INITIALIZATION_FAILED"), std::string::npos);
  }
}

// The loader reads its driver list from the environment at every vkCreateInstance.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) setenv(name_, old_->c_str(), 1);
    else unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(NoVulkanDevice, ContextSaysHowToInstallLavapipe) {
  ScopedEnv drivers("VK_DRIVER_FILES", "/nonexistent/vkservo_icd.json");
  ScopedEnv icds("VK_ICD_FILENAMES", "/nonexistent/vkservo_icd.json");
  runtime::ContextOptions options;
  options.pipeline_cache_dir.clear();
  try {
    runtime::Context context(options);
    FAIL() << "a context was made without any Vulkan driver";
  } catch (const DeviceError& error) {
    EXPECT_NE(std::string(error.what()).find("mesa-vulkan-drivers"), std::string::npos) << error.what();
  }
  EXPECT_THROW(runtime::list_devices(), DeviceError);
}

// VKSERVO_SUBGROUP_KERNELS=0 is the device limit subgroup=none, beside the others asked for.
TEST(ContextOptions, SubgroupKernelsOffIsTheLimitSubgroupNone) {
  ScopedEnv limits("VKSERVO_LIMITS", "max_invocations=128");
  {
    ScopedEnv off("VKSERVO_SUBGROUP_KERNELS", "0");
    const runtime::ContextOptions options = runtime::ContextOptions::from_environment();
    EXPECT_EQ(options.limits.subgroup_size, std::optional<uint32_t>(0));
    EXPECT_EQ(options.limits.max_workgroup_invocations, std::optional<uint32_t>(128));
  }
  ScopedEnv on("VKSERVO_SUBGROUP_KERNELS", "1");
  EXPECT_FALSE(runtime::ContextOptions::from_environment().limits.subgroup_size.has_value());
}

TEST(DeviceSelection, UnknownVkservoDeviceIsAClearError) {
  runtime::ContextOptions options;
  options.device = "no-such-gpu-anywhere";
  try {
    runtime::Context context(options);
    FAIL();
  } catch (const DeviceError& error) {
    EXPECT_NE(std::string(error.what()).find("no-such-gpu-anywhere"), std::string::npos) << error.what();
  }
}

class ContextTest : public VulkanTest {};

TEST_F(ContextTest, ReportsTheLimitsThatMatter) {
  const DeviceInfo& info = context().info();
  EXPECT_GE(info.max_storage_buffer_range, 1u << 27) << "Vulkan guarantees 2^27";
  EXPECT_GE(info.max_compute_shared_memory_size, 16384u);
  EXPECT_GE(info.max_compute_workgroup_invocations, 128u);
  EXPECT_GT(info.subgroup_size, 0u);
  EXPECT_NE(info.compute_queue_family, UINT32_MAX);
  const std::string text = runtime::describe(info);
  EXPECT_NE(text.find("maxStorageBufferRange"), std::string::npos);
  EXPECT_NE(text.find(info.name), std::string::npos);
}

TEST_F(ContextTest, AllocationOverTheDeviceLimitIsAClearError) {
  try {
    runtime::Buffer huge(context(), context().info().max_memory_allocation_size + 1, runtime::MemoryUse::device,
                         "huge");
    FAIL();
  } catch (const DeviceError& error) {
    EXPECT_NE(std::string(error.what()).find("maxMemoryAllocationSize"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("huge"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vkservo::testing
