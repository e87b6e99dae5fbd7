#include "vkservo/runtime/shader_interface.hpp"

#include <algorithm>
#include <map>

#include "vkservo/core/error.hpp"

namespace vkservo::runtime {
namespace {

// The SPIR-V opcodes, decorations and storage classes read here (SPIR-V spec, 3.x).
enum Op : uint32_t {
  kOpName = 5,
  kOpMemberName = 6,
  kOpTypeInt = 21,
  kOpTypeFloat = 22,
  kOpTypeVector = 23,
  kOpTypeImage = 25,
  kOpTypeSampledImage = 27,
  kOpTypeArray = 28,
  kOpTypeRuntimeArray = 29,
  kOpTypeStruct = 30,
  kOpTypePointer = 32,
  kOpConstant = 43,
  kOpSpecConstantTrue = 48,
  kOpSpecConstantFalse = 49,
  kOpSpecConstant = 50,
  kOpVariable = 59,
  kOpDecorate = 71,
  kOpMemberDecorate = 72,
};
enum Decoration : uint32_t {
  kSpecId = 1,
  kBlock = 2,
  kBufferBlock = 3,
  kArrayStride = 6,
  kBinding = 33,
  kSet = 34,
  kOffset = 35
};
enum StorageClass : uint32_t { kUniformConstant = 0, kUniform = 2, kPushConstant = 9, kStorageBuffer = 12 };
constexpr uint32_t kMagic = 0x07230203, kDimBuffer = 5;

struct Type {
  uint32_t op = 0;
  std::vector<uint32_t> operands;  // the instruction's words after the result id
};

class Reader {
 public:
  Reader(std::span<const uint32_t> words, std::string_view shader) : words_(words), shader_(shader) {}

  ShaderInterface read() {
    if (words_.size() < 5 || words_[0] != kMagic) fail("not SPIR-V (no magic number)");
    for (size_t at = 5; at < words_.size();) {
      const uint32_t count = words_[at] >> 16, op = words_[at] & 0xFFFF;
      if (count == 0 || at + count > words_.size()) fail("instruction at word " + std::to_string(at) + " is cut short");
      take(op, words_.subspan(at + 1, count - 1));
      at += count;
    }
    return collect();
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw ShaderError("shader " + shader_ + ": " + what); }

  static std::string literal(std::span<const uint32_t> words) {
    std::string text;
    for (uint32_t word : words)
      for (int byte = 0; byte < 4; ++byte) {
        const char c = static_cast<char>((word >> (8 * byte)) & 0xFF);
        if (c == '\0') return text;
        text += c;
      }
    return text;
  }

  void need(std::span<const uint32_t> operands, size_t count, const char* what) const {
    if (operands.size() < count) fail(std::string(what) + " with too few operands");
  }

  void take(uint32_t op, std::span<const uint32_t> operands) {
    switch (op) {
      case kOpName:
        need(operands, 1, "OpName");
        names_[operands[0]] = literal(operands.subspan(1));
        break;
      case kOpMemberName:
        need(operands, 2, "OpMemberName");
        member_names_[{operands[0], operands[1]}] = literal(operands.subspan(2));
        break;
      case kOpDecorate:
        need(operands, 2, "OpDecorate");
        decorations_[{operands[0], operands[1]}] = operands.size() > 2 ? operands[2] : 0;
        break;
      case kOpMemberDecorate:
        need(operands, 3, "OpMemberDecorate");
        if (operands[2] == kOffset) {
          need(operands, 4, "OpMemberDecorate Offset");
          member_offsets_[{operands[0], operands[1]}] = operands[3];
        }
        break;
      case kOpTypeInt:
      case kOpTypeFloat:
      case kOpTypeVector:
      case kOpTypeImage:
      case kOpTypeSampledImage:
      case kOpTypeArray:
      case kOpTypeRuntimeArray:
      case kOpTypeStruct:
      case kOpTypePointer:
        need(operands, 1, "a type");
        types_[operands[0]] = {op, {operands.begin() + 1, operands.end()}};
        break;
      case kOpConstant:
        need(operands, 3, "OpConstant");
        constants_[operands[1]] = operands[2];
        break;
      case kOpSpecConstantTrue:
      case kOpSpecConstantFalse:
      case kOpSpecConstant:
        need(operands, 2, "a specialisation constant");
        spec_constants_.push_back(operands[1]);
        break;
      case kOpVariable:
        need(operands, 3, "OpVariable");
        variables_.push_back({operands[1], operands[0], operands[2]});
        break;
      default: break;
    }
  }

  const Type& type(uint32_t id) const {
    const auto found = types_.find(id);
    if (found == types_.end()) fail("id " + std::to_string(id) + " is used as a type but not declared as one");
    return found->second;
  }

  std::optional<uint32_t> decoration(uint32_t id, uint32_t kind) const {
    const auto found = decorations_.find({id, kind});
    return found == decorations_.end() ? std::nullopt : std::optional<uint32_t>(found->second);
  }

  std::string name_of(uint32_t id) const {
    const auto found = names_.find(id);
    return found == names_.end() ? "" : found->second;
  }

