#include "vkservo/network/device_support.hpp"

#include "vkservo/network/kernel_variants.hpp"
#include "vkservo/runtime/device_info.hpp"

namespace vkservo::network {
namespace {

std::string texel_reason(const runtime::DeviceInfo& d) {
  return std::string("RGBA32F and R32F uniform texel buffers: ") + (d.texel_buffers ? "yes" : "no") + ", up to " +
         std::to_string(d.max_texel_buffer_elements) + " texels (larger weights are split)";
}

}  // namespace

std::vector<Support> kernel_support(const runtime::DeviceInfo& d) {
  std::vector<Support> rows;
  for (const KernelVariant& v : kernel_variants()) {
    std::string why;
    if (v.serves == VariantServes::conv3x3_stride1) why = "3x3 stride-1 layers only; ";
    if (v.serves == VariantServes::features_multiple_of_4) why = "inputs of a multiple of 4 features; ";
    if (v.needs & kNeedsTexelBuffers) why += texel_reason(d);
    else if (v.needs & kNeedsSubgroupBroadcast8)
      why += std::string("subgroup broadcast in compute with at least 8 lanes: ") +
             (d.subgroup_broadcast ? "yes" : "no") + ", " + std::to_string(d.subgroup_size) + " lanes";
    else if (v.op == VariantOp::dense)
      why += "storage buffers; weights over " + std::to_string(d.max_storage_buffer_range) +
             " bytes are split over bindings";
    else why += "storage buffers only";
    rows.push_back({std::string(name(v.op)) + " " + std::string(v.name), device_has(v, d), why});
  }
  return rows;
}

std::vector<Support> precision_support(const runtime::DeviceInfo& d) {
  auto yes = [](bool b) { return std::string(b ? "yes" : "no"); };
  return {
      {"fp32", true, "weights, activations and arithmetic in fp32: every device"},
      {"fp16-weights", d.storage_buffer_16bit || d.texel_buffers_fp16,
       "conv and dense weights in fp16, arithmetic fp32 (Precision::fp16_weights); storage-buffer variants need "
       "storageBuffer16BitAccess: " +
           yes(d.storage_buffer_16bit) + "; texel variants R16F/RGBA16F texel buffers: " + yes(d.texel_buffers_fp16)},
      {"fp16", d.storage_buffer_16bit,
       "weights and activations in fp16, arithmetic fp32 (Precision::fp16): storageBuffer16BitAccess: " +
           yes(d.storage_buffer_16bit) +
           "; texel variants also R16F/RGBA16F texel buffers: " + yes(d.texel_buffers_fp16)},
      {"fp16 arithmetic", false,
       "not offered by vkservo (fp32 sums in every mode); the device's shaderFloat16: " + yes(d.shader_float16)},
  };
}

}  // namespace vkservo::network
