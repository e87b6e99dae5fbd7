#include "vkservo/network/dense_chain_layer.hpp"

#include <algorithm>
#include <string_view>

#include "vkservo/network/kernel_shader.hpp"
#include "vkservo/network/layer_checks.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/sequence.hpp"

namespace vkservo::network {
namespace {

constexpr uint32_t kLanes = 256;
constexpr std::string_view kInNames[] = {"IN0", "IN1", "IN2", "IN3", "IN4", "IN5", "IN6", "IN7"};
constexpr std::string_view kOutNames[] = {"OUT0", "OUT1", "OUT2", "OUT3", "OUT4", "OUT5", "OUT6", "OUT7"};
uint32_t vecs(uint32_t features) { return (features + 3) / 4; }

uint32_t lanes(const runtime::DeviceInfo& device) {
  return std::min({kLanes, device.max_compute_workgroup_invocations, device.max_compute_workgroup_size[0]});
}

uint64_t shared_bytes(uint32_t batch, uint32_t max_vecs) { return 2ull * batch * max_vecs * 16; }

}  // namespace

size_t DenseChainLayer::dense_chain_start(const std::vector<LayerDesc>& head, uint32_t batch,
                                          const runtime::DeviceInfo& device, Precision precision) {
  // The chain reads texels (RGBA16F ones at fp16 weights or activations) and writes its output as the dense kernels do.
  const bool fp16_texels = precision != Precision::fp32;
  if (!device.texel_buffers || (fp16_texels && !device.texel_buffers_fp16) ||
      (precision == Precision::fp16 && !device.storage_buffer_16bit) || batch == 0 || batch > kMaxDenseBatch)
    return head.size();
  size_t start = head.size();
  uint32_t max_vecs = 0;
  while (start > 0 && head.size() - start < kMaxLayers) {
    const auto* p = std::get_if<DenseParams>(&head[start - 1].params);
    if (!p || p->out_features == 0) break;
    const uint64_t in = head[start - 1].weight.size() / p->out_features;
    if (in == 0 || in > kMaxWidth || p->out_features > kMaxWidth || in * p->out_features > kMaxMultiplies) break;
    if (shared_bytes(batch, std::max(max_vecs, vecs(static_cast<uint32_t>(in)))) >
        device.max_compute_shared_memory_size)
      break;
    max_vecs = std::max(max_vecs, vecs(static_cast<uint32_t>(in)));
    --start;
  }
  // The first layer's input is read as whole RGBA texels.
  while (start < head.size()) {
    const auto& p = std::get<DenseParams>(head[start].params);
    if ((head[start].weight.size() / p.out_features) % 4 == 0) break;
    ++start;
  }
  return head.size() - start >= 2 ? start : head.size();
}

DenseChainLayer::DenseChainLayer(runtime::Context& context, WeightArena& weights, std::vector<LayerDesc> layers,
                                 Precision precision)
    : Layer(context, layers.empty() ? "dense chain" : layers.front().name + ".." + layers.back().name, precision),
      weights_(weights) {
  if (layers.empty() || layers.size() > kMaxLayers)
    fail("a chain takes 1 to " + std::to_string(kMaxLayers) + " layers");
  std::vector<float> packed, biases;
  for (LayerDesc& layer : layers) {
    const auto* p = std::get_if<DenseParams>(&layer.params);
    if (!p) fail("layer " + layer.name + " is not a dense layer");
    check_dense(layer.name, *p, layer.weight.size(), layer.bias.size());
    const uint32_t in = static_cast<uint32_t>(layer.weight.size() / p->out_features);
    if (!in_features_.empty() && in != params_.back().out_features)
      fail("layer " + layer.name + " takes " + std::to_string(in) + " features, the layer before gives " +
           std::to_string(params_.back().out_features));
    if (in_features_.empty() && in % 4 != 0) fail("the first layer's " + std::to_string(in) + " inputs are not 4k");
    // Rows zero-padded to whole texels of 4 inputs.
    const uint32_t padded = vecs(in) * 4;
    for (uint32_t o = 0; o < p->out_features; ++o) {
      const auto row = layer.weight.begin() + static_cast<std::ptrdiff_t>(uint64_t{o} * in);
      packed.insert(packed.end(), row, row + in);
      packed.insert(packed.end(), padded - in, 0.0f);
    }
    if (layer.bias.empty()) biases.insert(biases.end(), p->out_features, 0.0f);
    else biases.insert(biases.end(), layer.bias.begin(), layer.bias.end());
    weight_bytes_ += (uint64_t{in} * weight_element_bytes(precision_) + sizeof(float)) * p->out_features;
    params_.push_back(*p);
    in_features_.push_back(in);
  }
  weight_ = weights_.add(name_ + ".weight", std::move(packed), holds_fp16_weights(precision_));
  bias_ = weights_.add(name_ + ".bias", std::move(biases));
}

Shape4 DenseChainLayer::output_shape(const Shape4& input) const {
  if (input.features() != in_features_.front())
    fail("input " + input.str() + " has " + std::to_string(input.features()) + " features; the chain takes " +
         std::to_string(in_features_.front()));
  if (input.n == 0 || input.n > kMaxDenseBatch)
    fail("batch " + std::to_string(input.n) + " is outside 1 to " + std::to_string(kMaxDenseBatch));
  return {input.n, params_.back().out_features, 1, 1};
}

void DenseChainLayer::record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
                             const TensorView& output, const runtime::BufferSlice& /*workspace: none*/) const {
  const auto [in, out] = check_tensors(input, output);
  const uint32_t batch = input.shape.n;
  uint32_t max_vecs = 0, relu_mask = 0;
  std::vector<runtime::SpecValue> constants{{"BATCH", batch}, {"LAYERS", static_cast<uint32_t>(params_.size())}};
  for (size_t l = 0; l < params_.size(); ++l) {
    max_vecs = std::max(max_vecs, vecs(in_features_[l]));
    if (params_[l].relu) relu_mask |= 1u << l;
  }
  constants.push_back({"MAX_VECS", max_vecs});
  constants.push_back({"RELU_MASK", relu_mask});
  for (uint32_t l = 0; l < kMaxLayers; ++l) {
    constants.push_back({kInNames[l], l < params_.size() ? in_features_[l] : 4u});
    constants.push_back({kOutNames[l], l < params_.size() ? params_[l].out_features : 4u});
  }
  const bool half = fp16_activations(), fp16 = holds_fp16_weights(precision_);
  const runtime::ComputePipeline& pipeline =
      context_.pipeline({kernel_shader(half ? shaders::ShaderId::dense_chain_h16 : shaders::ShaderId::dense_chain),
                         {lanes(context_.info()), 1, 1},
                         constants,
                         {half ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R32G32B32A32_SFLOAT,
                          fp16 ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R32G32B32A32_SFLOAT},
                         static_cast<uint32_t>(shared_bytes(batch, max_vecs))});
  const runtime::BufferSlice weight = weights_.slice(weight_), bias = weights_.slice(bias_);
  const runtime::BufferSlice bindings[] = {in, weight, bias, out};
  sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), std::span<const std::byte>{}, {1, 1, 1},
                    {in, weight, bias}, {out}, name_);
}

double DenseChainLayer::flops(const Shape4& input) const {
  double total = 0;
  for (size_t l = 0; l < params_.size(); ++l) total += 2.0 * input.n * in_features_[l] * params_[l].out_features;
  return total;
}

}  // namespace vkservo::network
