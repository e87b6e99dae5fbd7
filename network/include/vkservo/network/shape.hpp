#pragma once
// Tensor shapes (NCHW) and the views of device memory that layers read and write.
#include <cstdint>
#include <string>

#include "vkservo/runtime/buffer.hpp"

namespace vkservo::network {

struct Shape4 {
  uint32_t n = 1, c = 1, h = 1, w = 1;

  uint64_t elements() const { return uint64_t{n} * c * h * w; }
  uint64_t bytes(uint64_t element_bytes = sizeof(float)) const { return elements() * element_bytes; }
  uint64_t features() const { return uint64_t{c} * h * w; }  // per batch item: what flatten sees
  std::string str() const {
    return std::to_string(n) + "x" + std::to_string(c) + "x" + std::to_string(h) + "x" + std::to_string(w);
  }
  bool operator==(const Shape4&) const = default;
};

// A tensor in device memory. Flatten and concat are views, never copies: [n, c, h, w]
// seen as [n, c*h*w], and two batch items that lie one after the other as one row.
struct TensorView {
  runtime::BufferSlice slice;
  Shape4 shape;
  uint32_t element_bytes = sizeof(float);  // 2: fp16 activations (--precision fp16)
  uint64_t bytes() const { return shape.bytes(element_bytes); }
};

}  // namespace vkservo::network
