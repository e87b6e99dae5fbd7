#include "vkservo/network/onnx_import.hpp"

#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <onnx/checker.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <tuple>

#include "onnx_graph.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/core/files.hpp"
#include "vkservo/network/layer_checks.hpp"
#include "vkservo/network/op_case.hpp"

namespace vkservo::network {
namespace {

using onnx_import::float_attribute;
using onnx_import::GraphIndex;
using onnx_import::int_attribute;
using onnx_import::ints_attribute;
using onnx_import::string_attribute;

constexpr const char* kArmOps =
    "Conv, Relu, LRN (or PyTorch's decomposition of it), MaxPool, Flatten, Reshape, Dropout, Identity";
constexpr const char* kHeadOps = "Gemm, MatMul + Add, Relu, Dropout, Identity, Flatten";

// What one step of an arm does; two arms must produce the same steps.
struct Step {
  size_t node;            // the step's first node (for messages)
  std::string signature;  // op and attributes; weights are compared through `layer`
  std::optional<LayerDesc> layer;
  bool relu = false;  // fuse into the layer before
};

struct Branch {
  std::string input;
  std::vector<Step> steps;
  size_t concat = 0;
  std::string output;  // tensor that enters the Concat
  // A Reshape to [N, K] names K, the features it expects the arm to give per image
  // (checked once the arm's layers are known); the node, for the message.
  std::optional<std::pair<int64_t, size_t>> flatten_features;
};

// What a Reshape's shape input says, as far as a flatten needs: constants, and the
// batch size as PyTorch computes it for `x.view(x.size(0), ...)` (Shape -> Gather 0 ->
// Unsqueeze -> Concat, written for dynamic_axes or without constant folding).
constexpr int64_t kBatch = std::numeric_limits<int64_t>::min(), kUnknown = kBatch + 1;

std::vector<int64_t> shape_values(GraphIndex& g, const std::string& tensor, const onnx::NodeProto& user,
                                  int depth = 0) {
  if (g.constant(tensor)) return g.ints(tensor, user);
  const std::optional<size_t> producer = g.producer(tensor);
  if (!producer || depth > 16)
    g.fail(user, "its shape input '" + tensor + "' is neither a constant nor the batch size");
  const onnx::NodeProto& n = g.node(*producer);
  const std::string& op = n.op_type();
  g.mark_used(*producer);
  if (op == "Shape") return {kBatch, kUnknown, kUnknown, kUnknown};  // an image tensor: N, C, H, W
  if (op == "Cast" || op == "Identity") return shape_values(g, n.input(0), n, depth + 1);
  if (op == "Unsqueeze" || op == "Squeeze") {  // scalars and 1-element vectors are alike here
    const std::vector<int64_t> v = shape_values(g, n.input(0), n, depth + 1);
    if (v.size() != 1) g.fail(n, "only a one-element " + op + " is understood in a reshape's shape");
    return v;
  }
  if (op == "Gather") {
    if (int_attribute(n, "axis", 0) != 0) g.fail(n, "only a Gather along axis 0 is understood in a reshape's shape");
    const std::vector<int64_t> data = shape_values(g, n.input(0), n, depth + 1);
    std::vector<int64_t> out;
    for (int64_t i : g.ints(n.input(1), n)) {
      if (i < 0) i += static_cast<int64_t>(data.size());
      if (i < 0 || i >= static_cast<int64_t>(data.size())) g.fail(n, "gathers past the shape's length");
      out.push_back(data[static_cast<size_t>(i)]);
    }
    return out;
  }
  if (op == "Concat") {
    std::vector<int64_t> out;
    for (const std::string& input : n.input()) {
      const std::vector<int64_t> part = shape_values(g, input, n, depth + 1);
      out.insert(out.end(), part.begin(), part.end());
    }
    return out;
  }
  g.fail(n,
         "computes a reshape's shape in a way vkservo does not follow (it follows Shape, Gather, Unsqueeze, "
         "Squeeze, Concat, Cast and constants)");
}

// A Reshape in an arm must flatten each image: [N or 1 or 0 or -1, K or -1] (not both -1).
// Returns K when the shape names it.
std::optional<int64_t> flatten_of_reshape(GraphIndex& g, const onnx::NodeProto& n) {
  const std::vector<int64_t> shape = shape_values(g, n.input(1), n);
  const bool allow_zero = int_attribute(n, "allowzero", 0) != 0;
  const bool batch =
      shape.size() == 2 && (shape[0] == kBatch || shape[0] == 1 || shape[0] == -1 || (shape[0] == 0 && !allow_zero));
  const bool features = shape.size() == 2 && (shape[1] == -1 || shape[1] > 0);
  if (!batch || !features || (shape[0] == -1 && shape[1] == -1)) {
    std::string text;
    for (int64_t v : shape)
      text += (text.empty() ? "" : ", ") + (v == kBatch     ? std::string("N")
                                            : v == kUnknown ? std::string("?")
                                                            : std::to_string(v));
    g.fail(n, "reshapes to [" + text +
                  "]; in an arm only a flatten of each image is supported: [N, -1] or [N, K] "
                  "(N: the batch size, 1, 0 or -1)");
  }
  if (shape[1] > 0) return shape[1];
  return std::nullopt;
}

std::string signature_of(const onnx::NodeProto& node) {
  std::map<std::string, std::string> attributes;
  for (const auto& a : node.attribute()) attributes[a.name()] = a.SerializeAsString();
  std::string s = node.op_type();
  for (const auto& [name, value] : attributes) s += "|" + name + "=" + value;
  return s;
}

std::string node_name(const onnx::NodeProto& node) { return node.name().empty() ? node.output(0) : node.name(); }

// strides and pads, as Conv and MaxPool both take them (pads: top, left, bottom, right).
template <class WindowParams>
void read_strides_and_pads(const GraphIndex& g, const onnx::NodeProto& n, WindowParams& p) {
  const auto strides = g.axis_attribute(n, "strides", 2, 1, 1), pads = g.axis_attribute(n, "pads", 4, 0, 0);
  std::tie(p.stride_h, p.stride_w) = std::tie(strides[0], strides[1]);
  std::tie(p.pad_top, p.pad_left, p.pad_bottom, p.pad_right) = std::tie(pads[0], pads[1], pads[2], pads[3]);
}

Conv2dParams conv_params(const GraphIndex& g, const onnx::NodeProto& n, const std::vector<int64_t>& w_dims) {
  if (w_dims.size() != 4)
    g.fail(n, "only 2-D convolutions are supported (weight of rank " + std::to_string(w_dims.size()) + ")");
  const std::string pad_mode = string_attribute(n, "auto_pad", "NOTSET");
  if (pad_mode != "NOTSET" && pad_mode != "VALID")
    g.fail(n, "auto_pad=" + pad_mode + " is not supported (use explicit pads)");
  Conv2dParams p;
  p.out_channels = g.to_u32(n, w_dims[0], "the weight's output channels", 1);
  p.kernel_h = g.to_u32(n, w_dims[2], "the weight's kernel height", 1);
  p.kernel_w = g.to_u32(n, w_dims[3], "the weight's kernel width", 1);
  const auto kernel = ints_attribute(n, "kernel_shape");
  if (!kernel.empty() && (kernel.size() != 2 || kernel[0] != w_dims[2] || kernel[1] != w_dims[3]))
    g.fail(n, "kernel_shape does not match the weight's shape");
  read_strides_and_pads(g, n, p);
  const auto dilations = g.axis_attribute(n, "dilations", 2, 1, 1);
  std::tie(p.dilation_h, p.dilation_w) = std::tie(dilations[0], dilations[1]);
  p.groups = g.to_u32(n, int_attribute(n, "group", 1), "group", 1);
  return p;
}

MaxPool2dParams pool_params(const GraphIndex& g, const onnx::NodeProto& n) {
  if (ints_attribute(n, "kernel_shape").size() != 2) g.fail(n, "only 2-D max pooling is supported");
  for (uint32_t d : g.axis_attribute(n, "dilations", 2, 1, 1))
    if (d != 1) g.fail(n, "dilated max pooling is not supported");
  if (string_attribute(n, "auto_pad", "NOTSET") != "NOTSET") g.fail(n, "auto_pad is not supported (use explicit pads)");
  if (int_attribute(n, "storage_order", 0) != 0) g.fail(n, "storage_order=1 is not supported");
  if (n.output_size() > 1 && !g.consumers(n.output(1)).empty()) g.fail(n, "the indices output is not supported");
  MaxPool2dParams p;
  const auto kernel = g.axis_attribute(n, "kernel_shape", 2, 1, 1);
  std::tie(p.kernel_h, p.kernel_w) = std::tie(kernel[0], kernel[1]);
  read_strides_and_pads(g, n, p);
  const int64_t ceil_mode = int_attribute(n, "ceil_mode", 0);
  if (ceil_mode != 0 && ceil_mode != 1) g.fail(n, "ceil_mode=" + std::to_string(ceil_mode) + " is not 0 or 1");
  p.ceil_mode = ceil_mode == 1;
  return p;
}

// nn.LocalResponseNorm exported by PyTorch 1.13: x feeds Mul(x, x) -> ... AveragePool
// over `size` channels ... Mul(alpha) -> Add(k) -> Pow(beta), and Div(x, that).
std::optional<Step> match_torch_lrn(GraphIndex& g, const std::string& x, std::string& out) {
  // x feeds the square, the division and, at some sizes, Shape nodes of the reshapes.
  size_t square = SIZE_MAX, divide = SIZE_MAX;
  std::vector<size_t> frontier;
  for (size_t u : g.consumers(x)) {
    const auto& n = g.node(u);
    if (n.op_type() == "Mul" && n.input(0) == x && n.input(1) == x) square = u;
    else if (n.op_type() == "Div" && n.input(0) == x) divide = u;
    else if (n.op_type() == "Shape") frontier.push_back(u);
    else return std::nullopt;
  }
  if (square == SIZE_MAX || divide == SIZE_MAX) return std::nullopt;
  // Every node between x and the division.
  frontier.push_back(square);
  std::vector<size_t> region;
  std::set<size_t> seen(frontier.begin(), frontier.end());
  while (!frontier.empty()) {
    const size_t i = frontier.back();
    frontier.pop_back();
    region.push_back(i);
    for (const std::string& output : g.node(i).output())
      for (size_t c : g.consumers(output))
        if (c != divide && seen.insert(c).second) frontier.push_back(c);
    if (region.size() > 128) return std::nullopt;
  }
  // And the constant computations feeding it (the pads, the reshape targets).
  for (size_t r = 0; r < region.size(); ++r)
    for (const std::string& input : g.node(region[r]).input())
      if (auto p = g.producer(input); p && input != x && *p != divide && seen.insert(*p).second) region.push_back(*p);
  std::optional<float> alpha, bias, beta;
  int64_t size = 0;
  for (size_t i : region) {
    const auto& n = g.node(i);
    auto constant_input = [&]() -> std::optional<float> {
      for (const std::string& in : n.input())
        if (auto v = g.scalar(in)) return v;
      return std::nullopt;
    };
    if (n.op_type() == "AveragePool")
      size = ints_attribute(n, "kernel_shape").empty() ? 0 : ints_attribute(n, "kernel_shape")[0];
    if (n.op_type() == "Mul" && i != square) alpha = constant_input();
    if (n.op_type() == "Add") bias = constant_input();
    if (n.op_type() == "Pow") beta = constant_input();
  }
  if (!alpha || !bias || !beta || size <= 0) return std::nullopt;
  const auto& div = g.node(divide);
  if (size % 2 == 0)
    g.fail(div, "PyTorch's LocalResponseNorm with an even size (" + std::to_string(size) +
                    ") uses a different window than ONNX LRN; export with an odd size or the LRN op");
  for (size_t i : region) g.mark_used(i);
  g.mark_used(divide);
  out = div.output(0);
  // PyTorch multiplies the window's mean by alpha: the same as ONNX's alpha / size on the sum.
  LayerDesc layer{node_name(div), LrnParams{g.to_u32(div, size, "the window size", 1), *alpha, *beta, *bias}, {}, {}};
  return Step{divide, "LRN|torch|" + std::to_string(size), layer, false};
}

Branch walk_arm(GraphIndex& g, const std::string& input) {
  Branch branch{input, {}, 0, {}, std::nullopt};
  std::string t = input;
  bool flattened = false;
  for (;;) {
    if (g.consumers(t).empty())
      g.fail("the arm of input '" + input + "' ends at tensor '" + t + "' without reaching a Concat");
    if (g.consumers(t).size() > 1) {
      std::string out;
      if (auto step = match_torch_lrn(g, t, out)) {
        branch.steps.push_back(std::move(*step));
        t = out;
        continue;
      }
    }
    // A Shape node reads only the tensor's dimensions (the batch size of a flatten, as
    // PyTorch writes `x.view(x.size(0), -1)`): not a step of the chain.
    std::vector<size_t> users;
    for (size_t u : g.consumers(t))
      if (g.node(u).op_type() != "Shape") users.push_back(u);
    if (users.size() != 1)
      g.fail(g.node(users.empty() ? g.consumers(t)[0] : users[0]), "tensor '" + t + "' of the arm of input '" + input +
                                                                       "' feeds " + std::to_string(users.size()) +
                                                                       " nodes; an arm must be one chain of ops");
    const size_t index = users[0];
    const onnx::NodeProto& n = g.node(index);
    if (n.op_type() == "Concat") {
      branch.concat = index;
      branch.output = t;
      return branch;
    }
    if (n.input(0) != t) g.fail(n, "takes the arm's tensor '" + t + "' as a weight, not as its data input");
    g.mark_used(index);
    Step step{index, signature_of(n), std::nullopt, false};
    const std::string& op = n.op_type();
    if (flattened && (op == "Conv" || op == "LRN" || op == "MaxPool"))
      g.fail(n, "follows the arm's flatten; a flatten must come after the arm's last convolution or pooling");
    if (op == "Conv") {
      LayerDesc layer{node_name(n), conv_params(g, n, g.dims(n.input(1), n)), g.take_floats(n.input(1), n), {}};
      if (n.input_size() > 2 && !n.input(2).empty()) layer.bias = g.floats(n.input(2), n);
      step.layer = std::move(layer);
    } else if (op == "Relu") {
      step.relu = true;
    } else if (op == "LRN") {
      step.layer =
          LayerDesc{node_name(n),
                    LrnParams{g.to_u32(n, int_attribute(n, "size", 0), "size", 1), float_attribute(n, "alpha", 1e-4f),
                              float_attribute(n, "beta", 0.75f), float_attribute(n, "bias", 1.0f)},
                    {},
                    {}};
    } else if (op == "MaxPool") {
      step.layer = LayerDesc{node_name(n), pool_params(g, n), {}, {}};
    } else if (op == "Flatten") {
      if (int_attribute(n, "axis", 1) != 1) g.fail(n, "only Flatten with axis=1 is supported");
      flattened = true;
    } else if (op == "Reshape") {
      if (const std::optional<int64_t> k = flatten_of_reshape(g, n)) branch.flatten_features = {{*k, index}};
      flattened = true;
    } else if (op != "Dropout" && op != "Identity") {
      g.fail(n, std::string("is not supported in an arm; supported there: ") + kArmOps);
    }
    branch.steps.push_back(std::move(step));
    t = n.output(0);
  }
}

// A NaN or infinite weight would make every pose NaN (and, as NaN != NaN, the arms
// look different): refused naming the layer and the first such value.
void check_finite(const GraphIndex& g, const LayerDesc& layer) {
  for (const auto* values : {&layer.weight, &layer.bias}) {
    const auto bad = std::find_if(values->begin(), values->end(), [](float v) { return !std::isfinite(v); });
    if (bad != values->end())
      g.fail("layer '" + layer.name + "': its " + (values == &layer.weight ? "weight" : "bias") + " holds " +
             std::to_string(*bad) + " at element " + std::to_string(bad - values->begin()) +
             " (every weight must be a finite number)");
  }
}

void check_same_arms(const GraphIndex& g, const Branch& a, const Branch& b) {
  for (const Branch* arm : {&a, &b})
    for (const Step& step : arm->steps)
      if (step.layer) check_finite(g, *step.layer);
  const size_t steps = std::min(a.steps.size(), b.steps.size());
  for (size_t i = 0; i <= steps; ++i) {
    if (i == steps) {
      if (a.steps.size() == b.steps.size()) return;
      g.fail("the arms of inputs '" + a.input + "' and '" + b.input + "' differ: " + std::to_string(a.steps.size()) +
             " and " + std::to_string(b.steps.size()) + " ops");
    }
    const Step &x = a.steps[i], &y = b.steps[i];
    std::string why;
    if (x.signature != y.signature) why = "different ops or attributes";
    else if (x.layer && (x.layer->weight != y.layer->weight || x.layer->bias != y.layer->bias))
      why = "different weights (the arms must share them)";
    if (!why.empty())
      g.fail("the arms of inputs '" + a.input + "' and '" + b.input + "' differ first at " +
             g.describe(g.node(x.node)) + " and " + g.describe(g.node(y.node)) + ": " + why);
  }
}

// A flatten to [N, K] must get K features per image from the arm (a model exported for
// another input size would otherwise be read wrongly).
void check_flatten_features(const GraphIndex& g, const NetworkDesc& desc, const Branch& branch) {
  if (!branch.flatten_features) return;
  Shape4 shape = desc.image_shape();
  for (const LayerDesc& layer : desc.arm) shape = output_shape(layer.params, shape);
  const auto [k, node] = *branch.flatten_features;
  if (static_cast<int64_t>(shape.features()) != k)
    g.fail(g.node(node), "reshapes each image to " + std::to_string(k) + " features, but the arm gives " +
                             std::to_string(shape.c) + " x " + std::to_string(shape.h) + " x " +
                             std::to_string(shape.w) + " = " + std::to_string(shape.features()) + " for a " +
                             std::to_string(desc.height) + " x " + std::to_string(desc.width) + " input");
}

// Steps to layers: ReLUs fold into the Conv or dense layer before them.
void append_layers(const GraphIndex& g, std::vector<Step>& steps, std::vector<LayerDesc>& layers) {
  for (Step& step : steps) {
    if (step.layer) {
      layers.push_back(std::move(*step.layer));
      continue;
    }
    if (!step.relu) continue;
    bool* relu = nullptr;
    if (!layers.empty()) {
      if (auto* c = std::get_if<Conv2dParams>(&layers.back().params)) relu = &c->relu;
      if (auto* d = std::get_if<DenseParams>(&layers.back().params)) relu = &d->relu;
    }
    if (!relu || *relu)
      g.fail(g.node(step.node),
             "a Relu must follow a Conv or a dense layer directly (vkservo fuses it into that layer)");
    *relu = true;
  }
}

// Gemm / MatMul (+ Add) as a dense layer with weights [out][in].
LayerDesc dense_layer(GraphIndex& g, const onnx::NodeProto& n, std::string& t) {
  const std::vector<int64_t> w_dims = g.dims(n.input(1), n);
  if (w_dims.size() != 2) g.fail(n, "the weight must be a matrix");
  std::vector<float> w = g.take_floats(n.input(1), n), bias;
  bool transposed = true;  // stored as [out][in]
  float alpha = 1, beta = 1;
  if (n.op_type() == "Gemm") {
    if (int_attribute(n, "transA", 0) != 0) g.fail(n, "transA=1 is not supported");
    transposed = int_attribute(n, "transB", 0) != 0;
    alpha = float_attribute(n, "alpha", 1.0f);
    beta = float_attribute(n, "beta", 1.0f);
    if (n.input_size() > 2 && !n.input(2).empty()) bias = g.floats(n.input(2), n);
  } else {
    transposed = false;  // MatMul: x [N, in] times W [in, out]
  }
  // dims() has checked the dimensions positive and their product against the data.
  const uint32_t out = g.to_u32(n, transposed ? w_dims[0] : w_dims[1], "the weight's output features", 1);
  const uint64_t in = static_cast<uint64_t>(transposed ? w_dims[1] : w_dims[0]);
  if (!std::isfinite(alpha) || !std::isfinite(beta)) g.fail(n, "alpha and beta must be finite");
  if (!transposed) {
    std::vector<float> t_w(w.size());
    for (uint64_t i = 0; i < in; ++i)
      for (uint64_t o = 0; o < out; ++o) t_w[o * in + i] = w[i * out + o];
    w = std::move(t_w);
  }
  for (float& v : w) v *= alpha;
  t = n.output(0);
  if (n.op_type() == "MatMul") {  // the bias comes as a following Add
    const auto& users = g.consumers(t);
    if (users.size() == 1 && g.node(users[0]).op_type() == "Add") {
      const auto& add = g.node(users[0]);
      const std::string& other = add.input(0) == t ? add.input(1) : add.input(0);
      if (g.constant(other)) {
        bias = g.floats(other, add);
        g.mark_used(users[0]);
        t = add.output(0);
      }
    }
  }
  for (float& v : bias) v *= beta;
  if (!bias.empty() && bias.size() != out)
    g.fail(n, "bias of " + std::to_string(bias.size()) + " values for " + std::to_string(out) + " outputs");
  return {node_name(n), DenseParams{out, false}, std::move(w), std::move(bias)};
}

std::string walk_head(GraphIndex& g, std::string t, std::vector<LayerDesc>& layers) {
  std::vector<Step> steps;
  for (;;) {
    const auto& users = g.consumers(t);
    if (users.size() != 1) break;
    const size_t index = users[0];
    const onnx::NodeProto& n = g.node(index);
    const std::string& op = n.op_type();
    if (op != "Gemm" && op != "MatMul" && op != "Relu" && op != "Dropout" && op != "Identity" && op != "Flatten") break;
    if (n.input(0) != t) g.fail(n, "takes the head's tensor '" + t + "' as a weight, not as its data input");
    g.mark_used(index);
    if (op == "Gemm" || op == "MatMul") {
      steps.push_back({index, op, dense_layer(g, n, t), false});
      continue;
    }
    steps.push_back({index, op, std::nullopt, op == "Relu"});
    t = n.output(0);
  }
  append_layers(g, steps, layers);
  return t;
}

// What may follow the last dense layer: F.normalize of the quaternion and the concat
// with the translation, which vkservo does on the host.
void check_tail(GraphIndex& g) {
  static const std::set<std::string> kTail = {
      "Slice",     "ReduceL2",        "ReduceSum", "Clip", "Shape", "Expand", "Div",      "Concat", "Constant",
      "Unsqueeze", "Squeeze",         "Gather",    "Sqrt", "Mul",   "Max",    "Identity", "Pow",    "Cast",
      "Reshape",   "ConstantOfShape", "Split",     "Add"};
  for (size_t i = 0; i < g.node_count(); ++i) {
    if (g.used(i)) continue;
    const onnx::NodeProto& n = g.node(i);
    if (!kTail.count(n.op_type()))
      g.fail(n, std::string("is not supported; vkservo maps ") + kArmOps + " in the arms, " + kHeadOps +
                    " in the head, and a quaternion normalisation after the last dense layer");
  }
}

void read_metadata(const GraphIndex& g, const onnx::ModelProto& model, NetworkDesc& desc) {
  for (const auto& entry : model.metadata_props()) {
    const std::string& key = entry.key();
    const std::string& value = entry.value();
    if (key == "vkservo.preprocess") {
      if (value == "caffe_mean") desc.preprocess = PreprocessSpec::caffe_mean_bgr();
      else if (value == "unit_scale" || value == "unit") desc.preprocess.scale = PreprocessSpec::Scale::unit;
      else g.fail("metadata vkservo.preprocess=" + value + " is not caffe_mean or unit_scale (unit)");
    } else if (key == "vkservo.label_convention") {
      if (value == "paper") desc.convention = LabelConvention::paper;
      else if (value == "code") desc.convention = LabelConvention::code;
      else g.fail("metadata vkservo.label_convention=" + value + " is not paper or code");
    } else if (key == "vkservo.architecture") {
      desc.architecture = value;
    } else if (key == "vkservo.input_height" || key == "vkservo.input_width") {
      // What the exporter recorded must be what the graph's inputs say.
      const uint32_t want = key == "vkservo.input_height" ? desc.height : desc.width;
      if (value != std::to_string(want))
        g.fail("metadata " + key + "=" + value + " does not match the graph's input (" + std::to_string(want) + ")");
    } else if (key == "vkservo.quaternion_order") {
      if (value != "wxyz") g.fail("metadata vkservo.quaternion_order=" + value + " is not wxyz (the only order read)");
    } else if (key.rfind("vkservo.", 0) == 0 && key != "vkservo.channel_order" && key != "vkservo.crop") {
      g.fail("metadata " + key + " is not one vkservo reads (a typo, or a newer exporter?)");
    }
  }
  // After vkservo.preprocess, which sets the whole spec.
  for (const auto& entry : model.metadata_props())
    if (entry.key() == "vkservo.channel_order") {
      if (entry.value() != "rgb" && entry.value() != "bgr")
        g.fail("metadata vkservo.channel_order=" + entry.value() + " is not rgb or bgr");
      desc.preprocess = desc.preprocess.with_channel_order(entry.value() == "rgb");
    } else if (entry.key() == "vkservo.crop") {
      try {
        desc.preprocess.crop = PreprocessSpec::Crop::parse(entry.value());
      } catch (const InputError& error) {
        g.fail(std::string("metadata vkservo.crop: ") + error.what());
      }
    }
}

// The model once parsed, from bytes or straight from its file.
NetworkDesc import_model(onnx::ModelProto& model, const std::string& source) {
  try {
    onnx::checker::check_model(model);
  } catch (const std::exception& error) {
    throw ModelError(source + ": invalid ONNX model: " + error.what());
  }
  GraphIndex g(*model.mutable_graph(), source);
  // The operator sets vkservo's importer was written against and is tested on (tools/
  // make_export_fixtures.py exports 9 to 17); a later one may mean what it does not read.
  for (const auto& opset : model.opset_import())
    if ((opset.domain().empty() || opset.domain() == "ai.onnx") && (opset.version() < 7 || opset.version() > 18))
      g.fail("opset " + std::to_string(opset.version()) + " of the default domain: vkservo reads opsets 7 to 18");

  std::vector<const onnx::ValueInfoProto*> images;
  for (const auto& input : model.graph().input())
    if (!g.is_initializer(input.name())) images.push_back(&input);
  if (images.size() != 2) {
    std::string names;
    for (const auto* i : images) names += " '" + i->name() + "'";
    g.fail("a Siamese pose model takes two images; this one has " + std::to_string(images.size()) + " inputs" + names);
  }
  NetworkDesc desc;
  desc.architecture = model.graph().name().empty() ? "onnx" : model.graph().name();
  for (const auto* image : images) {
    const auto& shape = image->type().tensor_type().shape();
    if (image->type().tensor_type().elem_type() != onnx::TensorProto::FLOAT || shape.dim_size() != 4)
      g.fail("input '" + image->name() + "' must be a float32 tensor [1, C, H, W]");
    if (shape.dim(0).has_dim_value() && shape.dim(0).dim_value() <= 0)
      g.fail("input '" + image->name() + "' has a batch of " + std::to_string(shape.dim(0).dim_value()) +
             "; it must be 1 or left open");
    uint32_t dims[3];
    for (int d = 1; d < 4; ++d) {
      if (!shape.dim(d).has_dim_value() || shape.dim(d).dim_value() <= 0)
        g.fail("input '" + image->name() + "' needs a fixed channel count, height and width");
      // An image past 16384 pixels a side (or 64 channels) is no camera frame: refused
      // before anything is sized from it.
      const int64_t limit = d == 1 ? 64 : 16384;
      if (shape.dim(d).dim_value() > limit)
        g.fail("input '" + image->name() + "' has " + std::to_string(shape.dim(d).dim_value()) + " " +
               (d == 1   ? "channels"
                : d == 2 ? "rows"
                         : "columns") +
               "; at most " + std::to_string(limit) + " are supported");
      dims[d - 1] = static_cast<uint32_t>(shape.dim(d).dim_value());
    }
    if (image == images[0]) std::tie(desc.channels, desc.height, desc.width) = std::tie(dims[0], dims[1], dims[2]);
    else if (dims[0] != desc.channels || dims[1] != desc.height || dims[2] != desc.width)
      g.fail("the two image inputs have different shapes");
  }

  Branch a = walk_arm(g, images[0]->name()), b = walk_arm(g, images[1]->name());
  if (a.concat != b.concat) g.fail("the arms of the two inputs do not meet in one Concat");
  check_same_arms(g, a, b);
  const onnx::NodeProto& concat = g.node(a.concat);
  const int64_t axis = int_attribute(concat, "axis", 0);
  if (concat.input_size() != 2 || (axis != 1 && axis != -1))
    g.fail(concat, "the arms must be joined by a Concat of their two flattened features along axis 1");
  g.mark_used(a.concat);
  desc.features_b_first = concat.input(0) == b.output;
  append_layers(g, a.steps, desc.arm);
  if (desc.arm.empty()) g.fail("the arms have no layers");
  check_flatten_features(g, desc, a);
  check_flatten_features(g, desc, b);
  walk_head(g, concat.output(0), desc.head);
  if (desc.head.empty()) g.fail(concat, "is not followed by a dense layer (Gemm or MatMul)");
  for (const LayerDesc& layer : desc.head) check_finite(g, layer);
  // An op the head does not map ends it early: named first, so a Softmax after a 512-wide
  // layer is reported as the Softmax, not as 512 outputs.
  check_tail(g);
  const auto* last = std::get_if<DenseParams>(&desc.head.back().params);
  if (!last || last->out_features != 7)
    g.fail("the last dense layer '" + desc.head.back().name + "' has " + std::to_string(last ? last->out_features : 0) +
           " outputs; a pose needs 7 (translation, quaternion)");
  read_metadata(g, model, desc);
  try {  // the network whole (shapes, sizes, strides against the input), before anyone tunes or runs it
    check_network(desc);
  } catch (const Error& error) {
    throw ModelError(source + ": " + error.what());
  }
  return desc;
}

}  // namespace

NetworkDesc import_onnx_bytes(std::string_view bytes, const std::string& source) {
  if (bytes.empty()) throw ModelError(source + ": the file is empty");
  onnx::ModelProto model;
  if (!model.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
    throw ModelError(source + ": not an ONNX model (the protobuf does not parse: truncated or corrupt file?)");
  return import_model(model, source);
}

NetworkDesc import_onnx(const std::filesystem::path& file) {
  // A device, a FIFO or /dev/zero would be read until memory runs out: regular files only,
  // and no larger than protobuf can parse. Parsed from the file as it is read, so the
  // file's bytes are never held beside the parsed model.
  const std::string source = file.string();
  std::optional<RegularFile> opened;
  try {
    opened.emplace(file, kMaxModelBytes, "model");
  } catch (const InputError& error) {
    throw ModelError(error.what());
  }
  if (opened->size() == 0) throw ModelError(source + ": the file is empty");
  onnx::ModelProto model;
  google::protobuf::io::FileInputStream stream(opened->descriptor());
  if (!model.ParseFromZeroCopyStream(&stream))
    throw ModelError(source + ": not an ONNX model (the protobuf does not parse: truncated or corrupt file?)" +
                     (stream.GetErrno() ? std::string(" ") + std::strerror(stream.GetErrno()) : std::string()));
  return import_model(model, source);
}

}  // namespace vkservo::network
