#include "vkservo/network/op_case.hpp"

#include <algorithm>

#include "vkservo/network/window_size.hpp"

namespace vkservo::network {

std::vector<OpCase> paper_op_cases(uint32_t arm_batch, uint32_t head_batch) {
  const uint32_t n = arm_batch;
  auto conv = [](uint32_t out, uint32_t k, uint32_t stride, uint32_t pad, uint32_t groups) {
    return square_conv(out, k, stride, pad, groups, true);
  };
  const MaxPool2dParams pool = square_pool(3, 2, true);  // Caffe rounds up; at these sizes floor gives the same
  const LrnParams lrn{5, 1e-4f, 0.75f, 1.0f};
  auto dense = [](uint32_t out, bool relu) { return DenseParams{out, relu}; };
  const uint32_t h = head_batch;
  return {
      {"conv1", {n, 3, 227, 227}, conv(96, 11, 4, 0, 1)},
      {"lrn1", {n, 96, 55, 55}, lrn},
      {"pool1", {n, 96, 55, 55}, pool},
      {"conv2", {n, 96, 27, 27}, conv(256, 5, 1, 2, 2)},
      {"lrn2", {n, 256, 27, 27}, lrn},
      {"pool2", {n, 256, 27, 27}, pool},
      {"conv3", {n, 256, 13, 13}, conv(384, 3, 1, 1, 1)},
      {"conv4", {n, 384, 13, 13}, conv(384, 3, 1, 1, 2)},
      {"conv5", {n, 384, 13, 13}, conv(256, 3, 1, 1, 2)},
      {"pool5", {n, 256, 13, 13}, pool},
      {"reduce", {n, 256, 6, 6}, conv(96, 1, 1, 0, 1)},
      {"fc6", {h, 2 * 96 * 6 * 6, 1, 1}, dense(4096, true)},
      {"fc7", {h, 4096, 1, 1}, dense(4096, true)},
      {"fc8", {h, 4096, 1, 1}, dense(2048, true)},
      {"fc9", {h, 2048, 1, 1}, dense(1024, true)},
      {"fc10", {h, 1024, 1, 1}, dense(512, true)},
      {"fc11", {h, 512, 1, 1}, dense(256, true)},
      {"fc12", {h, 256, 1, 1}, dense(128, true)},
      {"pose", {h, 128, 1, 1}, dense(7, false)},
  };
}

std::string op_kind(const OpParams& params) {
  struct {
    std::string operator()(const Conv2dParams&) const { return "Conv2d"; }
    std::string operator()(const MaxPool2dParams&) const { return "MaxPool2d"; }
    std::string operator()(const LrnParams&) const { return "LRN"; }
    std::string operator()(const DenseParams&) const { return "Dense"; }
  } visitor;
  return std::visit(visitor, params);
}

Shape4 output_shape(const OpParams& params, const Shape4& in) {
  struct {
    const Shape4& in;
    Shape4 operator()(const Conv2dParams& p) const {
      return {in.n, p.out_channels,
              window_output_size(in.h, p.kernel_h, p.stride_h, p.pad_top, p.pad_bottom, p.dilation_h, false),
              window_output_size(in.w, p.kernel_w, p.stride_w, p.pad_left, p.pad_right, p.dilation_w, false)};
    }
    Shape4 operator()(const MaxPool2dParams& p) const {
      return {in.n, in.c, window_output_size(in.h, p.kernel_h, p.stride_h, p.pad_top, p.pad_bottom, 1, p.ceil_mode),
              window_output_size(in.w, p.kernel_w, p.stride_w, p.pad_left, p.pad_right, 1, p.ceil_mode)};
    }
    Shape4 operator()(const LrnParams&) const { return in; }
    Shape4 operator()(const DenseParams& p) const { return {in.n, p.out_features, 1, 1}; }
  } visitor{in};
  return std::visit(visitor, params);
}

namespace {

uint64_t weight_count(const OpCase& op) {
  if (const auto* c = std::get_if<Conv2dParams>(&op.params))
    return uint64_t{c->out_channels} * (op.input.c / std::max(c->groups, 1u)) * c->kernel_h * c->kernel_w;
  if (const auto* d = std::get_if<DenseParams>(&op.params)) return uint64_t{d->out_features} * op.input.features();
  return 0;
}

}  // namespace

double op_flops(const OpCase& op) {
  const Shape4 out = output_shape(op.params, op.input);
  if (const auto* c = std::get_if<Conv2dParams>(&op.params))
    return 2.0 * double(out.elements()) * (op.input.c / std::max(c->groups, 1u)) * c->kernel_h * c->kernel_w;
  if (std::holds_alternative<DenseParams>(op.params)) return 2.0 * double(op.input.features()) * double(out.elements());
  return 0;
}

uint64_t op_bytes(const OpCase& op) {
  return op.input.bytes() + output_shape(op.params, op.input).bytes() + weight_count(op) * sizeof(float);
}

}  // namespace vkservo::network
