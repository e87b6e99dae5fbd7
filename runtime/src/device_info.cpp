#include "vkservo/runtime/device_info.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "vkservo/runtime/vk_check.hpp"

namespace vkservo::runtime {

const char* const kNoDeviceHelp =
    "no Vulkan device with a compute queue found. vkservo runs on any Vulkan 1.1 device; on a machine "
    "without a GPU install Mesa's CPU driver lavapipe (Debian: apt-get install mesa-vulkan-drivers) and "
    "check with `vulkaninfo --summary`";

namespace {

int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

void fill_queue_family(DeviceInfo& info) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(info.handle, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(info.handle, &count, families.data());
  std::optional<uint32_t> any_compute, compute_only;
  for (uint32_t i = 0; i < count; ++i) {
    const VkQueueFlags flags = families[i].queueFlags;
    if (!(flags & VK_QUEUE_COMPUTE_BIT)) continue;
    if (!any_compute) any_compute = i;
    if (!(flags & VK_QUEUE_GRAPHICS_BIT) && !compute_only) compute_only = i;
  }
  info.compute_only_queue = compute_only.has_value();
  info.compute_queue_family = compute_only ? *compute_only : any_compute.value_or(UINT32_MAX);
  if (info.compute_queue_family != UINT32_MAX)
    info.timestamp_valid_bits = families[info.compute_queue_family].timestampValidBits;
}

DeviceInfo query_device(VkPhysicalDevice handle, uint32_t index) {
  DeviceInfo info;
  info.index = index;
  info.handle = handle;

  VkPhysicalDeviceProperties base{};
  vkGetPhysicalDeviceProperties(handle, &base);
  info.api_version = base.apiVersion;
  const bool vulkan12 = base.apiVersion >= VK_API_VERSION_1_2;

  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceMaintenance3Properties maintenance3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  subgroup.pNext = &maintenance3;
  if (vulkan12) maintenance3.pNext = &driver;
  VkPhysicalDeviceProperties2 properties{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &subgroup};
  vkGetPhysicalDeviceProperties2(handle, &properties);
  const VkPhysicalDeviceLimits& limits = properties.properties.limits;

  info.name = properties.properties.deviceName;
  if (vulkan12) info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
  info.type = properties.properties.deviceType;
  info.vendor_id = properties.properties.vendorID;
  info.device_id = properties.properties.deviceID;
  info.driver_version = properties.properties.driverVersion;
  std::memcpy(info.pipeline_cache_uuid.data(), properties.properties.pipelineCacheUUID, VK_UUID_SIZE);
  info.max_storage_buffer_range = limits.maxStorageBufferRange;
  info.max_memory_allocation_size = maintenance3.maxMemoryAllocationSize;
  info.min_storage_buffer_offset_alignment = limits.minStorageBufferOffsetAlignment;
  info.max_texel_buffer_elements = limits.maxTexelBufferElements;
  info.min_texel_buffer_offset_alignment = limits.minTexelBufferOffsetAlignment;
  info.texel_buffers = true;
  for (VkFormat format : {VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT}) {
    VkFormatProperties format_properties{};
    vkGetPhysicalDeviceFormatProperties(handle, format, &format_properties);
    if (!(format_properties.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT)) info.texel_buffers = false;
  }
  info.texel_buffers_fp16 = info.texel_buffers;
  for (VkFormat format : {VK_FORMAT_R16_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT}) {
    VkFormatProperties format_properties{};
    vkGetPhysicalDeviceFormatProperties(handle, format, &format_properties);
    if (!(format_properties.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT))
      info.texel_buffers_fp16 = false;
  }
  info.max_push_constants_size = limits.maxPushConstantsSize;
  info.max_compute_shared_memory_size = limits.maxComputeSharedMemorySize;
  info.max_compute_workgroup_invocations = limits.maxComputeWorkGroupInvocations;
  for (int i = 0; i < 3; ++i) {
    info.max_compute_workgroup_size[i] = limits.maxComputeWorkGroupSize[i];
    info.max_compute_workgroup_count[i] = limits.maxComputeWorkGroupCount[i];
  }
  info.subgroup_size = subgroup.subgroupSize;
  constexpr VkSubgroupFeatureFlags kBroadcast = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_BALLOT_BIT;
  info.subgroup_broadcast = (subgroup.supportedOperations & kBroadcast) == kBroadcast &&
                            (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) != 0;
  info.timestamp_period_ns = limits.timestampPeriod;

  VkPhysicalDevice16BitStorageFeatures storage16{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_16BIT_STORAGE_FEATURES};
  VkPhysicalDeviceShaderFloat16Int8Features float16{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_FLOAT16_INT8_FEATURES};
  if (vulkan12) storage16.pNext = &float16;
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &storage16};
  vkGetPhysicalDeviceFeatures2(handle, &features);
  info.storage_buffer_16bit = storage16.storageBuffer16BitAccess;
  info.shader_float16 = vulkan12 && float16.shaderFloat16;

