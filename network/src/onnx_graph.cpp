#include "onnx_graph.hpp"

#include <cstring>

#include "vkservo/core/error.hpp"

namespace vkservo::network::onnx_import {
namespace {

const std::vector<size_t> kNone;

int64_t element_count(const onnx::TensorProto& t) {
  int64_t count = 1;
  for (int64_t d : t.dims()) count *= d;
  return count;
}

}  // namespace

GraphIndex::GraphIndex(const onnx::GraphProto& graph, std::string source) : graph_(graph), source_(std::move(source)) {
  for (const auto& t : graph_.initializer()) initializers_[t.name()] = &t;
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
  const int64_t count = element_count(*t);
  std::vector<float> values;
  if (t->has_raw_data()) {
    const std::string& raw = t->raw_data();
    if (raw.size() != static_cast<size_t>(count) * sizeof(float))
      fail(user, "weight '" + tensor + "' holds " + std::to_string(raw.size()) + " bytes but its shape needs " +
                     std::to_string(count * 4) + " (truncated file?)");
    values.resize(static_cast<size_t>(count));
    std::memcpy(values.data(), raw.data(), raw.size());  // ONNX raw data is little-endian, as is every Vulkan host
  } else {
    if (t->float_data_size() != count)
      fail(user, "weight '" + tensor + "' holds " + std::to_string(t->float_data_size()) +
                     " values but its shape needs " + std::to_string(count));
    values.assign(t->float_data().begin(), t->float_data().end());
  }
  return values;
}

std::vector<int64_t> GraphIndex::dims(const std::string& tensor, const onnx::NodeProto& user) const {
  const onnx::TensorProto* t = constant(tensor);
  if (!t) fail(user, "input '" + tensor + "' must be an initializer");
  return {t->dims().begin(), t->dims().end()};
}

std::vector<int64_t> GraphIndex::ints(const std::string& tensor, const onnx::NodeProto& user) const {
  const onnx::TensorProto* t = constant(tensor);
  if (!t || t->data_type() != onnx::TensorProto::INT64) fail(user, "input '" + tensor + "' must be an int64 constant");
  const int64_t count = element_count(*t);
  std::vector<int64_t> values;
  if (t->has_raw_data()) {
    if (t->raw_data().size() != static_cast<size_t>(count) * sizeof(int64_t)) fail(user, "constant '" + tensor + "' is truncated");
    values.resize(static_cast<size_t>(count));
    std::memcpy(values.data(), t->raw_data().data(), t->raw_data().size());
  } else {
    values.assign(t->int64_data().begin(), t->int64_data().end());
  }
  return values;
}

std::optional<float> GraphIndex::scalar(const std::string& tensor) const {
  const onnx::TensorProto* t = constant(tensor);
  if (!t || t->data_type() != onnx::TensorProto::FLOAT || element_count(*t) != 1) return std::nullopt;
  if (t->has_raw_data() && t->raw_data().size() == sizeof(float)) {
    float v;
    std::memcpy(&v, t->raw_data().data(), sizeof v);
    return v;
  }
  if (t->float_data_size() == 1) return t->float_data(0);
  return std::nullopt;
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
