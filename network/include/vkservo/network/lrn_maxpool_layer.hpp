#pragma once
// LRN followed by max pooling as one layer and one pass (lrn_maxpool_texel.comp): the arm
// writes the pooled activation only, not the LRN's full-size output, and makes one
// dispatch where the pair made two. The program fuses an LRN directly followed by a max
// pooling where fusable() says so; KernelPolicy::fuse_layers (VKSERVO_FUSE=0) turns
// fusion off.
#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/layer.hpp"
#include "vkservo/network/op_case.hpp"

namespace vkservo::runtime {
struct DeviceInfo;
}

namespace vkservo::network {

class LrnMaxPoolLayer : public Layer {
 public:
  static constexpr uint32_t kMaxWindow = 7;  // the pooling window's side (unrolled)

  LrnMaxPoolLayer(runtime::Context& context, std::string name, const LrnParams& lrn, const MaxPool2dParams& pool,
                  const Shape4& largest_input = {0, 0, 0, 0}, Precision precision = Precision::fp32);
  // Whether the pair can run fused on the device: R32F (R16F at fp16) texel reads of an
  // input of `input` within maxTexelBufferElements, a window of at most kMaxWindow.
  static bool fusable(const MaxPool2dParams& pool, const runtime::DeviceInfo& device, Precision precision,
                      const Shape4& input);

  std::string kind() const override { return "LRN+Pool"; }
  std::string variant() const override { return "fused"; }
  Shape4 output_shape(const Shape4& input) const override;
  uint32_t descriptor_buffers() const override { return 2; }
  void record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
              const TensorView& output, const runtime::BufferSlice& workspace) const override;
  double flops(const Shape4& input) const override;

 private:
  LrnParams lrn_;
  MaxPool2dParams pool_;
};

}  // namespace vkservo::network
