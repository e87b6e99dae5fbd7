#pragma once
#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/layer.hpp"
#include "vkservo/network/op_case.hpp"

namespace vkservo::network {

// Local response normalisation across channels (ONNX LRN, Caffe ACROSS_CHANNELS).
class LrnLayer : public Layer {
 public:
  LrnLayer(runtime::Context& context, std::string name, const LrnParams& params,
           WindowKernel kernel = WindowKernel::automatic, const Shape4& largest_input = {0, 0, 0, 0},
           Precision precision = Precision::fp32);
  std::string kind() const override { return op_kind(OpParams{params_}); }  // op_case.hpp: one name per op
  const LrnParams& params() const { return params_; }
  std::string variant() const override { return std::string(network::name(kernel_)); }

  Shape4 output_shape(const Shape4& input) const override;
  uint32_t descriptor_buffers() const override { return 2; }
  void record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
              const TensorView& output, const runtime::BufferSlice& workspace) const override;
  double flops(const Shape4& input) const override;

 private:
  LrnParams params_;
  WindowKernel kernel_;
};

}  // namespace vkservo::network
