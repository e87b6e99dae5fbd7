#pragma once
// Checking Vulkan results: every failed call becomes a DeviceError naming it.
#include <vulkan/vulkan_core.h>

#include <string>
#include <string_view>

#include "vkservo/core/error.hpp"

namespace vkservo {

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" for a result code; "VkResult(<n>)" for unknown ones.
std::string result_name(VkResult result);

// Throws DeviceError naming `call` and the result code unless `result` is VK_SUCCESS.
void check(VkResult result, std::string_view call);

}  // namespace vkservo
