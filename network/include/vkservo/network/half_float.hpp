#pragma once
// fp32 <-> fp16 (IEEE binary16, round to nearest even; Eigen's conversion) for what the
// device holds as fp16: weights (--precision fp16-weights) and activations (fp16).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace vkservo::network {

inline constexpr float kHalfMax = 65504.0f;  // fp16's largest finite value

// Into or out of raw (mapped or staged) bytes holding `element_bytes`-byte values: 4 copies, 2 converts.
void store_values(std::span<const float> values, std::byte* destination, uint32_t element_bytes);
void load_values(const std::byte* source, std::span<float> values, uint32_t element_bytes);
std::vector<std::byte> to_bytes(std::span<const float> values, uint32_t element_bytes);

}  // namespace vkservo::network
