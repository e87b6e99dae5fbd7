#include "vkservo/network/network_desc.hpp"

#include <cmath>
#include <random>

#include "vkservo/network/window_size.hpp"

namespace vkservo::network {
namespace {

// Python's round() (half to even) so that scaled sizes match tools/vkservo_models.py.
uint32_t scaled(uint32_t channels, float width) {
  return std::max<uint32_t>(1, static_cast<uint32_t>(std::nearbyint(channels * double{width})));
}
uint32_t even(uint32_t channels, float width) {
  return std::max<uint32_t>(2, 2 * static_cast<uint32_t>(std::nearbyint(channels * double{width} / 2)));
}

class Builder {
 public:
  Builder(NetworkDesc& desc, uint32_t seed) : desc_(desc), rng_(seed), shape_(desc.image_shape()) {}

  void conv(const std::string& name, uint32_t out, uint32_t kernel, uint32_t stride, uint32_t pad, uint32_t groups,
            bool relu) {
    const Conv2dParams p = square_conv(out, kernel, stride, pad, groups, relu);
    const uint64_t fan_in = uint64_t{shape_.c / groups} * kernel * kernel;
    add(desc_.arm, {name, p, random(out * fan_in, fan_in), random(out, fan_in)});
  }
  void lrn(const std::string& name) { add(desc_.arm, {name, LrnParams{5, 1e-4f, 0.75f, 1.0f}, {}, {}}); }
  void pool(const std::string& name, bool ceil_mode) { add(desc_.arm, {name, square_pool(3, 2, ceil_mode), {}, {}}); }
  void start_head() { shape_ = {1, 2 * static_cast<uint32_t>(shape_.features()), 1, 1}; }
  void dense(const std::string& name, uint32_t out, bool relu) {
    const uint64_t fan_in = shape_.features();
    add(desc_.head, {name, DenseParams{out, relu}, random(out * fan_in, fan_in), random(out, fan_in)});
  }

 private:
  void add(std::vector<LayerDesc>& layers, LayerDesc layer) {
    shape_ = output_shape(layer.params, shape_);
    layers.push_back(std::move(layer));
  }
  std::vector<float> random(uint64_t count, uint64_t fan_in) {
    const float limit = 1.0f / std::sqrt(static_cast<float>(fan_in));
    std::uniform_real_distribution<float> dist(-limit, limit);
    std::vector<float> values(count);
    for (float& v : values) v = dist(rng_);
    return values;
  }

  NetworkDesc& desc_;
  std::mt19937 rng_;
  Shape4 shape_;
};

}  // namespace

uint64_t NetworkDesc::weight_bytes() const {
  uint64_t bytes = 0;
  for (const auto* layers : {&arm, &head})
    for (const LayerDesc& layer : *layers) bytes += (layer.weight.size() + layer.bias.size()) * sizeof(float);
  return bytes;
}

NetworkDesc paper_network(float width, uint32_t height, uint32_t image_width, uint32_t seed) {
  NetworkDesc desc;
  desc.architecture = "paper";
  desc.height = height;
  desc.width = image_width;
  desc.preprocess = PreprocessSpec::caffe_mean_bgr();
  Builder b(desc, seed);
  const uint32_t c1 = even(96, width), c2 = even(256, width), c3 = even(384, width), c5 = even(256, width);
  b.conv("conv1", c1, 11, 4, 0, 1, true);
  b.lrn("norm1");
  b.pool("pool1", true);
  b.conv("conv2", c2, 5, 1, 2, 2, true);
  b.lrn("norm2");
  b.pool("pool2", true);
  b.conv("conv3", c3, 3, 1, 1, 1, true);
  b.conv("conv4", c3, 3, 1, 1, 2, true);
  b.conv("conv5", c5, 3, 1, 1, 2, true);
  b.pool("pool5", true);
  b.conv("reduce", scaled(96, width), 1, 1, 0, 1, true);
  b.start_head();
  const char* names[] = {"fc6", "fc7", "fc8", "fc9", "fc10", "fc11", "fc12"};
  const uint32_t units[] = {4096, 4096, 2048, 1024, 512, 256, 128};
  for (int i = 0; i < 7; ++i) b.dense(names[i], scaled(units[i], width), true);
  b.dense("pose", 7, false);
  return desc;
}

NetworkDesc vsnet_network(float width, uint32_t height, uint32_t image_width, uint32_t seed) {
  NetworkDesc desc;
  desc.architecture = "vsnet";
  desc.height = height;
  desc.width = image_width;
  desc.preprocess = PreprocessSpec::unit_scale();
  Builder b(desc, seed);
  b.conv("conv1", scaled(64, width), 11, 4, 2, 1, true);
  b.pool("pool1", false);
  b.conv("conv2", scaled(192, width), 5, 1, 2, 1, true);
  b.pool("pool2", false);
  b.conv("conv3", scaled(384, width), 3, 1, 1, 1, true);
  b.conv("conv4", scaled(256, width), 3, 1, 1, 1, true);
  b.conv("conv5", scaled(256, width), 3, 1, 1, 1, true);
  b.pool("pool5", false);
  b.conv("reduce", scaled(96, width), 1, 1, 0, 1, false);
  b.start_head();
  b.dense("fc1", scaled(4096, width), true);
  b.dense("fc2", scaled(4096, width), true);
  b.dense("fc3", scaled(1024, width), false);
  for (int i = 4; i <= 7; ++i) b.dense("fc" + std::to_string(i), scaled(1024, width), false);
  b.dense("pose", 7, false);
  return desc;
}

}  // namespace vkservo::network
