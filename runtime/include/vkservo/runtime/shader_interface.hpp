#pragma once
// What a compute shader declares to the host, read from its SPIR-V: descriptor bindings,
// the push-constant block (members by name and offset) and specialisation constants (by
// id and name). The GLSL is the one source of these facts: a pipeline description is
// checked against them, and push constants are filled by member name (PushConstants).
#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vkservo::runtime {

// A compute shader as the runtime takes it: its SPIR-V, and the name errors and the
// pipeline table use. The words must outlive every pipeline made from them.
struct ShaderCode {
  std::string_view name;
  std::span<const uint32_t> words;
};

struct ShaderBinding {
  uint32_t set = 0, binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  std::string name;  // the block or variable name in the GLSL
};

struct PushMember {
  std::string name;
  uint32_t offset = 0, bytes = 0;
  bool is_float = false;   // a float
  bool is_signed = false;  // an int (else, not a float, a uint)
};

struct SpecConstant {
  uint32_t id = 0;
  std::string name;
};

struct ShaderInterface {
  std::vector<ShaderBinding> bindings;   // in binding order
  std::vector<PushMember> push_members;  // in offset order
  uint32_t push_constant_bytes = 0;      // the block's size: its last member's end
  std::vector<SpecConstant> constants;   // in id order (ids 0-2: the local size)

  const ShaderBinding* binding(uint32_t set, uint32_t binding) const;
  const PushMember* push_member(std::string_view name) const;
};

// Reads the interface of `words` (a compute shader's SPIR-V). ShaderError naming `shader`
// for words that are not SPIR-V, are cut short, or use a descriptor kind vkservo does not
// bind (uniform buffers, images, samplers).
ShaderInterface reflect_shader(std::span<const uint32_t> words, std::string_view shader);

}  // namespace vkservo::runtime