  VkPhysicalDeviceMemoryProperties memory{};
  vkGetPhysicalDeviceMemoryProperties(handle, &memory);
  for (uint32_t i = 0; i < memory.memoryHeapCount; ++i)
    if (memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      info.device_local_bytes += memory.memoryHeaps[i].size;

  fill_queue_family(info);
  info.timestamps = limits.timestampComputeAndGraphics && info.timestamp_valid_bits > 0;
  return info;
}

}  // namespace

std::vector<DeviceInfo> query_devices(VkInstance instance) {
  uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> handles(count);
  check(vkEnumeratePhysicalDevices(instance, &count, handles.data()), "vkEnumeratePhysicalDevices");
  std::vector<DeviceInfo> devices;
  for (uint32_t i = 0; i < count; ++i) devices.push_back(query_device(handles[i], i));
  return devices;
}

void check_instance_result(VkResult result) {
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER) throw DeviceError(kNoDeviceHelp, result);
  if (result == VK_ERROR_OUT_OF_HOST_MEMORY) {
    // What the loader returns for a driver manifest it cannot parse, long before memory runs out.
    std::string where = "the JSON files in /usr/share/vulkan/icd.d";
    for (const char* variable : {"VK_DRIVER_FILES", "VK_ICD_FILENAMES", "VK_ADD_DRIVER_FILES"})
      if (const char* value = std::getenv(variable); value && *value) where = std::string(variable) + "=" + value;
    throw DeviceError(std::string(kNoDeviceHelp) +
                          ". vkCreateInstance returned VK_ERROR_OUT_OF_HOST_MEMORY, as the Vulkan "
                          "loader does for a malformed driver manifest: check " +
                          where,
                      result);
  }
  check(result, "vkCreateInstance");
}

std::vector<DeviceInfo> list_devices() {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_2;
  VkInstanceCreateInfo create{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  create.pApplicationInfo = &app;
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult result = vkCreateInstance(&create, nullptr, &instance);
  check_instance_result(result);
  std::vector<DeviceInfo> devices;
  try {
    devices = query_devices(instance);
  } catch (...) {
    vkDestroyInstance(instance, nullptr);
    throw;
  }
  vkDestroyInstance(instance, nullptr);
  for (DeviceInfo& d : devices) d.handle = VK_NULL_HANDLE;
  return devices;
}

uint32_t choose_device(const std::vector<DeviceInfo>& devices, const std::optional<std::string>& selector) {
  auto usable = [](const DeviceInfo& d) { return d.compute_queue_family != UINT32_MAX; };
  if (selector && !selector->empty()) {
    const std::string wanted = lower(*selector);
    const bool is_index = std::all_of(wanted.begin(), wanted.end(), [](unsigned char c) { return std::isdigit(c); });
    for (const DeviceInfo& d : devices) {
      const bool match = is_index ? std::to_string(d.index) == wanted : lower(d.name).find(wanted) != std::string::npos;
      if (!match) continue;
      if (!usable(d))
        throw DeviceError("VKSERVO_DEVICE=" + *selector + " selects '" + d.name + "', which has no compute queue");
      return d.index;
    }
    std::string listing;
    for (const DeviceInfo& d : devices) listing += "\n  " + std::to_string(d.index) + ": " + d.name;
    throw DeviceError("VKSERVO_DEVICE=" + *selector +
                      " matches no Vulkan device (give an index or part of a name); devices:" +
                      (listing.empty() ? std::string(" none") : listing));
  }
  const DeviceInfo* best = nullptr;
  for (const DeviceInfo& d : devices)
    if (usable(d) && (!best || type_rank(d.type) < type_rank(best->type))) best = &d;
  if (!best) throw DeviceError(kNoDeviceHelp, VK_ERROR_INITIALIZATION_FAILED);
  return best->index;
}

std::string type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

std::string api_version_string(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

std::string describe(const DeviceInfo& d) {
  auto mib = [](uint64_t bytes) { return std::to_string(bytes / (1024 * 1024)) + " MiB"; };
  std::ostringstream out;
  out << d.index << ": " << d.name << " (" << type_name(d.type) << ", Vulkan " << api_version_string(d.api_version)
      << (d.driver.empty() ? "" : ", " + d.driver) << ")\n"
      << "    maxStorageBufferRange         " << d.max_storage_buffer_range << " (" << mib(d.max_storage_buffer_range)
      << ")\n"
      << "    maxMemoryAllocationSize       " << d.max_memory_allocation_size << " ("
      << mib(d.max_memory_allocation_size) << ")\n"
      << "    maxComputeSharedMemorySize    " << d.max_compute_shared_memory_size << "\n"
      << "    maxComputeWorkGroupInvocations " << d.max_compute_workgroup_invocations << "\n"
      << "    maxComputeWorkGroupSize       " << d.max_compute_workgroup_size[0] << " x "
      << d.max_compute_workgroup_size[1] << " x " << d.max_compute_workgroup_size[2] << "\n"
      << "    subgroupSize                  " << d.subgroup_size
      << (d.subgroup_broadcast ? " (broadcast in compute)" : "") << "\n"
      << "    shaderFloat16                 " << (d.shader_float16 ? "yes" : "no") << "\n"
      << "    storageBuffer16BitAccess      " << (d.storage_buffer_16bit ? "yes" : "no") << "\n"
      << "    R16F/RGBA16F texel buffers    " << (d.texel_buffers_fp16 ? "yes" : "no") << "\n"
      << "    timestamps                    "
      << (d.timestamps ? "yes (" + std::to_string(d.timestamp_valid_bits) + " bits, " +
                             std::to_string(d.timestamp_period_ns) + " ns/tick)"
                       : std::string("no"))
      << "\n"
      << "    compute queue family          " << d.compute_queue_family
      << (d.compute_only_queue ? " (compute only)" : "") << "\n"
      << "    device-local memory           " << mib(d.device_local_bytes) << "\n";
  return out.str();
}

}  // namespace vkservo::runtime
