#pragma once
#include "vkservo/network/layer.hpp"
#include "vkservo/network/op_params.hpp"

namespace vkservo::runtime {
class ComputePipeline;
}

namespace vkservo::network {

// Max pooling; floor or ceil output size; padding as ONNX/PyTorch (at most half the
// kernel, and padded positions never win).
class MaxPool2dLayer : public Layer {
 public:
  MaxPool2dLayer(runtime::Context& context, std::string name, const MaxPool2dParams& params);
  std::string kind() const override { return "MaxPool2d"; }
  const MaxPool2dParams& params() const { return params_; }

  Shape4 reshape(const Shape4& input) override;
  uint32_t descriptor_buffers() const override { return 2; }
  void bind(runtime::DescriptorArena& arena, const TensorView& input, const TensorView& output) override;
  void record(runtime::Sequence& sequence) const override;
  double flops() const override;

 private:
  MaxPool2dParams params_;
  Shape4 input_{}, output_{};
  const runtime::ComputePipeline* pipeline_ = nullptr;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  runtime::BufferSlice input_slice_, output_slice_;
};

}  // namespace vkservo::network
