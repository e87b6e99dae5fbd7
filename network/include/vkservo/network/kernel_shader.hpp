#pragma once
// The network's kernels as the runtime takes a shader: its embedded SPIR-V and name
// (the runtime reads the interface from the words and knows no kernel by name).
#include "vkservo/runtime/shader_interface.hpp"
#include "vkservo/shaders/shader_id.hpp"

namespace vkservo::network {

inline runtime::ShaderCode kernel_shader(shaders::ShaderId id) { return {shaders::name(id), shaders::spirv(id)}; }

}  // namespace vkservo::network
