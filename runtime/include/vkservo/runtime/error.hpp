#pragma once
// Errors thrown by vkservo. One type per kind of failure, all deriving from Error, so a
// caller can catch what it can handle (a bad input) and let the rest (a lost device) go.
#include <vulkan/vulkan_core.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace vkservo {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The Vulkan device or driver failed, or none is there.
class DeviceError : public Error {
 public:
  DeviceError(std::string message, VkResult result = VK_SUCCESS)
      : Error(std::move(message)), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

// A shader or pipeline cannot be built for this device.
class ShaderError : public Error {
 public:
  using Error::Error;
};

// A model file or network description is malformed or unsupported.
class ModelError : public Error {
 public:
  using Error::Error;
};

// A caller passed a shape, buffer or value an op cannot take.
class InputError : public Error {
 public:
  using Error::Error;
};

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" for a result code; "VkResult(<n>)" for unknown ones.
std::string result_name(VkResult result);

// Throws DeviceError naming `call` and the result code unless `result` is VK_SUCCESS.
void check(VkResult result, std::string_view call);

}  // namespace vkservo
