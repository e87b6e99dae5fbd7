#include "vkservo/runtime/push_constants.hpp"

#include <bit>
#include <cstring>

#include "vkservo/core/error.hpp"
#include "vkservo/runtime/pipeline.hpp"

namespace vkservo::runtime {

PushConstants::PushConstants(const ComputePipeline& pipeline)
    : pipeline_(pipeline),
      bytes_(pipeline.interface().push_constant_bytes),
      set_(pipeline.interface().push_members.size(), false) {}

const PushMember& PushConstants::find(std::string_view member, bool is_float) const {
  const std::string shader(pipeline_.name());
  const PushMember* found = pipeline_.interface().push_member(member);
  if (!found) throw ShaderError("shader " + shader + ": its push constants have no member " + std::string(member));
  if (found->bytes != 4)
    throw ShaderError("shader " + shader + ": push constant " + std::string(member) + " is " +
                      std::to_string(found->bytes) + " bytes; PushConstants sets 32-bit scalars");
  if (found->is_float != is_float)
    throw ShaderError("shader " + shader + ": push constant " + std::string(member) + " is " +
                      (found->is_float ? "a float, given an integer" : "an integer, given a float"));
  return *found;
}

void PushConstants::store(const PushMember& member, uint32_t bits) {
  std::memcpy(bytes_.data() + member.offset, &bits, sizeof bits);
  set_[static_cast<size_t>(&member - pipeline_.interface().push_members.data())] = true;
}

PushConstants& PushConstants::set_integer(std::string_view member, int64_t value, bool representable) {
  const PushMember& found = find(member, false);
  const int64_t low = found.is_signed ? INT32_MIN : 0, high = found.is_signed ? INT32_MAX : int64_t{UINT32_MAX};
  if (!representable || value < low || value > high)
    throw ShaderError("shader " + std::string(pipeline_.name()) + ": push constant " + std::string(member) + " = " +
                      (representable ? std::to_string(value) : std::string("a value past 2^63")) + " is outside " +
                      (found.is_signed ? "int32" : "uint32"));
  store(found, static_cast<uint32_t>(value));
  return *this;
}

PushConstants& PushConstants::set(std::string_view member, float value) {
  store(find(member, true), std::bit_cast<uint32_t>(value));
  return *this;
}

std::span<const std::byte> PushConstants::bytes() const {
  for (size_t i = 0; i < set_.size(); ++i)
    if (!set_[i])
      throw ShaderError("shader " + std::string(pipeline_.name()) + ": push constant " +
                        pipeline_.interface().push_members[i].name + " was not set");
  return bytes_;
}

}  // namespace vkservo::runtime
