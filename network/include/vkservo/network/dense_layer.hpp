#pragma once
#include <vector>

#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/layer.hpp"
#include "vkservo/network/layer_checks.hpp"
#include "vkservo/network/op_case.hpp"
#include "vkservo/network/weight_arena.hpp"

namespace vkservo::runtime {
struct DeviceInfo;
}

namespace vkservo::network {

// Dense layer on the flattened input ([n, c, h, w] seen as [n, c*h*w], no copy), batch
// 1 to 4. weight: [out_features][in_features] (PyTorch Linear); bias: [out_features] or
// empty. Weights larger than maxStorageBufferRange are split by rows into chunks that
// each fit one binding; each chunk is one dispatch. The kernel variant is fixed when the
// layer is made (`kernel`, or the device's best for `automatic`): the texel GEMV where the
// device has texel buffers and in_features is a multiple of 4, dense.comp otherwise.
class DenseLayer : public Layer {
 public:
  static constexpr uint32_t kMaxBatch = kMaxDenseBatch;  // layer_checks.hpp

  DenseLayer(runtime::Context& context, WeightArena& weights, std::string name, const DenseParams& params,
             std::vector<float> weight, std::vector<float> bias, DenseKernel kernel = DenseKernel::automatic,
             const Shape4& largest_input = {0, 0, 0, 0}, Precision precision = Precision::fp32);
  std::string kind() const override { return op_kind(OpParams{params_}); }  // op_case.hpp: one name per op
  const DenseParams& params() const { return params_; }
  uint32_t in_features() const { return in_features_; }
  size_t chunk_count() const { return chunks_.size(); }
  DenseKernel kernel() const { return kernel_; }
  // Whether `kernel` can run on the device for `in_features` inputs.
  // With `input_elements` (0: not known) the texel kernel's input view must fit the
  // device's maxTexelBufferElements too (its weights are split over views by rows).
  // fp16 weights need 16-bit storage (portable) or RGBA16F texels (texel); fp16 activations
  // 16-bit storage (both) and RGBA16F texels (texel).
  static bool runs_on(DenseKernel kernel, const runtime::DeviceInfo& device, uint64_t in_features,
                      uint64_t input_elements = 0, Precision precision = Precision::fp32);
  std::string variant() const override { return std::string(network::name(kernel_)); }

  Shape4 output_shape(const Shape4& input) const override;
  uint32_t descriptor_sets() const override { return static_cast<uint32_t>(chunks_.size()); }
  uint32_t descriptor_buffers() const override { return 4 * descriptor_sets(); }
  void record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
              const TensorView& output, const runtime::BufferSlice& workspace) const override;
  double flops(const Shape4& input) const override;
  uint64_t weight_bytes() const override {
    return (uint64_t{in_features_} * weight_element_bytes(precision_) + sizeof(float)) * params_.out_features;
  }

 private:
  struct Chunk {
    uint32_t row_begin, row_count;
    WeightArena::Handle weight;
  };
  WeightArena& weights_;
  DenseParams params_;
  uint32_t in_features_;
  DenseKernel kernel_;
  std::vector<Chunk> chunks_;
  WeightArena::Handle bias_;
};

}  // namespace vkservo::network
