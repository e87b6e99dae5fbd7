#include "vkservo/runtime/vk_check.hpp"

#include <vulkan/vulkan.hpp>  // vk::to_string, used here only

#include <cctype>

namespace vkservo {

std::string result_name(VkResult result) {
  std::string text = vk::to_string(static_cast<vk::Result>(result));
  if (text.starts_with("invalid")) return "VkResult(" + std::to_string(result) + ")";
  // vulkan.hpp spells codes as "ErrorOutOfDeviceMemory"; print the C name users grep for.
  std::string c_name = "VK";
  char previous = '_';
  for (char ch : text) {
    const bool upper = std::isupper(static_cast<unsigned char>(ch));
    if (upper && !std::isupper(static_cast<unsigned char>(previous))) c_name += '_';
    c_name += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    previous = ch;
  }
  return c_name;
}

void check(VkResult result, std::string_view call) {
  if (result == VK_SUCCESS) return;
  throw DeviceError(std::string(call) + " failed: " + result_name(result) + " (" + std::to_string(result) + ")",
                    result);
}

}  // namespace vkservo
