#include "vkservo/network/half_float.hpp"

#include <Eigen/Core>
#include <cstring>

namespace vkservo::network {

void store_values(std::span<const float> values, std::byte* destination, uint32_t element_bytes) {
  if (element_bytes == sizeof(float)) {
    std::memcpy(destination, values.data(), values.size_bytes());
    return;
  }
  for (size_t i = 0; i < values.size(); ++i) {
    const uint16_t bits = Eigen::half(values[i]).x;
    std::memcpy(destination + i * sizeof bits, &bits, sizeof bits);
  }
}

void load_values(const std::byte* source, std::span<float> values, uint32_t element_bytes) {
  if (element_bytes == sizeof(float)) {
    std::memcpy(values.data(), source, values.size_bytes());
    return;
  }
  for (size_t i = 0; i < values.size(); ++i) {
    uint16_t bits;
    std::memcpy(&bits, source + i * sizeof bits, sizeof bits);
    values[i] = static_cast<float>(Eigen::numext::bit_cast<Eigen::half>(bits));
  }
}

std::vector<std::byte> to_bytes(std::span<const float> values, uint32_t element_bytes) {
  std::vector<std::byte> bytes(values.size() * element_bytes);
  store_values(values, bytes.data(), element_bytes);
  return bytes;
}

}  // namespace vkservo::network
