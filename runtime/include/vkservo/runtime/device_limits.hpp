#pragma once
// Limits to run a device as if it reported them: how vkservo is tested against devices
// smaller than the one at hand (embedded GPUs, Vulkan's minimums). A limit only ever
// lowers what the device has (a value above it is ignored), so nothing is promised that
// the hardware cannot do. Written as VKSERVO_LIMITS, e.g.
//   max_storage_buffer_range=64MiB,max_shared=16KiB,max_invocations=128,subgroup=none,fp16=0,max_texel_elements=65536
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "vkservo/runtime/device_info.hpp"

namespace vkservo::runtime {

struct DeviceLimits {
  std::optional<uint64_t> max_storage_buffer_range;   // max_storage_buffer_range (bytes)
  std::optional<uint64_t> max_texel_buffer_elements;  // max_texel_elements
  // maxComputeWorkGroupInvocations and Size[0] (max_invocations), maxComputeSharedMemorySize (max_shared)
  std::optional<uint32_t> max_workgroup_invocations, max_shared_memory_bytes;
  std::optional<uint32_t> subgroup_size;  // subgroup=N lanes; 0 (subgroup=none): no subgroup operations
  std::optional<bool> fp16;               // fp16=0: no shaderFloat16, 16-bit storage or RGBA16F texels
  std::optional<bool> texel_buffers;      // texel=0: no RGBA32F uniform texel buffers

  // "key=value,..." as above: sizes in bytes with an optional KiB, MiB or GiB. InputError
  // naming `what`, the key and the value for anything else.
  static DeviceLimits parse(std::string_view text, const std::string& what = "VKSERVO_LIMITS");
  bool empty() const;
  // Lowers `info`'s limits to these (never raises one).
  void apply(DeviceInfo& info) const;
  std::string str() const;  // as parse() reads it
};

}  // namespace vkservo::runtime
