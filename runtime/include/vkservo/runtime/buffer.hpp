#pragma once
// A VkBuffer with its own memory, and slices of it (what shaders bind).
#include <vulkan/vulkan_core.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace vkservo::runtime {

class Context;

enum class MemoryUse {
  device,    // device-local: weights and activations
  upload,    // host-visible, written by the host (staging towards the device)
  readback,  // host-visible, read by the host (cached where the device offers it)
};

class Buffer {
 public:
  // Throws DeviceError naming the size and the limit when the device cannot hold it.
  Buffer(Context& context, uint64_t bytes, MemoryUse use, std::string label = {});
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  uint64_t size() const { return size_; }
  const std::string& label() const { return label_; }
  // Host pointer of persistently mapped, host-coherent memory; nullptr otherwise.
  // (On unified-memory devices such as lavapipe even device buffers are mapped.)
  std::byte* mapped() const { return mapped_; }

 private:
  void release() noexcept;

  Context* context_ = nullptr;
  VkDevice device_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  uint64_t size_ = 0;
  uint64_t allocated_ = 0;  // bytes of device memory counted in the context
  std::byte* mapped_ = nullptr;
  std::string label_;
};

// A byte range of a buffer: the unit of binding and of hazard tracking.
struct BufferSlice {
  const Buffer* buffer = nullptr;
  uint64_t offset = 0;
  uint64_t size = 0;

  static BufferSlice whole(const Buffer& buffer) { return {&buffer, 0, buffer.size()}; }
  // A sub-range; throws InputError if it does not lie inside this slice.
  BufferSlice sub(uint64_t offset, uint64_t size) const;
  bool overlaps(const BufferSlice& other) const;
  std::string describe() const;  // "label[offset, offset+size)"
};

}  // namespace vkservo::runtime
