#pragma once
// Descriptor sets for a whole program from one pool, sized when the program is built
// (never a pool or an allocation per dispatch).
#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <span>

#include "vkservo/runtime/buffer.hpp"

namespace vkservo::runtime {

class Context;
class ComputePipeline;

class DescriptorArena {
 public:
  DescriptorArena(Context& context, uint32_t max_sets, uint32_t max_buffers);
  ~DescriptorArena();
  DescriptorArena(const DescriptorArena&) = delete;
  DescriptorArena& operator=(const DescriptorArena&) = delete;

  // A set for `pipeline` with binding i = bindings[i]. Throws InputError when a slice is
  // empty, misaligned (minStorageBufferOffsetAlignment) or larger than
  // maxStorageBufferRange, naming the binding and the limit; ShaderError when the count
  // does not match the pipeline.
  VkDescriptorSet allocate(const ComputePipeline& pipeline, std::span<const BufferSlice> bindings);

 private:
  Context& context_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  uint32_t sets_left_, buffers_left_;
};

}  // namespace vkservo::runtime
