#pragma once
// A run of small dense layers (the head's tail: fc9 ... the pose) as one layer and one
// dispatch (dense_chain.comp), where one dispatch costs more than the layers compute
// (~100 us on lavapipe, bench roofline/dispatch). The program fuses the longest tail of
// its head that dense_chain_start() accepts; KernelPolicy::fuse_layers turns it off.
#include <vector>

#include "vkservo/network/layer.hpp"
#include "vkservo/network/network_desc.hpp"
#include "vkservo/network/weight_arena.hpp"

namespace vkservo::runtime {
struct DeviceInfo;
}

namespace vkservo::network {

class DenseChainLayer : public Layer {
 public:
  static constexpr uint32_t kMaxLayers = 8;
  // A layer joins the chain when in x out is at most this (a 512 x 256 layer: ~0.1 ms on
  // one lavapipe thread, about one dispatch) ...
  static constexpr uint64_t kMaxMultiplies = uint64_t{1} << 17;
  static constexpr uint32_t kMaxWidth = 1024;  // ... and its widths are at most this.

  // `layers`: consecutive dense layers (LayerDesc with DenseParams), the first taking a
  // multiple of 4 features.
  DenseChainLayer(runtime::Context& context, WeightArena& weights, std::vector<LayerDesc> layers,
                  Precision precision = Precision::fp32);
  // Where the fusable tail of `head` starts on this device at `precision` for `batch` rows
  // (head.size(): nothing to fuse, fewer than two layers or a device that cannot).
  static size_t dense_chain_start(const std::vector<LayerDesc>& head, uint32_t batch, const runtime::DeviceInfo& device,
                                  Precision precision);

  std::string kind() const override { return "DenseChain"; }
  std::string variant() const override { return std::to_string(params_.size()) + " layers"; }
  Shape4 output_shape(const Shape4& input) const override;
  uint32_t descriptor_buffers() const override { return 4; }
  void record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
              const TensorView& output, const runtime::BufferSlice& workspace) const override;
  double flops(const Shape4& input) const override;
  uint64_t weight_bytes() const override { return weight_bytes_; }

 private:
  WeightArena& weights_;
  std::vector<DenseParams> params_;
  std::vector<uint32_t> in_features_;
  uint64_t weight_bytes_ = 0;
  WeightArena::Handle weight_, bias_;
};

}  // namespace vkservo::network
