#pragma once
// A Vulkan object of a device, owned: destroyed with its vkDestroy* when the owner goes,
// so a constructor that throws after creating some objects leaks none of them, and
// members declared in creation order are destroyed in the reverse.
#include <vulkan/vulkan_core.h>

#include <utility>

namespace vkservo::runtime {

template <typename Handle, void (*Destroy)(VkDevice, Handle, const VkAllocationCallbacks*)>
class DeviceHandle {
 public:
  explicit DeviceHandle(VkDevice device) : device_(device) {}
  ~DeviceHandle() { reset(); }
  DeviceHandle(const DeviceHandle&) = delete;
  DeviceHandle& operator=(const DeviceHandle&) = delete;
  DeviceHandle(DeviceHandle&& other) noexcept
      : device_(other.device_), handle_(std::exchange(other.handle_, Handle(VK_NULL_HANDLE))) {}

  Handle get() const { return handle_; }
  const Handle* address() const { return &handle_; }
  // Where a vkCreate* call writes the new object (any earlier one is destroyed first).
  Handle* replace() {
    reset();
    return &handle_;
  }
  void reset() {
    if (handle_ != VK_NULL_HANDLE) Destroy(device_, handle_, nullptr);
    handle_ = VK_NULL_HANDLE;
  }

 private:
  VkDevice device_;
  Handle handle_ = VK_NULL_HANDLE;
};

}  // namespace vkservo::runtime
