// libFuzzer: any text as a dataset's labels.csv (samples and the camera in its header).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "vkservo/core/error.hpp"
#include "vkservo/servo/sim/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    vkservo::servo::sim::parse_labels(text, "fuzz/labels.csv");
  } catch (const vkservo::Error&) {
  }
  try {
    vkservo::servo::sim::parse_dataset_camera(text, "fuzz/labels.csv");
  } catch (const vkservo::Error&) {
  }
  return 0;
}
