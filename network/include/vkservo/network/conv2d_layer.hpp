#pragma once
#include <vector>

#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/layer.hpp"
#include "vkservo/network/op_case.hpp"
#include "vkservo/network/weight_arena.hpp"
#include "vkservo/network/window_size.hpp"

namespace vkservo::runtime {
struct DeviceInfo;
}

namespace vkservo::network {

// 2-D convolution (grouped, strided, padded, dilated) with bias and optional fused ReLU.
// weights: [out_channels][in_channels / groups][kernel_h][kernel_w]; bias: [out_channels]
// or empty for none. The kernel variant is fixed when the layer is made (`kernel`, or the
// device's best for `automatic`), since the texel kernel wants its weights re-packed.
class Conv2dLayer : public Layer {
 public:
  Conv2dLayer(runtime::Context& context, WeightArena& weights, std::string name, const Conv2dParams& params,
              std::vector<float> weight, std::vector<float> bias, ConvKernel kernel = ConvKernel::automatic,
              const Shape4& largest_input = {0, 0, 0, 0}, Precision precision = Precision::fp32);
  std::string kind() const override { return op_kind(OpParams{params_}); }  // op_case.hpp: one name per op
  const Conv2dParams& params() const { return params_; }
  ConvKernel kernel() const { return kernel_; }
  // Whether `kernel` computes layers of these parameters on any device (winograd takes 3x3
  // stride-1 undilated kernels only; the others take every layer).
  static bool takes(ConvKernel kernel, const Conv2dParams& params);
  // Whether `kernel` can run this layer on the device (automatic and portable always can at
  // fp32; fp16 weights need 16-bit storage or RGBA16F texels, as the variant reads them).
  static bool runs_on(ConvKernel kernel, const runtime::DeviceInfo& device, const Conv2dParams& params,
                      Precision precision = Precision::fp32);
  // What the device lacks to hold `kernel`'s weights and activations at `precision` (empty: nothing).
  static std::string precision_limit(ConvKernel kernel, const runtime::DeviceInfo& device, Precision precision);
  // Why `kernel` cannot bind its texel views (weights; the input and Winograd's transformed
  // input when `input` has elements) within the device's maxTexelBufferElements; empty
  // when it can, or when it binds no texel views.
  static std::string texel_limit(ConvKernel kernel, const runtime::DeviceInfo& device, const Conv2dParams& params,
                                 uint32_t in_per_group, const Shape4& input);
  std::string variant() const override { return std::string(network::name(kernel_)); }

  Shape4 output_shape(const Shape4& input) const override;
  uint32_t descriptor_sets() const override { return kernel_ == ConvKernel::winograd ? 3 : 1; }
  uint32_t descriptor_buffers() const override { return kernel_ == ConvKernel::winograd ? 8 : 4; }
  uint64_t workspace_bytes(const Shape4& input) const override;
  void record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
              const TensorView& output, const runtime::BufferSlice& workspace) const override;
  double flops(const Shape4& input) const override;
  uint64_t weight_bytes() const override {
    return weight_count_ * weight_element_bytes(precision_) + params_.out_channels * sizeof(float);
  }

 private:
  WeightArena& weights_;
  Conv2dParams params_;
  uint64_t weight_count_;
  uint32_t in_per_group_;
  ConvKernel kernel_;
  uint32_t channel_vecs_ = 0;  // texel kernel: output channels / 4 per invocation
  WeightArena::Handle weight_, bias_;
};

}  // namespace vkservo::network
