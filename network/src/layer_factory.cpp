#include "vkservo/network/layer_factory.hpp"

#include "vkservo/network/conv2d_layer.hpp"
#include "vkservo/network/dense_layer.hpp"
#include "vkservo/network/lrn_layer.hpp"
#include "vkservo/network/maxpool2d_layer.hpp"
#include "vkservo/runtime/context.hpp"

namespace vkservo::network {

std::unique_ptr<Layer> make_layer(runtime::Context& context, WeightArena& weights, LayerDesc desc,
                                  const KernelPolicy& policy) {
  struct {
    runtime::Context& context;
    WeightArena& weights;
    LayerDesc& d;
    const KernelPolicy& policy;
    // A recorded variant that cannot run at this layer's input (a record measured at
    // batch 1, a device whose limits are lower now) gives way to the automatic pick.
    bool record_fails(bool runs) const { return policy.from_record && !runs; }
    std::unique_ptr<Layer> operator()(const Conv2dParams& p) {
      ConvKernel kernel = policy.conv;
      const uint64_t per_channel = uint64_t{p.out_channels} * p.kernel_h * p.kernel_w;
      const uint32_t in_per_group = per_channel ? static_cast<uint32_t>(d.weight.size() / per_channel) : 0;
      if (record_fails(Conv2dLayer::runs_on(kernel, context.info(), p, policy.precision) &&
                       Conv2dLayer::texel_limit(kernel, context.info(), p, in_per_group, policy.input).empty()))
        kernel = ConvKernel::automatic;
      return std::make_unique<Conv2dLayer>(context, weights, d.name, p, std::move(d.weight), std::move(d.bias), kernel,
                                           policy.input, policy.precision);
    }
    std::unique_ptr<Layer> operator()(const DenseParams& p) {
      DenseKernel kernel = policy.dense;
      const uint64_t in_features = p.out_features ? d.weight.size() / p.out_features : 0;
      if (record_fails(
              DenseLayer::runs_on(kernel, context.info(), in_features, policy.input.elements(), policy.precision)))
        kernel = DenseKernel::automatic;
      return std::make_unique<DenseLayer>(context, weights, d.name, p, std::move(d.weight), std::move(d.bias), kernel,
                                          policy.input, policy.precision);
    }
    WindowKernel window_kernel() const {
      const bool fits = policy.input.elements() <= context.info().max_texel_buffer_elements;
      return record_fails(runs_on(policy.window, texel_reads_at(policy.precision, context.info())) &&
                          (policy.window != WindowKernel::texel || fits))
                 ? WindowKernel::automatic
                 : policy.window;
    }
    std::unique_ptr<Layer> operator()(const MaxPool2dParams& p) {
      return std::make_unique<MaxPool2dLayer>(context, d.name, p, window_kernel(), policy.input, policy.precision);
    }
    std::unique_ptr<Layer> operator()(const LrnParams& p) {
      return std::make_unique<LrnLayer>(context, d.name, p, window_kernel(), policy.input, policy.precision);
    }
  } visitor{context, weights, desc, policy};
  const OpParams params = desc.params;
  return std::visit(visitor, params);
}

}  // namespace vkservo::network
