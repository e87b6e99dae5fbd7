#include "vkservo/network/dense_layer.hpp"

#include <algorithm>

#include "vkservo/core/error.hpp"
#include "vkservo/network/kernel_shader.hpp"
#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/network/layer_checks.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/sequence.hpp"

namespace vkservo::network {
namespace {

constexpr uint32_t kLocalSize = 256;   // a power of two: the shader reduces by halving
constexpr uint32_t kRowsPerGroup = 4;  // rows reduced together: fewer barriers, x reused

constexpr uint32_t kTexelRowsPerGroup = 64;  // dense_texel.comp: one row per invocation

// The portable kernel's workgroup: kLocalSize invocations where the device allows, else
// the largest power of two its invocation, size and shared-memory limits take (the
// shared partial sums are ROWS x BATCH floats per invocation; Vulkan guarantees only 128
// invocations and 16 KiB).
uint32_t portable_local_size(const runtime::DeviceInfo& info, uint32_t batch) {
  auto fits = [&](uint32_t local) {
    return local <= info.max_compute_workgroup_invocations && local <= info.max_compute_workgroup_size[0] &&
           uint64_t{local} * kRowsPerGroup * batch * sizeof(float) <= info.max_compute_shared_memory_size;
  };
  uint32_t local = kLocalSize;
  while (local > 1 && !fits(local)) local /= 2;
  return local;
}

DenseKernel choose_kernel(const runtime::DeviceInfo& device, DenseKernel wanted, uint32_t in_features,
                          const std::string& layer, uint64_t input_elements, Precision precision) {
  const bool fp16 = holds_fp16_weights(precision);
  const bool texel = DenseLayer::runs_on(DenseKernel::texel, device, in_features, input_elements, precision);
  const bool portable = DenseLayer::runs_on(DenseKernel::portable, device, in_features, input_elements, precision);
  const std::string refused = "layer " + layer + " (Dense): kernel '" + std::string(name(wanted)) + "' cannot run ";
  if (wanted == DenseKernel::texel && !texel)
    throw ShaderError(refused +
                      (!device.texel_buffers ? "on " + device.name + ": it needs RGBA32F uniform texel buffers"
                       : fp16 && !device.texel_buffers_fp16
                           ? "on " + device.name + ": its fp16 weights need RGBA16F uniform texel buffers"
                       : in_features % 4 ? "on " + std::to_string(in_features) + " inputs (not a multiple of 4)"
                                         : "here: its input would be a texel view past the device's "
                                           "maxTexelBufferElements " +
                                               std::to_string(device.max_texel_buffer_elements)));
  if (wanted != DenseKernel::automatic && !(wanted == DenseKernel::texel ? texel : portable))
    throw ShaderError(refused + "on " + device.name + ": its fp16 " +
                      (precision == Precision::fp16 ? "activations" : "weights") + " need storageBuffer16BitAccess");
  // Automatic also wants one weight row within a texel view (forced, the constructor says why not).
  if (wanted == DenseKernel::automatic) {
    if (texel && (in_features / 4 <= device.max_texel_buffer_elements || !portable)) return DenseKernel::texel;
    if (!portable)
      throw ShaderError("layer " + layer + " (Dense): precision " + std::string(name(precision)) + " cannot run on " +
                        device.name + ": fp16 " +
                        (precision == Precision::fp16
                             ? "activations need storageBuffer16BitAccess"
                             : "weights need storageBuffer16BitAccess or RGBA16F uniform texel buffers"));
    return DenseKernel::portable;
  }
  return wanted;
}

}  // namespace

bool DenseLayer::runs_on(DenseKernel kernel, const runtime::DeviceInfo& device, uint64_t in_features,
                         uint64_t input_elements, Precision precision) {
  if (kernel == DenseKernel::automatic) return true;
  const KernelVariant& variant = variant_of(kernel);
  // A texel variant binds its input as one RGBA view.
  const bool input_fits =
      !(variant.needs & kNeedsTexelBuffers) || input_elements / 4 <= device.max_texel_buffer_elements;
  return device_has(variant, device) && precision_limit(variant, device, precision).empty() &&
         serves(variant, DenseParams{}, in_features) && input_fits;
}

DenseLayer::DenseLayer(runtime::Context& context, WeightArena& weights, std::string name, const DenseParams& params,
                       std::vector<float> weight, std::vector<float> bias, DenseKernel kernel,
                       const Shape4& largest_input, Precision precision)
    : Layer(context, std::move(name), precision), weights_(weights), params_(params) {
  const uint32_t out = params_.out_features;
  check_dense(name_, params_, weight.size(), bias.size());
  in_features_ = static_cast<uint32_t>(weight.size() / out);
  if (bias.empty()) bias.assign(out, 0.0f);

  const runtime::DeviceInfo& info = context_.info();
  kernel_ = choose_kernel(info, kernel, in_features_, name_, largest_input.elements(), precision_);

  // Rows per chunk: as many as one binding (and one allocation) may hold, spread evenly.
  const bool texel = kernel_ == DenseKernel::texel;
  const bool fp16 = holds_fp16_weights(precision_);
  const uint64_t row_bytes = uint64_t{in_features_} * weight_element_bytes(precision_);
  const uint64_t range = texel ? info.max_texel_buffer_elements * (fp16 ? 8 : 16) : info.max_storage_buffer_range;
  const uint64_t max_rows = std::min(range, info.max_memory_allocation_size) / row_bytes;
  if (max_rows == 0)
    fail("one weight row of " + std::to_string(in_features_) + " inputs (" + std::to_string(row_bytes) +
         " bytes) exceeds " + (texel ? "maxTexelBufferElements x texel bytes " : "maxStorageBufferRange ") +
         std::to_string(range));
  const uint64_t chunk_count = (out + max_rows - 1) / max_rows;
  const uint32_t rows_per_chunk = static_cast<uint32_t>((out + chunk_count - 1) / chunk_count);
  for (uint32_t begin = 0; begin < out; begin += rows_per_chunk) {
    const uint32_t rows = std::min(rows_per_chunk, out - begin);
    std::vector<float> part;
    if (chunk_count == 1) {
      part = std::move(weight);
    } else {
      const auto first = weight.begin() + static_cast<std::ptrdiff_t>(uint64_t{begin} * in_features_);
      part.assign(first, first + static_cast<std::ptrdiff_t>(uint64_t{rows} * in_features_));
    }
    const std::string label = name_ + ".weight" + (chunk_count == 1 ? "" : "[" + std::to_string(chunks_.size()) + "]");
    chunks_.push_back({begin, rows, weights_.add(label, std::move(part), fp16)});
  }
  bias_ = weights_.add(name_ + ".bias", std::move(bias));
}

Shape4 DenseLayer::output_shape(const Shape4& input) const {
  return dense_output(name_, params_, uint64_t{in_features_} * params_.out_features, input);
}

void DenseLayer::record(runtime::Sequence& sequence, runtime::DescriptorArena& arena, const TensorView& input,
                        const TensorView& output, const runtime::BufferSlice& /*workspace: none*/) const {
  const auto [in, out] = check_tensors(input, output);
  const bool texel = kernel_ == DenseKernel::texel;
  const bool fp16 = holds_fp16_weights(precision_), half = fp16_activations();
  const uint32_t local = portable_local_size(context_.info(), input.shape.n);
  const runtime::ComputePipeline& pipeline =
      texel ? context_.pipeline({kernel_shader(shader_at(variant_of(kernel_), precision_)),
                                 {kTexelRowsPerGroup, 1, 1},
                                 {{"BATCH", input.shape.n}, {"RELU", params_.relu}, {"IN_VECS", in_features_ / 4}},
                                 {half ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R32G32B32A32_SFLOAT,
                                  fp16 ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R32G32B32A32_SFLOAT}})
            : context_.pipeline({kernel_shader(shader_at(variant_of(kernel_), precision_)),
                                 {local, 1, 1},
                                 {{"BATCH", input.shape.n}, {"RELU", params_.relu}, {"ROWS", kRowsPerGroup}},
                                 {},
                                 static_cast<uint32_t>(local * kRowsPerGroup * input.shape.n * sizeof(float))});
  const runtime::BufferSlice bias = weights_.slice(bias_);
  const uint32_t max_groups = context_.info().max_compute_workgroup_count[0];
  for (size_t i = 0; i < chunks_.size(); ++i) {
    const Chunk& chunk = chunks_[i];
    const runtime::BufferSlice weight = weights_.slice(chunk.weight);
    const runtime::BufferSlice bindings[] = {in, weight, bias, out};
    const VkDescriptorSet set = arena.allocate(pipeline, bindings);
    // Chunks write disjoint rows of the output, but rows of batch items interleave, so
    // the output is declared whole and the chunks are ordered by barriers.
    const std::string label = chunks_.size() == 1 ? name_ : name_ + "[" + std::to_string(i) + "]";
    runtime::PushConstants push(pipeline);
    push.set("out_features", params_.out_features).set("row_begin", chunk.row_begin).set("row_count", chunk.row_count);
    if (texel) {
      const uint32_t groups = runtime::ceil_div(chunk.row_count, kTexelRowsPerGroup);
      if (groups > max_groups)
        fail(std::to_string(groups) + " workgroups exceed maxComputeWorkGroupCount " + std::to_string(max_groups));
      sequence.dispatch(pipeline, set, push, {groups, 1, 1}, {in, weight, bias}, {out}, label);
    } else {
      push.set("in_features", in_features_);
      const uint32_t groups = std::min(runtime::ceil_div(chunk.row_count, kRowsPerGroup), max_groups);
      sequence.dispatch(pipeline, set, push, {groups, 1, 1}, {in, weight, bias}, {out}, label);
    }
  }
}

double DenseLayer::flops(const Shape4& input) const {
  return 2.0 * input.n * static_cast<double>(in_features_) * params_.out_features;
}

}  // namespace vkservo::network
