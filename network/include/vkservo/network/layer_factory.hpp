#pragma once
#include <memory>

#include "vkservo/network/layer.hpp"
#include "vkservo/network/network_desc.hpp"
#include "vkservo/network/weight_arena.hpp"

namespace vkservo::network {

// The Vulkan layer for a description; its weights move into the arena.
std::unique_ptr<Layer> make_layer(runtime::Context& context, WeightArena& weights, LayerDesc desc);

}  // namespace vkservo::network
