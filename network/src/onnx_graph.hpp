#pragma once
// An index over an ONNX graph for the importer: initialisers and Constant outputs by
// name, the nodes that consume each tensor, typed attribute access, and which nodes
// have been mapped. Every error names the model file and the node.
#include <onnx/onnx_pb.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace vkservo::network::onnx_import {

class GraphIndex {
 public:
  // Mutable so that take_floats() can free a weight's payload once it is copied out.
  GraphIndex(onnx::GraphProto& graph, std::string source);

  const onnx::GraphProto& graph() const { return graph_; }
  const std::string& source() const { return source_; }
  const onnx::NodeProto& node(size_t i) const { return graph_.node(static_cast<int>(i)); }
  size_t node_count() const { return static_cast<size_t>(graph_.node_size()); }

  // Nodes that read `tensor`, in graph order.
  const std::vector<size_t>& consumers(const std::string& tensor) const;
  // The node that writes `tensor`, if a node does.
  std::optional<size_t> producer(const std::string& tensor) const;
  bool is_initializer(const std::string& tensor) const { return initializers_.count(tensor) > 0; }
  // An initialiser or a Constant node's value, if `tensor` is one.
  const onnx::TensorProto* constant(const std::string& tensor) const;
  // Its values as floats: float32 only; the element count must match the shape.
  std::vector<float> floats(const std::string& tensor, const onnx::NodeProto& user) const;
  // The same, and the initialiser's payload freed as it is copied when `user` is its only
  // reader, so that a large weight (fc6: 113 MB in the full paper model) is never held in
  // the parsed model and in the network at once. Nothing reads a freed one again: its only
  // reader has.
  std::vector<float> take_floats(const std::string& tensor, const onnx::NodeProto& user);
  std::vector<int64_t> dims(const std::string& tensor, const onnx::NodeProto& user) const;
  std::vector<int64_t> ints(const std::string& tensor, const onnx::NodeProto& user) const;
  // A one-element float constant.
  std::optional<float> scalar(const std::string& tensor) const;

  // `value` of an attribute or a dimension as uint32, or an error naming the node, `what`
  // and the value when it lies outside [minimum, 2^32 - 1] (never silently truncated).
  uint32_t to_u32(const onnx::NodeProto& node, int64_t value, const std::string& what, int64_t minimum) const;
  // A per-axis attribute (strides, dilations: 2 values; pads: 4) checked for its length and
  // range; `fallback` for every axis when it is absent.
  std::vector<uint32_t> axis_attribute(const onnx::NodeProto& node, const std::string& name, size_t count,
                                       uint32_t fallback, int64_t minimum) const;

  void mark_used(size_t node) { used_.insert(node); }
  bool used(size_t node) const { return used_.count(node) > 0; }

  // "node 'name' (Op)" for messages.
  std::string describe(const onnx::NodeProto& node) const;
  [[noreturn]] void fail(const onnx::NodeProto& node, const std::string& what) const;
  [[noreturn]] void fail(const std::string& what) const;

 private:
  // The element count of a constant; an error naming it for a negative dimension or a
  // count past 2^34 (checked before anything is allocated from it).
  int64_t element_count(const onnx::TensorProto& tensor, const onnx::NodeProto* user) const;

  const onnx::GraphProto& graph_;
  std::string source_;
  std::map<std::string, onnx::TensorProto*> initializers_;
  std::map<std::string, const onnx::TensorProto*> constants_;
  std::map<std::string, std::vector<size_t>> consumers_;
  std::map<std::string, size_t> producers_;
  std::set<size_t> used_;
};

// Typed attribute access with ONNX's defaults.
const onnx::AttributeProto* attribute(const onnx::NodeProto& node, const std::string& name);
int64_t int_attribute(const onnx::NodeProto& node, const std::string& name, int64_t fallback);
float float_attribute(const onnx::NodeProto& node, const std::string& name, float fallback);
std::string string_attribute(const onnx::NodeProto& node, const std::string& name, const std::string& fallback);
std::vector<int64_t> ints_attribute(const onnx::NodeProto& node, const std::string& name);

}  // namespace vkservo::network::onnx_import
