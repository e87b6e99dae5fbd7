#pragma once
// Which kernel variant a layer runs. `automatic` takes the tuning record's choice for the
// layer's shape on this device (kernel_tuner.hpp) or, without one, the layer's built-in
// pick for the device; the others force one variant, for tests that cover every variant
// and for benchmarks that compare them. A forced variant the device cannot run is a
// ShaderError naming the layer.
#include <cstddef>
#include <functional>

#include <string>
#include <string_view>
#include "vkservo/network/shape.hpp"

namespace vkservo::runtime {
struct DeviceInfo;
}

namespace vkservo::network {

enum class ConvKernel {
  automatic,
  portable,  // conv2d.comp: storage buffers only
  subgroup,  // conv2d_subgroup.comp: weights broadcast across 8 lanes
  texel,     // conv2d_texel.comp: operands through uniform texel buffers, re-packed weights,
             // 8 output channels per invocation
  texel16,   // the same with 16 output channels per invocation (fewer input fetches, more sums)
  texel32,   // and 32: fewer input fetches again, at the cost of the registers 64 sums take
  winograd,  // winograd_{input,gemm,output}.comp: F(2x2, 3x3) through texel buffers, for 3x3
             // stride-1 undilated layers only (16 multiplies per 2x2 tile where direct needs 36)
};
enum class DenseKernel {
  automatic,
  portable,  // dense.comp: storage buffers, weights split over bindings
  texel,     // dense_texel.comp: one output row per invocation through RGBA32F texels
};

// LRN and max pooling: how they read their input.
enum class WindowKernel {
  automatic,
  portable,  // lrn.comp, maxpool2d.comp: storage buffers
  texel,     // lrn_texel.comp, maxpool2d_texel.comp: the input through an R32F texel buffer
};

// How weights and activations are held on the device (--precision). Biases and
// arithmetic are fp32 in every mode; values are rounded to fp16 (nearest even) when stored.
enum class Precision {
  fp32,
  fp16_weights,  // conv and dense weights in fp16: half their bytes. The storage-buffer
                 // variants need storageBuffer16BitAccess, the texel ones RGBA16F uniform
                 // texel buffers; a variant whose need the device lacks is not picked.
  fp16,          // the weights and every activation (the images in, the features, the pose
                 // out) in fp16: every variant needs storageBuffer16BitAccess, the texel
                 // ones R16F and RGBA16F texel buffers too.
};

// What a program does about tuning records for its automatic layers.
enum class Tuning {
  off,      // the built-in pick only
  records,  // a recorded choice where there is one, else the built-in pick (the default)
  measure,  // as records, and layer shapes without a record are measured now and recorded
};

struct KernelPolicy {
  ConvKernel conv = ConvKernel::automatic;
  DenseKernel dense = DenseKernel::automatic;
  WindowKernel window = WindowKernel::automatic;
  Tuning tuning = Tuning::records;
  Precision precision = Precision::fp32;
  // Layers fused where the device can and their kernels are not forced: an LRN and the max
  // pooling after it as one pass (lrn_maxpool_layer.hpp), the head's tail of small dense
  // layers as one dispatch (dense_chain_layer.hpp).
  bool fuse_layers = true;
  // The largest input the layer runs on, when known (0 elements: not known). A texel
  // variant binds it, and its weights, as texel views: where one would exceed the device's
  // maxTexelBufferElements the variant is not picked (and forcing it is an error).
  Shape4 input{0, 0, 0, 0};
  // The variants came from a tuning record (measured at one input shape): one that cannot
  // run at `input` falls back to the automatic pick instead of failing.
  bool from_record = false;
  // Called while measuring: layers done, layers to measure, the layer being measured.
  std::function<void(size_t done, size_t total, const std::string& layer)> on_tuning_progress;

  // VKSERVO_CONV_KERNEL=auto|<a conv variant of kernel_variants.cpp: portable, texel16, ...>,
  // VKSERVO_DENSE_KERNEL=auto|portable|texel, VKSERVO_WINDOW_KERNEL=auto|portable|texel (LRN
  // and pooling), VKSERVO_TUNE=off|records|measure, VKSERVO_PRECISION=fp32|fp16-weights|fp16,
  // VKSERVO_FUSE=1|0 (unset: auto, records, fp32 and fused); InputError
  // naming the variable and the value otherwise.
  static KernelPolicy from_environment();
};

std::string_view name(ConvKernel kernel);
std::string_view name(DenseKernel kernel);
std::string_view name(WindowKernel kernel);
std::string_view name(Precision precision);
Precision parse_precision(std::string_view text, const std::string& what);
inline bool holds_fp16_weights(Precision precision) { return precision != Precision::fp32; }
// Bytes of one weight, and of one activation, held at `precision`.
inline uint64_t weight_element_bytes(Precision precision) { return holds_fp16_weights(precision) ? 2 : 4; }
inline uint32_t activation_element_bytes(Precision precision) { return precision == Precision::fp16 ? 2 : 4; }
// InputError naming `what` and the accepted names.
ConvKernel parse_conv_kernel(std::string_view text, const std::string& what);
DenseKernel parse_dense_kernel(std::string_view text, const std::string& what);
WindowKernel parse_window_kernel(std::string_view text, const std::string& what);
// The LRN or pooling variant for `wanted` on a device with or without texel buffers (the
// texel one where it can; ShaderError naming `layer` when it is forced and cannot run).
// `input_texels`: the R32F texels of the largest input (0: not known), held against
// `max_texel_elements`.
bool runs_on(WindowKernel kernel, bool texel_buffers);
// Whether a window layer's variant can hold its activations at `precision` on `device`
// (texel: R16F views for fp16), and what the device lacks for any variant (empty: nothing).
bool texel_reads_at(Precision precision, const runtime::DeviceInfo& device);
std::string activation_limit(Precision precision, const runtime::DeviceInfo& device);
WindowKernel resolve_window_kernel(WindowKernel wanted, bool texel_buffers, const std::string& layer,
                                   uint64_t input_texels = 0, uint64_t max_texel_elements = 0);
Tuning parse_tuning(std::string_view text, const std::string& what);

}  // namespace vkservo::network
