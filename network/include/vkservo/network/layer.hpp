#pragma once
// A layer's lifecycle (after XNNPACK's create/reshape/setup/run):
//   create  - the constructor checks parameters and adds its weights to the arena;
//   reshape - output_shape(): the output for an input shape, or an error naming the
//             layer, the shape and what was expected;
//   record  - binds the given tensors (descriptor sets from the program's arena) and
//             records its dispatches into a Sequence; barriers are the Sequence's job.
//             A layer of several passes (Winograd) also gets a workspace for what its
//             passes hand each other, sized by workspace_bytes() and planned by the
//             program like an activation that lives for that one layer.
// A layer keeps no per-shape state, so one layer (one copy of its weights) can be
// recorded into several sequences: the Siamese arms at batch 2 and at batch 1.
#include <cstdint>
#include <string>

#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/shape.hpp"

namespace vkservo::runtime {
class Context;
class DescriptorArena;
class Sequence;
}  // namespace vkservo::runtime

namespace vkservo::network {

class Layer {
 public:
  // `precision`: how its weights and the activations it reads and writes are held.
  Layer(runtime::Context& context, std::string name, Precision precision = Precision::fp32)
      : context_(context), name_(std::move(name)), precision_(precision) {}
  virtual ~Layer() = default;
  Layer(const Layer&) = delete;
  Layer& operator=(const Layer&) = delete;

  const std::string& name() const { return name_; }
  virtual std::string kind() const = 0;
  // The kernel variant it runs, for layers that have several ("texel", "portable", ...).
  virtual std::string variant() const { return {}; }
  Precision precision() const { return precision_; }

  virtual Shape4 output_shape(const Shape4& input) const = 0;
  // What one record() takes from the descriptor arena.
  virtual uint32_t descriptor_sets() const { return 1; }
  virtual uint32_t descriptor_buffers() const = 0;
  // Scratch device memory record() needs for an input shape (0: none).
  virtual uint64_t workspace_bytes(const Shape4& /*input*/) const { return 0; }
  virtual void record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
                      const TensorView& output, const runtime::BufferSlice& workspace) const = 0;

  // Useful arithmetic for an input shape (2 per multiply-add), for benchmarks.
  virtual double flops(const Shape4& input) const = 0;
  virtual uint64_t weight_bytes() const { return 0; }

 protected:
  // Throws InputError "layer <name> (<kind>): <what>".
  [[noreturn]] void fail(const std::string& what) const;
  // Checks the tensors against output_shape(), their element size against the precision
  // and their slices against their sizes; returns the slices trimmed to the tensors.
  std::pair<runtime::BufferSlice, runtime::BufferSlice> check_tensors(const TensorView& input,
                                                                      const TensorView& output) const;
  // The first workspace_bytes(input) of `workspace`, or an error naming the layer when it is short.
  runtime::BufferSlice check_workspace(const runtime::BufferSlice& workspace, const Shape4& input) const;

  // InputError naming the layer where the device cannot hold activations at its precision.
  void check_activation_support() const;
  bool fp16_activations() const { return precision_ == Precision::fp16; }

  runtime::Context& context_;
  std::string name_;
  Precision precision_;
};

}  // namespace vkservo::network
