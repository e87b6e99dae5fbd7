#pragma once
// A layer's lifecycle (after XNNPACK's create/reshape/setup/run):
//   create  - the constructor checks parameters and adds its weights to the arena;
//   reshape - from the input shape: the output shape, the pipeline (spec constants);
//   bind    - descriptor sets for the given input and output tensors;
//   record  - its dispatches into a Sequence (barriers are the Sequence's job).
// Errors name the layer, the shape and what was expected.
#include <cstdint>
#include <string>

#include "vkservo/network/shape.hpp"

namespace vkservo::runtime {
class Context;
class DescriptorArena;
class Sequence;
}  // namespace vkservo::runtime

namespace vkservo::network {

class Layer {
 public:
  Layer(runtime::Context& context, std::string name) : context_(context), name_(std::move(name)) {}
  virtual ~Layer() = default;
  Layer(const Layer&) = delete;
  Layer& operator=(const Layer&) = delete;

  const std::string& name() const { return name_; }
  virtual std::string kind() const = 0;

  virtual Shape4 reshape(const Shape4& input) = 0;
  // What bind() will take from the descriptor arena.
  virtual uint32_t descriptor_sets() const { return 1; }
  virtual uint32_t descriptor_buffers() const = 0;
  virtual void bind(runtime::DescriptorArena& arena, const TensorView& input, const TensorView& output) = 0;
  virtual void record(runtime::Sequence& sequence) const = 0;

  // Useful arithmetic for the last reshape (2 per multiply-add), for benchmarks.
  virtual double flops() const = 0;
  virtual uint64_t weight_bytes() const { return 0; }

 protected:
  // Throws InputError "layer <name> (<kind>): <what>".
  [[noreturn]] void fail(const std::string& what) const;
  // Checks that a bound tensor is the shape reshape() saw and that its slice holds it.
  void check_bound(const TensorView& tensor, const Shape4& expected, const char* role) const;

  runtime::Context& context_;
  std::string name_;
};

}  // namespace vkservo::network
