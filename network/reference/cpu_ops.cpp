#include "cpu_ops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vkservo::reference {
namespace {

// Smallest scale an element is compared against: an exact zero must stay (almost) zero.
constexpr double kScaleFloor = 1e-30;

Result make_result(const Shape4& shape) {
  Result r{shape, std::vector<double>(shape.elements()), std::vector<double>(shape.elements())};
  return r;
}

uint32_t pooled_size(int64_t in, int64_t kernel, int64_t stride, int64_t pad_begin, int64_t pad_end, bool ceil_mode) {
  const int64_t padded = in + pad_begin + pad_end;
  if (padded < kernel) return 0;
  int64_t out = ceil_mode ? (padded - kernel + stride - 1) / stride + 1 : (padded - kernel) / stride + 1;
  // PyTorch: a window that starts in the trailing padding is dropped.
  if (ceil_mode && (out - 1) * stride >= in + pad_begin) --out;
  return static_cast<uint32_t>(out);
}

}  // namespace

std::vector<float> Result::as_float() const { return {value.begin(), value.end()}; }

Result conv2d(const Shape4& in, std::span<const float> x, const network::Conv2dParams& p, std::span<const float> weight,
              std::span<const float> bias) {
  const int64_t cin_g = in.c / p.groups, cout_g = p.out_channels / p.groups;
  const int64_t kh_span = int64_t{p.dilation_h} * (p.kernel_h - 1) + 1;
  const int64_t kw_span = int64_t{p.dilation_w} * (p.kernel_w - 1) + 1;
  const int64_t oh = (int64_t{in.h} + p.pad_top + p.pad_bottom - kh_span) / p.stride_h + 1;
  const int64_t ow = (int64_t{in.w} + p.pad_left + p.pad_right - kw_span) / p.stride_w + 1;
  if (oh <= 0 || ow <= 0) throw std::invalid_argument("reference conv2d: kernel does not fit");
  if (weight.size() != static_cast<size_t>(p.out_channels * cin_g * p.kernel_h * p.kernel_w))
    throw std::invalid_argument("reference conv2d: weight size");
  Result r = make_result({in.n, p.out_channels, static_cast<uint32_t>(oh), static_cast<uint32_t>(ow)});
  size_t o = 0;
  for (int64_t n = 0; n < in.n; ++n)
    for (int64_t oc = 0; oc < p.out_channels; ++oc) {
      const int64_t g = oc / cout_g;
      for (int64_t y = 0; y < oh; ++y)
        for (int64_t xo = 0; xo < ow; ++xo, ++o) {
          double sum = bias.empty() ? 0.0 : bias[oc];
          double magnitude = std::abs(sum);
          for (int64_t ic = 0; ic < cin_g; ++ic)
            for (int64_t ky = 0; ky < p.kernel_h; ++ky) {
              const int64_t iy = y * p.stride_h - p.pad_top + ky * p.dilation_h;
              if (iy < 0 || iy >= in.h) continue;
              for (int64_t kx = 0; kx < p.kernel_w; ++kx) {
                const int64_t ix = xo * p.stride_w - p.pad_left + kx * p.dilation_w;
                if (ix < 0 || ix >= in.w) continue;
                const double term = double{x[((n * in.c + g * cin_g + ic) * in.h + iy) * in.w + ix]} *
                                    weight[((oc * cin_g + ic) * p.kernel_h + ky) * p.kernel_w + kx];
                sum += term;
                magnitude += std::abs(term);
              }
            }
          r.value[o] = p.relu ? std::max(sum, 0.0) : sum;
          r.scale[o] = std::max(magnitude, kScaleFloor);
        }
    }
  return r;
}

