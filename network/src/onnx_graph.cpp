#include "onnx_graph.hpp"

#include <cstring>
#include <span>

#include "vkservo/core/error.hpp"
#include "vkservo/core/page_release.hpp"

namespace vkservo::network::onnx_import {
namespace {

const std::vector<size_t> kNone;
constexpr int64_t kMaxElements = int64_t{1} << 34;  // 64 GiB of float32: past any device

std::string dims_text(const onnx::TensorProto& t) {
  std::string text = "[";
  for (int i = 0; i < t.dims_size(); ++i) text += (i ? ", " : "") + std::to_string(t.dims(i));
  return text + "]";
}

}  // namespace

int64_t GraphIndex::element_count(const onnx::TensorProto& t, const onnx::NodeProto* user) const {
  int64_t count = 1;
  for (int64_t d : t.dims()) {
    const std::string why = d < 0                               ? "has a negative dimension"
                            : d > 0 && count > kMaxElements / d ? "has more than 2^34 elements"
                                                                : "";
    if (!why.empty()) {
      const std::string what = "tensor '" + t.name() + "' of shape " + dims_text(t) + " " + why;
      if (user) fail(*user, what);
      fail(what);
    }
    count *= d;
  }
  return count;
}

GraphIndex::GraphIndex(onnx::GraphProto& graph, std::string source) : graph_(graph), source_(std::move(source)) {
  for (auto& t : *graph.mutable_initializer()) initializers_[t.name()] = &t;
  for (size_t i = 0; i < node_count(); ++i) {
    const onnx::NodeProto& n = node(i);
    for (const std::string& input : n.input()) {
      if (input.empty()) continue;
      auto& users = consumers_[input];
      if (users.empty() || users.back() != i) users.push_back(i);  // Mul(x, x) reads x once
    }
    for (const std::string& output : n.output()) producers_[output] = i;
    if (n.op_type() == "Constant" && n.output_size() == 1)
      if (const auto* value = attribute(n, "value"); value && value->has_t()) constants_[n.output(0)] = &value->t();
  }
}

const std::vector<size_t>& GraphIndex::consumers(const std::string& tensor) const {
  const auto it = consumers_.find(tensor);
  return it == consumers_.end() ? kNone : it->second;
}

std::optional<size_t> GraphIndex::producer(const std::string& tensor) const {
  const auto it = producers_.find(tensor);
  if (it == producers_.end()) return std::nullopt;
  return it->second;
}

const onnx::TensorProto* GraphIndex::constant(const std::string& tensor) const {
  if (auto it = initializers_.find(tensor); it != initializers_.end()) return it->second;
  if (auto it = constants_.find(tensor); it != constants_.end()) return it->second;
  return nullptr;
}

std::vector<float> GraphIndex::floats(const std::string& tensor, const onnx::NodeProto& user) const {
  const onnx::TensorProto* t = constant(tensor);
  if (!t) fail(user, "input '" + tensor + "' must be an initializer (a constant weight)");
  if (t->data_location() == onnx::TensorProto::EXTERNAL)
    fail(user, "weight '" + tensor + "' is stored as external data; export the model with its weights inside the file");
  if (t->data_type() != onnx::TensorProto::FLOAT)
    fail(user, "weight '" + tensor + "' has ONNX data type " + std::to_string(t->data_type()) +
                   "; vkservo reads float32 weights");
  const int64_t count = element_count(*t, &user);
  std::vector<float> values;
  if (t->has_raw_data()) {
    const std::string& raw = t->raw_data();
    if (raw.size() != static_cast<size_t>(count) * sizeof(float))
      fail(user, "weight '" + tensor + "' holds " + std::to_string(raw.size()) + " bytes but its shape needs " +
                     std::to_string(count * 4) + " (truncated file?)");
    values.resize(static_cast<size_t>(count));
    // ONNX raw data is little-endian, as is every Vulkan host. (No memcpy from an empty one.)
    if (!raw.empty()) std::memcpy(values.data(), raw.data(), raw.size());
  } else {
    if (t->float_data_size() != count)
      fail(user, "weight '" + tensor + "' holds " + std::to_string(t->float_data_size()) +
                     " values but its shape needs " + std::to_string(count));
    values.assign(t->float_data().begin(), t->float_data().end());
  }
  return values;
}

std::vector<float> GraphIndex::take_floats(const std::string& tensor, const onnx::NodeProto& user) {
  const auto it = initializers_.find(tensor);
  const std::vector<size_t>& readers = consumers(tensor);
  if (it == initializers_.end() || readers.size() != 1 || &node(readers[0]) != &user || !it->second->has_raw_data() ||
      it->second->data_type() != onnx::TensorProto::FLOAT || it->second->data_location() == onnx::TensorProto::EXTERNAL)
    return floats(tensor, user);
  std::string& raw = *it->second->mutable_raw_data();
  const int64_t count = element_count(*it->second, &user);
  if (raw.size() != static_cast<size_t>(count) * sizeof(float)) return floats(tensor, user);  // its error
  // Copied in pieces, each piece's pages given back once copied (never two copies resident).
  std::vector<float> values;
  values.reserve(static_cast<size_t>(count));
  copy_releasing(std::as_bytes(std::span(raw)), [&](size_t, std::span<const std::byte> piece) {
    const size_t done = values.size();
    values.resize(done + piece.size() / sizeof(float));
    std::memcpy(values.data() + done, piece.data(), piece.size());
  });
  std::string().swap(raw);  // swap, as clear() would keep the capacity
  return values;
}

std::vector<int64_t> GraphIndex::dims(const std::string& tensor, const onnx::NodeProto& user) const {
  const onnx::TensorProto* t = constant(tensor);
  if (!t) fail(user, "input '" + tensor + "' must be an initializer");
  element_count(*t, &user);
  for (int64_t d : t->dims())
    if (d == 0) fail(user, "weight '" + tensor + "' of shape " + dims_text(*t) + " is empty");
  return {t->dims().begin(), t->dims().end()};
}

std::vector<int64_t> GraphIndex::ints(const std::string& tensor, const onnx::NodeProto& user) const {
  const onnx::TensorProto* t = constant(tensor);
  if (!t || t->data_type() != onnx::TensorProto::INT64) fail(user, "input '" + tensor + "' must be an int64 constant");
  const int64_t count = element_count(*t, &user);
  std::vector<int64_t> values;
  if (t->has_raw_data()) {
    if (t->raw_data().size() != static_cast<size_t>(count) * sizeof(int64_t))
      fail(user, "constant '" + tensor + "' is truncated");
    values.resize(static_cast<size_t>(count));
    if (count > 0) std::memcpy(values.data(), t->raw_data().data(), t->raw_data().size());
  } else {
    values.assign(t->int64_data().begin(), t->int64_data().end());
  }
  return values;
}

std::optional<float> GraphIndex::scalar(const std::string& tensor) const {
  const onnx::TensorProto* t = constant(tensor);
  if (!t || t->data_type() != onnx::TensorProto::FLOAT || t->dims_size() > 4) return std::nullopt;
  for (int64_t d : t->dims())
    if (d != 1) return std::nullopt;
  if (t->has_raw_data() && t->raw_data().size() == sizeof(float)) {
    float v;
    std::memcpy(&v, t->raw_data().data(), sizeof v);
    return v;
  }
  if (t->float_data_size() == 1) return t->float_data(0);
  return std::nullopt;
}

uint32_t GraphIndex::to_u32(const onnx::NodeProto& node, int64_t value, const std::string& what,
                            int64_t minimum) const {
  if (value < minimum || value > int64_t{UINT32_MAX})
    fail(node, what + " = " + std::to_string(value) + " is outside [" + std::to_string(minimum) + ", " +
                   std::to_string(UINT32_MAX) + "]");
  return static_cast<uint32_t>(value);
}

std::vector<uint32_t> GraphIndex::axis_attribute(const onnx::NodeProto& node, const std::string& name, size_t count,
                                                 uint32_t fallback, int64_t minimum) const {
  const std::vector<int64_t> values = ints_attribute(node, name);
  if (values.empty()) return std::vector<uint32_t>(count, fallback);
  if (values.size() != count)
    fail(node, "attribute '" + name + "' has " + std::to_string(values.size()) + " values; a 2-D op takes " +
                   std::to_string(count));
  std::vector<uint32_t> out;
  for (size_t i = 0; i < count; ++i)
    out.push_back(to_u32(node, values[i], name + "[" + std::to_string(i) + "]", minimum));
  return out;
}

std::string GraphIndex::describe(const onnx::NodeProto& n) const {
  return "node '" + (n.name().empty() ? (n.output_size() ? n.output(0) : std::string("?")) : n.name()) + "' (" +
         n.op_type() + ")";
}

void GraphIndex::fail(const onnx::NodeProto& n, const std::string& what) const {
  throw ModelError(source_ + ": " + describe(n) + ": " + what);
}

void GraphIndex::fail(const std::string& what) const { throw ModelError(source_ + ": " + what); }

const onnx::AttributeProto* attribute(const onnx::NodeProto& node, const std::string& name) {
  for (const auto& a : node.attribute())
    if (a.name() == name) return &a;
  return nullptr;
}

int64_t int_attribute(const onnx::NodeProto& node, const std::string& name, int64_t fallback) {
  const auto* a = attribute(node, name);
  return a ? a->i() : fallback;
}

float float_attribute(const onnx::NodeProto& node, const std::string& name, float fallback) {
  const auto* a = attribute(node, name);
  return a ? a->f() : fallback;
}

std::string string_attribute(const onnx::NodeProto& node, const std::string& name, const std::string& fallback) {
  const auto* a = attribute(node, name);
  return a ? a->s() : fallback;
}

std::vector<int64_t> ints_attribute(const onnx::NodeProto& node, const std::string& name) {
  const auto* a = attribute(node, name);
  if (!a) return {};
  return {a->ints().begin(), a->ints().end()};
}

}  // namespace vkservo::network::onnx_import