  // The bytes a push-constant member of this type takes (std430-like: scalars, vectors,
  // arrays with their stride, nested structs).
  uint32_t bytes_of(uint32_t id, int depth = 0) const {
    if (depth > 16) fail("types nested over 16 deep");
    const Type& t = type(id);
    switch (t.op) {
      case kOpTypeInt:
      case kOpTypeFloat: need(t.operands, 1, "a scalar type"); return t.operands[0] / 8;
      case kOpTypeVector:
        need(t.operands, 2, "OpTypeVector");
        return bytes_of(t.operands[0], depth + 1) * t.operands[1];
      case kOpTypeArray: {
        need(t.operands, 2, "OpTypeArray");
        const auto length = constants_.find(t.operands[1]);
        if (length == constants_.end()) fail("an array whose length is not a constant");
        const uint32_t stride = decoration(id, kArrayStride).value_or(bytes_of(t.operands[0], depth + 1));
        return stride * length->second;
      }
      case kOpTypeStruct: {
        uint32_t end = 0;
        for (uint32_t m = 0; m < t.operands.size(); ++m) {
          const auto offset = member_offsets_.find({id, m});
          end = std::max(end,
                         (offset == member_offsets_.end() ? 0 : offset->second) + bytes_of(t.operands[m], depth + 1));
        }
        return end;
      }
      default: fail("push constant of a type vkservo cannot size (opcode " + std::to_string(t.op) + ")");
    }
  }

  // The descriptor kind of a variable in set/binding, from its storage class and type.
  VkDescriptorType descriptor_type(uint32_t storage, uint32_t pointee, const std::string& name) const {
    const Type& t = type(pointee);
    if (storage == kStorageBuffer || (storage == kUniform && decoration(pointee, kBufferBlock)))
      return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    if (storage == kUniformConstant) {
      const Type& image = t.op == kOpTypeSampledImage ? type(t.operands.at(0)) : t;
      if (image.op == kOpTypeImage && image.operands.size() >= 6 && image.operands[1] == kDimBuffer)
        return image.operands[5] == 2 ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                      : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    }
    fail("binding " + name + " is a kind of descriptor vkservo does not bind (only storage buffers and texel buffers)");
  }

  ShaderInterface collect() const {
    ShaderInterface interface;
    for (const Variable& variable : variables_) {
      if (variable.storage != kUniformConstant && variable.storage != kUniform && variable.storage != kStorageBuffer &&
          variable.storage != kPushConstant)
        continue;  // inputs (built-ins), workgroup and private memory
      const Type& pointer = type(variable.type);
      if (pointer.op != kOpTypePointer || pointer.operands.size() < 2) fail("a variable whose type is not a pointer");
      const uint32_t pointee = pointer.operands[1];
      if (variable.storage == kPushConstant) {
        const Type& block = type(pointee);
        if (block.op != kOpTypeStruct) fail("a push-constant block that is not a struct");
        for (uint32_t m = 0; m < block.operands.size(); ++m) {
          const auto offset = member_offsets_.find({pointee, m});
          const auto name = member_names_.find({pointee, m});
          const Type& member = type(block.operands[m]);
          interface.push_members.push_back(
              {name == member_names_.end() ? "" : name->second, offset == member_offsets_.end() ? 0 : offset->second,
               bytes_of(block.operands[m]), member.op == kOpTypeFloat,
               member.op == kOpTypeInt && member.operands.size() > 1 && member.operands[1] == 1});
        }
        interface.push_constant_bytes = bytes_of(pointee);
        continue;
      }
      const std::string name = name_of(pointee).empty() ? name_of(variable.id) : name_of(pointee);
      const auto binding = decoration(variable.id, kBinding);
      if (!binding) fail("resource " + name + " has no binding");
      interface.bindings.push_back({decoration(variable.id, kSet).value_or(0), *binding,
                                    descriptor_type(variable.storage, pointee, name), name});
    }
    for (uint32_t id : spec_constants_)
      if (const auto spec_id = decoration(id, kSpecId)) interface.constants.push_back({*spec_id, name_of(id)});
    // The local size: a composite (gl_WorkGroupSize) of spec constants 0-2, named by id.
    for (auto& constant : interface.constants)
      if (constant.name.empty() && constant.id < 3) constant.name = std::string("local_size_") + "xyz"[constant.id];
    std::sort(interface.bindings.begin(), interface.bindings.end(),
              [](const auto& a, const auto& b) { return std::pair(a.set, a.binding) < std::pair(b.set, b.binding); });
    std::sort(interface.push_members.begin(), interface.push_members.end(),
              [](const auto& a, const auto& b) { return a.offset < b.offset; });
    std::sort(interface.constants.begin(), interface.constants.end(),
              [](const auto& a, const auto& b) { return a.id < b.id; });
    return interface;
  }

  struct Variable {
    uint32_t id, type, storage;
  };
  std::span<const uint32_t> words_;
  std::string shader_;
  std::map<uint32_t, std::string> names_;
  std::map<std::pair<uint32_t, uint32_t>, std::string> member_names_;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> decorations_, member_offsets_;
  std::map<uint32_t, Type> types_;
  std::map<uint32_t, uint32_t> constants_;
  std::vector<uint32_t> spec_constants_;
  std::vector<Variable> variables_;
};

}  // namespace

const ShaderBinding* ShaderInterface::binding(uint32_t set, uint32_t number) const {
  for (const ShaderBinding& b : bindings)
    if (b.set == set && b.binding == number) return &b;
  return nullptr;
}

const PushMember* ShaderInterface::push_member(std::string_view name) const {
  for (const PushMember& m : push_members)
    if (m.name == name) return &m;
  return nullptr;
}

ShaderInterface reflect_shader(std::span<const uint32_t> words, std::string_view shader) {
  return Reader(words, shader).read();
}

}  // namespace vkservo::runtime
