#include "vkservo/network/layer_factory.hpp"

#include "vkservo/network/conv2d_layer.hpp"
#include "vkservo/network/dense_layer.hpp"
#include "vkservo/network/lrn_layer.hpp"
#include "vkservo/network/maxpool2d_layer.hpp"

namespace vkservo::network {

std::unique_ptr<Layer> make_layer(runtime::Context& context, WeightArena& weights, LayerDesc desc,
                                  const KernelPolicy& policy) {
  struct {
    runtime::Context& context;
    WeightArena& weights;
    LayerDesc& d;
    const KernelPolicy& policy;
    std::unique_ptr<Layer> operator()(const Conv2dParams& p) {
      return std::make_unique<Conv2dLayer>(context, weights, d.name, p, std::move(d.weight), std::move(d.bias),
                                           policy.conv);
    }
    std::unique_ptr<Layer> operator()(const DenseParams& p) {
      return std::make_unique<DenseLayer>(context, weights, d.name, p, std::move(d.weight), std::move(d.bias),
                                          policy.dense);
    }
    std::unique_ptr<Layer> operator()(const MaxPool2dParams& p) {
      return std::make_unique<MaxPool2dLayer>(context, d.name, p, policy.window);
    }
    std::unique_ptr<Layer> operator()(const LrnParams& p) {
      return std::make_unique<LrnLayer>(context, d.name, p, policy.window);
    }
  } visitor{context, weights, desc, policy};
  const OpParams params = desc.params;
  return std::visit(visitor, params);
}

}  // namespace vkservo::network
