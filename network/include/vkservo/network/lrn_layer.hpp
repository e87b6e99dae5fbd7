#pragma once
#include "vkservo/network/layer.hpp"
#include "vkservo/network/op_params.hpp"

namespace vkservo::runtime {
class ComputePipeline;
}

namespace vkservo::network {

// Local response normalisation across channels (ONNX LRN, Caffe ACROSS_CHANNELS).
class LrnLayer : public Layer {
 public:
  LrnLayer(runtime::Context& context, std::string name, const LrnParams& params);
  std::string kind() const override { return "LRN"; }
  const LrnParams& params() const { return params_; }

  Shape4 reshape(const Shape4& input) override;
  uint32_t descriptor_buffers() const override { return 2; }
  void bind(runtime::DescriptorArena& arena, const TensorView& input, const TensorView& output) override;
  void record(runtime::Sequence& sequence) const override;
  double flops() const override;

 private:
  LrnParams params_;
  Shape4 shape_{};
  const runtime::ComputePipeline* pipeline_ = nullptr;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  runtime::BufferSlice input_slice_, output_slice_;
};

}  // namespace vkservo::network
