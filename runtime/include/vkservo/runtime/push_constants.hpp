#pragma once
// A dispatch's push constants, set by the member names of the shader's push-constant
// block (read from its SPIR-V): no C++ struct mirrors the GLSL. Each member must be set
// once, with a value of its type and range, before the bytes are taken.
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vkservo::runtime {

class ComputePipeline;
struct PushMember;

class PushConstants {
 public:
  explicit PushConstants(const ComputePipeline& pipeline);

  // ShaderError naming the shader and member for a name the block lacks, a float given
  // to an integer member (or the reverse), or an integer outside the member's range.
  template <std::integral T>
  PushConstants& set(std::string_view member, T value) {
    return set_integer(member, static_cast<int64_t>(value), std::in_range<int64_t>(value));
  }
  PushConstants& set(std::string_view member, float value);

  // The block's bytes; ShaderError naming the first member left unset.
  std::span<const std::byte> bytes() const;

 private:
  PushConstants& set_integer(std::string_view member, int64_t value, bool representable);
  const PushMember& find(std::string_view member, bool is_float) const;
  void store(const PushMember& member, uint32_t bits);

  const ComputePipeline& pipeline_;
  std::vector<std::byte> bytes_;
  std::vector<bool> set_;  // per member of the block, in the interface's order
};

}  // namespace vkservo::runtime
