#pragma once
// Errors thrown by vkservo. One type per kind of failure, all deriving from Error, so a
// caller can catch what it can handle (a bad input) and let the rest (a lost device) go.
// Header-only and free of Vulkan, so that servo/ (which knows no Vulkan) throws them too.
#include <cstdint>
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
  // `result`: the VkResult of the failed call, 0 (VK_SUCCESS) when none failed.
  explicit DeviceError(std::string message, int32_t result = 0) : Error(std::move(message)), result_(result) {}
  int32_t result() const { return result_; }

 private:
  int32_t result_;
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

}  // namespace vkservo
