#pragma once
#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/layer.hpp"
#include "vkservo/network/op_case.hpp"

namespace vkservo::network {

// Max pooling; floor or ceil output size; padding as ONNX/PyTorch (at most half the
// kernel, and padded positions never win).
class MaxPool2dLayer : public Layer {
 public:
  MaxPool2dLayer(runtime::Context& context, std::string name, const MaxPool2dParams& params,
                 WindowKernel kernel = WindowKernel::automatic, const Shape4& largest_input = {0, 0, 0, 0},
                 Precision precision = Precision::fp32);
  std::string kind() const override { return op_kind(OpParams{params_}); }  // op_case.hpp: one name per op
  const MaxPool2dParams& params() const { return params_; }
  std::string variant() const override { return std::string(network::name(kernel_)); }

  Shape4 output_shape(const Shape4& input) const override;
  uint32_t descriptor_buffers() const override { return 2; }
  void record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
              const TensorView& output, const runtime::BufferSlice& workspace) const override;
  double flops(const Shape4& input) const override;

 private:
  MaxPool2dParams params_;
  WindowKernel kernel_;
};

}  // namespace vkservo::network