Result maxpool2d(const Shape4& in, std::span<const float> x, const network::MaxPool2dParams& p) {
  const uint32_t oh = pooled_size(in.h, p.kernel_h, p.stride_h, p.pad_top, p.pad_bottom, p.ceil_mode);
  const uint32_t ow = pooled_size(in.w, p.kernel_w, p.stride_w, p.pad_left, p.pad_right, p.ceil_mode);
  if (oh == 0 || ow == 0) throw std::invalid_argument("reference maxpool2d: window does not fit");
  Result r = make_result({in.n, in.c, oh, ow});
  size_t o = 0;
  for (int64_t plane = 0; plane < int64_t{in.n} * in.c; ++plane)
    for (int64_t y = 0; y < oh; ++y)
      for (int64_t xo = 0; xo < ow; ++xo, ++o) {
        double best = -std::numeric_limits<double>::infinity();
        for (int64_t ky = 0; ky < p.kernel_h; ++ky)
          for (int64_t kx = 0; kx < p.kernel_w; ++kx) {
            const int64_t iy = y * p.stride_h - p.pad_top + ky, ix = xo * p.stride_w - p.pad_left + kx;
            if (iy >= 0 && iy < in.h && ix >= 0 && ix < in.w)
              best = std::max(best, double{x[(plane * in.h + iy) * in.w + ix]});
          }
        r.value[o] = best;
        r.scale[o] = std::max(std::abs(best), kScaleFloor);
      }
  return r;
}

Result lrn(const Shape4& in, std::span<const float> x, const network::LrnParams& p) {
  Result r = make_result(in);
  const int64_t plane = int64_t{in.h} * in.w;
  const int64_t before = (p.size - 1) / 2, after = p.size / 2;  // floor and ceil of (size-1)/2
  for (int64_t n = 0; n < in.n; ++n)
    for (int64_t c = 0; c < in.c; ++c)
      for (int64_t i = 0; i < plane; ++i) {
        double sum = 0;
        for (int64_t k = std::max<int64_t>(0, c - before); k <= std::min<int64_t>(in.c - 1, c + after); ++k) {
          const double v = x[(n * in.c + k) * plane + i];
          sum += v * v;
        }
        const size_t o = static_cast<size_t>((n * in.c + c) * plane + i);
        const double y = x[o] / std::pow(double{p.bias} + double{p.alpha} / p.size * sum, double{p.beta});
        r.value[o] = y;
        r.scale[o] = std::max(std::abs(y), kScaleFloor);
      }
  return r;
}

Result dense(const Shape4& in, std::span<const float> x, const network::DenseParams& p, std::span<const float> weight,
             std::span<const float> bias) {
  const uint64_t features = in.features();
  if (weight.size() != features * p.out_features) throw std::invalid_argument("reference dense: weight size");
  Result r = make_result({in.n, p.out_features, 1, 1});
  for (uint64_t n = 0; n < in.n; ++n)
    for (uint64_t o = 0; o < p.out_features; ++o) {
      double sum = bias.empty() ? 0.0 : bias[o];
      double magnitude = std::abs(sum);
      const float* row = weight.data() + o * features;
      const float* input = x.data() + n * features;
      for (uint64_t i = 0; i < features; ++i) {
        const double term = double{row[i]} * input[i];
        sum += term;
        magnitude += std::abs(term);
      }
      r.value[n * p.out_features + o] = p.relu ? std::max(sum, 0.0) : sum;
      r.scale[n * p.out_features + o] = std::max(magnitude, kScaleFloor);
    }
  return r;
}

Comparison compare(const Result& expected, std::span<const float> got) {
  Comparison c;
  if (got.size() != expected.value.size()) {
    c.same_size = false;
    c.max_error = std::numeric_limits<double>::infinity();
    return c;
  }
  for (size_t i = 0; i < got.size(); ++i) {
    double error = std::abs(double{got[i]} - expected.value[i]) / expected.scale[i];
    if (std::isnan(error)) error = std::numeric_limits<double>::infinity();
    if (i == 0 || error > c.max_error) {
      c.max_error = error;
      c.worst = i;
      c.worst_got = got[i];
      c.worst_expected = expected.value[i];
    }
  }
  return c;
}

std::string Comparison::str() const {
  std::ostringstream out;
  if (!same_size) return "output size differs from the reference";
  out << "max relative error " << max_error << " at element " << worst << " (got " << worst_got << ", expected "
      << worst_expected << ")";
  return out.str();
}

}  // namespace vkservo::reference
