// libFuzzer: any bytes as an ONNX model file. The importer must answer each with a
// NetworkDesc or a vkservo::Error; anything else (a crash, a sanitizer report, another
// exception, a hang, memory past the limit) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "vkservo/core/error.hpp"
#include "vkservo/network/onnx_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    vkservo::network::import_onnx_bytes(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.onnx");
  } catch (const vkservo::Error&) {
  }
  return 0;
}
