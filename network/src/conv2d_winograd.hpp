#pragma once
// Winograd F(2x2, 3x3) for Conv2dLayer's `winograd` variant (the three passes and their
// layouts: shaders/include/winograd_interface.glsl): which layers it takes, the weights
// transformed once, the workspace its passes share and the three dispatches.
#include <string>
#include <vector>

#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/op_params.hpp"
#include "vkservo/network/shape.hpp"

namespace vkservo::runtime {
class Context;
class DescriptorArena;
class Sequence;
}  // namespace vkservo::runtime

namespace vkservo::network::winograd {

// U = G g G^T of every [C_out][C_in/groups][3][3] kernel, packed as the product pass reads it
// (RGBA32F texels, or RGBA16F with fp16 weights: the pass reads either as vec4).
std::vector<float> transform_weights(const std::vector<float>& weight, const Conv2dParams& params,
                                     uint32_t in_per_group);

// Bytes of the transformed input and the product for one input shape, each start aligned
// for the device's texel and storage buffer views.
uint64_t workspace_bytes(runtime::Context& context, const Conv2dParams& params, uint32_t in_per_group,
                         const Shape4& input, const Shape4& output);

// RGBA32F texels of the transformed weights, and of the transformed input for an input
// shape (each one texel view: both must fit the device's maxTexelBufferElements).
uint64_t weight_texels(const Conv2dParams& params, uint32_t in_per_group);
uint64_t transformed_texels(const Conv2dParams& params, uint32_t in_per_group, const Shape4& input,
                            const Shape4& output);

struct Bindings {
  runtime::BufferSlice input, weight, bias, output, workspace;
};
void record(runtime::Context& context, runtime::Sequence& sequence, runtime::DescriptorArena& arena,
            const Conv2dParams& params, uint32_t in_per_group, const Shape4& input, const Shape4& output,
            const Bindings& bindings, const std::string& layer, Precision precision);

}  // namespace vkservo::network::winograd
