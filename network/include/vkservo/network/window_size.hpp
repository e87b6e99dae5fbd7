#pragma once
#include <cstdint>

namespace vkservo::network {

// Output size of a convolution or pooling window along one axis, as ONNX defines it
// (floor); ceil mode as PyTorch: the last window must start inside the input or the
// leading padding. Returns 0 when the window does not fit.
uint32_t window_output_size(uint32_t input, uint32_t kernel, uint32_t stride, uint32_t pad_begin, uint32_t pad_end,
                            uint32_t dilation, bool ceil_mode);

}  // namespace vkservo::network
