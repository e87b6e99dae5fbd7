#pragma once
#include <memory>

#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/network/layer.hpp"
#include "vkservo/network/network_desc.hpp"
#include "vkservo/network/weight_arena.hpp"

namespace vkservo::network {

// The Vulkan layer for a description; its weights move into the arena.
// `policy` picks the kernel variant of the layers that have several.
std::unique_ptr<Layer> make_layer(runtime::Context& context, WeightArena& weights, LayerDesc desc,
                                  const KernelPolicy& policy);

}  // namespace vkservo::network
