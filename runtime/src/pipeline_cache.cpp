#include "vkservo/runtime/pipeline_cache.hpp"

#include <cstring>
#include <iostream>
#include <sstream>
#include <vector>

#include "vkservo/core/files.hpp"
#include "vkservo/runtime/vk_check.hpp"

namespace vkservo::runtime {
namespace {

constexpr uint64_t kMaxCacheBytes = uint64_t{256} << 20;  // lavapipe's for the paper network: ~2 MB

std::filesystem::path cache_file(const std::filesystem::path& directory, const DeviceInfo& info) {
  std::ostringstream name;
  name << "pipelines-";
  for (uint8_t byte : info.pipeline_cache_uuid) name << std::hex << (byte >> 4) << (byte & 15);
  name << std::hex << "-" << info.vendor_id << "-" << info.device_id << "-" << info.driver_version << ".bin";
  return directory / name.str();
}

// The driver checks the header too, but a file from another driver must not even reach it.
bool header_matches(const std::vector<char>& data, const DeviceInfo& info) {
  // Read as plain words (the layout of VkPipelineCacheHeaderVersionOne): a corrupt file's
  // version is not a valid value of the enum, so it is never loaded as one.
  struct {
    uint32_t size, version, vendor, device;
    uint8_t uuid[VK_UUID_SIZE];
  } header{};
  static_assert(sizeof(header) == sizeof(VkPipelineCacheHeaderVersionOne));
  if (data.size() < sizeof(header)) return false;
  std::memcpy(&header, data.data(), sizeof(header));
  return header.version == uint32_t{VK_PIPELINE_CACHE_HEADER_VERSION_ONE} && header.size >= sizeof(header) &&
         header.vendor == info.vendor_id && header.device == info.device_id &&
         std::memcmp(header.uuid, info.pipeline_cache_uuid.data(), VK_UUID_SIZE) == 0;
}

}  // namespace

PipelineCache::PipelineCache(VkDevice device, const DeviceInfo& info, std::filesystem::path directory)
    : device_(device) {
  std::vector<char> data;
  if (!directory.empty()) {
    file_ = cache_file(directory, info);
    try {
      const std::string bytes = read_regular_file(file_, kMaxCacheBytes, "pipeline cache");
      data.assign(bytes.begin(), bytes.end());
    } catch (const InputError& error) {
      // Missing is usual (the first start); a directory or FIFO there is said, and passed by.
      if (std::filesystem::exists(std::filesystem::symlink_status(file_)))
        std::cerr << "vkservo: " << error.what() << "; ignored\n";
    }
    if (!header_matches(data, info)) data.clear();
  }
  VkPipelineCacheCreateInfo create{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  create.initialDataSize = data.size();
  create.pInitialData = data.empty() ? nullptr : data.data();
  VkResult result = vkCreatePipelineCache(device_, &create, nullptr, &cache_);
  if (result != VK_SUCCESS && !data.empty()) {
    // A damaged file costs a recompile, never a failure.
    create.initialDataSize = 0;
    create.pInitialData = nullptr;
    data.clear();
    result = vkCreatePipelineCache(device_, &create, nullptr, &cache_);
  }
  check(result, "vkCreatePipelineCache");
  loaded_bytes_ = data.size();
}

PipelineCache::~PipelineCache() { vkDestroyPipelineCache(device_, cache_, nullptr); }

void PipelineCache::save() const {
  if (file_.empty()) return;
  size_t size = 0;
  check(vkGetPipelineCacheData(device_, cache_, &size, nullptr), "vkGetPipelineCacheData");
  std::vector<char> data(size);
  check(vkGetPipelineCacheData(device_, cache_, &size, data.data()), "vkGetPipelineCacheData");
  std::error_code error;
  std::filesystem::create_directories(file_.parent_path(), error);
  try {
    write_file_atomically(file_, std::string_view(data.data(), size));
  } catch (const InputError& failure) {
    throw InputError(std::string("pipeline cache not saved (the next start compiles again): ") + failure.what());
  }
}

}  // namespace vkservo::runtime
