#pragma once
// Descriptor sets for a whole program from one pool, sized when the program is built
// (never a pool or an allocation per dispatch).
#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vkservo/runtime/buffer.hpp"

namespace vkservo::runtime {

class Context;
class ComputePipeline;

// Bytes of one texel of the formats texel-buffer kernels read (R32F, RGBA32F; R16F and RGBA16F for fp16 storage).
constexpr uint64_t texel_bytes(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    case VK_FORMAT_R16G16B16A16_SFLOAT: return 8;
    case VK_FORMAT_R16_SFLOAT: return 2;
    default: return 4;  // R32F
  }
}

class DescriptorArena {
 public:
  DescriptorArena(Context& context, uint32_t max_sets, uint32_t max_buffers);
  ~DescriptorArena();
  DescriptorArena(const DescriptorArena&) = delete;
  DescriptorArena& operator=(const DescriptorArena&) = delete;

  // A set for `pipeline` with binding i = bindings[i] (a buffer view of the pipeline's
  // format where it reads a texel buffer; the arena owns the views). Throws InputError when
  // a slice is empty, misaligned (minStorageBufferOffsetAlignment, or
  // minTexelBufferOffsetAlignment and whole texels) or larger than maxStorageBufferRange
  // (maxTexelBufferElements), naming the binding and the limit; ShaderError when the count
  // does not match the pipeline.
  VkDescriptorSet allocate(const ComputePipeline& pipeline, std::span<const BufferSlice> bindings);

 private:
  VkBufferView texel_view(const std::string& where, const BufferSlice& slice, VkFormat format);

  Context& context_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  std::vector<VkBufferView> views_;
  uint32_t sets_left_, buffers_left_;
};

}  // namespace vkservo::runtime
