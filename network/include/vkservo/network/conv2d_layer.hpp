#pragma once
#include <vector>

#include "vkservo/network/layer.hpp"
#include "vkservo/network/op_params.hpp"
#include "vkservo/network/weight_arena.hpp"
#include "vkservo/network/window_size.hpp"

namespace vkservo::network {

// 2-D convolution (grouped, strided, padded, dilated) with bias and optional fused ReLU.
// weights: [out_channels][in_channels / groups][kernel_h][kernel_w]; bias: [out_channels]
// or empty for none.
class Conv2dLayer : public Layer {
 public:
  Conv2dLayer(runtime::Context& context, WeightArena& weights, std::string name, const Conv2dParams& params,
              std::vector<float> weight, std::vector<float> bias);
  std::string kind() const override { return "Conv2d"; }
  const Conv2dParams& params() const { return params_; }

  Shape4 output_shape(const Shape4& input) const override;
  uint32_t descriptor_buffers() const override { return 4; }
  void record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
              const TensorView& output) const override;
  double flops(const Shape4& input) const override;
  uint64_t weight_bytes() const override { return weight_count_ * sizeof(float) + params_.out_channels * sizeof(float); }

 private:
  WeightArena& weights_;
  Conv2dParams params_;
  uint64_t weight_count_;
  WeightArena::Handle weight_, bias_;
};

}  // namespace vkservo::network
