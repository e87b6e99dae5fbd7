#pragma once
// A compute pipeline built from embedded SPIR-V. What the shader declares (its bindings in
// set 0, its push-constant block, its specialisation constants) is read from the SPIR-V
// (shader_interface.hpp), and the description is checked against it: a texel format for
// each texel-buffer binding and none for a storage buffer, a value for each
// specialisation constant by its GLSL name (ids 0-2 are the local size).
#include <vulkan/vulkan_core.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vkservo/runtime/device_handle.hpp"
#include "vkservo/runtime/shader_interface.hpp"

namespace vkservo::runtime {

class Context;

// A specialisation constant's value, by its name in the GLSL (bools as 0/1). The name
// must outlive the description: a string literal.
struct SpecValue {
  std::string_view name;
  uint32_t value = 0;
};

struct PipelineDesc {
  ShaderCode shader;
  std::array<uint32_t, 3> local_size{64, 1, 1};
  std::vector<SpecValue> constants;  // every one the shader declares after the local size
  // Per binding: VK_FORMAT_UNDEFINED for a storage buffer, else the format of a uniform
  // texel buffer (textureBuffer). Empty: every binding is a storage buffer.
  std::vector<VkFormat> texel_formats;
  // Shared (workgroup) memory the shader declares at this local size and these constants;
  // checked against maxComputeSharedMemorySize when the pipeline is made.
  uint32_t shared_memory_bytes = 0;

  bool is_texel(uint32_t binding) const {
    return binding < texel_formats.size() && texel_formats[binding] != VK_FORMAT_UNDEFINED;
  }
  VkDescriptorType descriptor_type(uint32_t binding) const {
    return is_texel(binding) ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  }

  std::string key() const;  // identifies the pipeline in the context's table
};

class ComputePipeline {
 public:
  // Checks the description against the shader's interface and the device's limits first
  // (ShaderError naming the shader and the binding, constant or limit).
  ComputePipeline(Context& context, const PipelineDesc& desc);
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  const PipelineDesc& desc() const { return desc_; }
  const ShaderInterface& interface() const { return interface_; }
  uint32_t binding_count() const { return static_cast<uint32_t>(interface_.bindings.size()); }
  VkPipeline handle() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  VkDescriptorSetLayout set_layout() const { return set_layout_.get(); }
  std::string_view name() const { return desc_.shader.name; }

 private:
  VkDevice device_;
  PipelineDesc desc_;
  ShaderInterface interface_;
  // In creation order: destroyed in the reverse, also when the constructor throws.
  DeviceHandle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout> set_layout_;
  DeviceHandle<VkPipelineLayout, vkDestroyPipelineLayout> layout_;
  DeviceHandle<VkPipeline, vkDestroyPipeline> pipeline_;
};

}  // namespace vkservo::runtime
