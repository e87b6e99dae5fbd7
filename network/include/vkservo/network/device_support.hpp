#pragma once
// What vkservo can run on a device, and why not where it cannot: each kernel variant of
// each op, and each precision. `vkservo devices` prints it, so a user on a new board sees
// at once what they will get.
#include <string>
#include <vector>

#include "vkservo/runtime/device_info.hpp"

namespace vkservo::network {

struct Support {
  std::string what;  // "conv subgroup", "fp16 weights", ...
  bool runs = false;
  std::string why;  // what it needs, and what the device has
};

std::vector<Support> kernel_support(const runtime::DeviceInfo& device);
std::vector<Support> precision_support(const runtime::DeviceInfo& device);

}  // namespace vkservo::network
