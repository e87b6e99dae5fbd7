#include "vkservo/network/window_size.hpp"

#include <cstdint>

namespace vkservo::network {

uint32_t window_output_size(uint32_t input, uint32_t kernel, uint32_t stride, uint32_t pad_begin, uint32_t pad_end,
                            uint32_t dilation, bool ceil_mode) {
  const int64_t span = int64_t{dilation} * (kernel - 1) + 1;
  const int64_t room = int64_t{input} + pad_begin + pad_end - span;
  if (room < 0 || stride == 0) return 0;
  int64_t out = (ceil_mode ? (room + stride - 1) / stride : room / stride) + 1;
  if (ceil_mode && (out - 1) * stride >= int64_t{input} + pad_begin) --out;
  return static_cast<uint32_t>(out);
}

}  // namespace vkservo::network
