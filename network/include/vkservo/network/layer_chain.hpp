#pragma once
// Layers applied one after another to one input, each output in its own device buffer:
// the simplest program, used by the op tests, the benchmarks and `vkservo smoke`.
// Add the layers (create), then build() computes the shapes, uploads the weights,
// allocates the activations and records once; run() replays the recording.
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/layer.hpp"
#include "vkservo/network/network_desc.hpp"
#include "vkservo/network/weight_arena.hpp"
#include "vkservo/runtime/buffer.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/sequence.hpp"

namespace vkservo::network {

class LayerChain {
 public:
  LayerChain(runtime::Context& context, Shape4 input, bool timestamps = false,
             KernelPolicy policy = KernelPolicy::from_environment());

  // Layers that hold weights take the chain's arena as their second argument.
  template <class L, class... Args>
  L& add(Args&&... args) {
    if (sequence_) throw_built();
    std::unique_ptr<L> layer;
    if constexpr (std::is_constructible_v<L, runtime::Context&, WeightArena&, Args...>)
      layer = std::make_unique<L>(context_, weights_, std::forward<Args>(args)...);
    else layer = std::make_unique<L>(context_, std::forward<Args>(args)...);
    L& result = *layer;
    layers_.push_back(std::move(layer));
    return result;
  }

  // A layer from its description (weights move into the chain's arena).
  Layer& add(LayerDesc desc);

  void build();
  // Uploads `input` (input_shape().elements() values), runs and returns the output.
  std::vector<float> run(std::span<const float> input);

  const Shape4& input_shape() const { return input_shape_; }
  Shape4 output_shape() const;
  const std::vector<std::unique_ptr<Layer>>& layers() const { return layers_; }
  const WeightArena& weights() const { return weights_; }
  const runtime::Sequence& sequence() const;

 private:
  [[noreturn]] static void throw_built();

  runtime::Context& context_;
  Shape4 input_shape_;
  bool timestamps_;
  KernelPolicy policy_;
  WeightArena weights_;
  std::vector<std::unique_ptr<Layer>> layers_;
  std::vector<Shape4> shapes_;  // shapes_[i] is the input of layer i; back() the output
  std::vector<runtime::Buffer> activations_;
  std::unique_ptr<runtime::Buffer> workspace_;
  std::unique_ptr<runtime::DescriptorArena> descriptors_;
  std::unique_ptr<runtime::Sequence> sequence_;
};

}  // namespace vkservo::network
