#pragma once
// One VkPipelineCache per context, persisted to disk so the second start does not
// recompile. The file is keyed by the device's pipelineCacheUUID, vendor, device and
// driver version; a file whose header does not match this device is ignored.
#include <vulkan/vulkan_core.h>

#include <filesystem>

#include "vkservo/runtime/device_info.hpp"

namespace vkservo::runtime {

class PipelineCache {
 public:
  // `directory` empty: an in-memory cache that is never saved.
  PipelineCache(VkDevice device, const DeviceInfo& info, std::filesystem::path directory);
  ~PipelineCache();
  PipelineCache(const PipelineCache&) = delete;
  PipelineCache& operator=(const PipelineCache&) = delete;

  VkPipelineCache handle() const { return cache_; }
  const std::filesystem::path& file() const { return file_; }
  // Bytes taken from the file at start (0: no file, or one for another device).
  size_t loaded_bytes() const { return loaded_bytes_; }
  // Writes the cache atomically (temporary file, then rename). Throws DeviceError on
  // a Vulkan failure and InputError when the file cannot be written.
  void save() const;

 private:
  VkDevice device_;
  VkPipelineCache cache_ = VK_NULL_HANDLE;
  std::filesystem::path file_;
  size_t loaded_bytes_ = 0;
};

}  // namespace vkservo::runtime
