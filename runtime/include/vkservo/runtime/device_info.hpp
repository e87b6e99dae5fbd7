#pragma once
// What vkservo needs to know about a Vulkan physical device, and how it picks one.
#include <vulkan/vulkan_core.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vkservo::runtime {

// What to tell a user who has no Vulkan device: how to install lavapipe.
extern const char* const kNoDeviceHelp;
// vkCreateInstance's result: no driver, or a driver manifest the loader cannot parse,
// becomes a DeviceError with kNoDeviceHelp; other failures as vkservo::check.
void check_instance_result(VkResult result);

struct DeviceInfo {
  uint32_t index = 0;  // position in vkEnumeratePhysicalDevices
  VkPhysicalDevice handle = VK_NULL_HANDLE;
  std::string name;
  std::string driver;  // driver name and info where the device reports them
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t api_version = 0;
  uint32_t vendor_id = 0, device_id = 0, driver_version = 0;
  std::array<uint8_t, VK_UUID_SIZE> pipeline_cache_uuid{};

  uint64_t max_storage_buffer_range = 0;
  uint64_t max_memory_allocation_size = 0;
  uint64_t min_storage_buffer_offset_alignment = 0;
  // Uniform texel buffers (textureBuffer) of R32F and RGBA32F: on CPU drivers a texel fetch
  // is a vector gather where a storage-buffer load is a loop over the lanes.
  bool texel_buffers = false;
  bool texel_buffers_fp16 = false;  // R16F and RGBA16F uniform texel buffers too (fp16 storage for the texel kernels)
  uint64_t max_texel_buffer_elements = 0;
  uint64_t min_texel_buffer_offset_alignment = 0;
  uint32_t max_push_constants_size = 0;
  uint32_t max_compute_shared_memory_size = 0;
  uint32_t max_compute_workgroup_invocations = 0;
  std::array<uint32_t, 3> max_compute_workgroup_size{};
  std::array<uint32_t, 3> max_compute_workgroup_count{};
  uint32_t subgroup_size = 0;
  bool subgroup_broadcast = false;  // basic and ballot subgroup operations in compute shaders
  bool shader_float16 = false;
  bool storage_buffer_16bit = false;
  bool timestamps = false;  // timestampComputeAndGraphics and valid bits on the compute queue
  float timestamp_period_ns = 0;
  uint64_t device_local_bytes = 0;

  uint32_t compute_queue_family = 0;
  bool compute_only_queue = false;  // a family with compute but no graphics
  uint32_t timestamp_valid_bits = 0;
};

// Every device the instance sees, with the properties above filled in.
std::vector<DeviceInfo> query_devices(VkInstance instance);
// The same from a short-lived instance of its own (handles are not valid afterwards);
// throws DeviceError, saying how to install lavapipe, when no driver is there.
std::vector<DeviceInfo> list_devices();

// discrete > integrated > virtual > CPU > other; the first of a kind wins. `selector`
// (from VKSERVO_DEVICE) is an index or a case-insensitive substring of the name; a
// selector that matches nothing throws DeviceError listing what is there. Devices
// without a compute queue are never chosen.
uint32_t choose_device(const std::vector<DeviceInfo>& devices, const std::optional<std::string>& selector);

std::string type_name(VkPhysicalDeviceType type);
std::string api_version_string(uint32_t version);
// A multi-line description of the limits that matter to vkservo.
std::string describe(const DeviceInfo& info);

}  // namespace vkservo::runtime
