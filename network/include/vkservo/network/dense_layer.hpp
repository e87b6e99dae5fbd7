#pragma once
#include <vector>

#include "vkservo/network/layer.hpp"
#include "vkservo/network/op_params.hpp"
#include "vkservo/network/weight_arena.hpp"

namespace vkservo::network {

// Dense layer on the flattened input ([n, c, h, w] seen as [n, c*h*w], no copy), batch
// 1 to 4. weight: [out_features][in_features] (PyTorch Linear); bias: [out_features] or
// empty. Weights larger than maxStorageBufferRange are split by rows into chunks that
// each fit one binding; each chunk is one dispatch.
class DenseLayer : public Layer {
 public:
  static constexpr uint32_t kMaxBatch = 4;

  DenseLayer(runtime::Context& context, WeightArena& weights, std::string name, const DenseParams& params,
             std::vector<float> weight, std::vector<float> bias);
  std::string kind() const override { return "Dense"; }
  const DenseParams& params() const { return params_; }
  uint32_t in_features() const { return in_features_; }
  size_t chunk_count() const { return chunks_.size(); }

  Shape4 output_shape(const Shape4& input) const override;
  uint32_t descriptor_sets() const override { return static_cast<uint32_t>(chunks_.size()); }
  uint32_t descriptor_buffers() const override { return 4 * descriptor_sets(); }
  void record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
              const TensorView& output) const override;
  double flops(const Shape4& input) const override;
  uint64_t weight_bytes() const override { return (uint64_t{in_features_} + 1) * params_.out_features * sizeof(float); }

 private:
  struct Chunk {
    uint32_t row_begin, row_count;
    WeightArena::Handle weight;
  };
  WeightArena& weights_;
  DenseParams params_;
  uint32_t in_features_;
  std::vector<Chunk> chunks_;
  WeightArena::Handle bias_;
};

}  // namespace vkservo::network
