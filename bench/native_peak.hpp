#pragma once
// The silicon's own ceiling, measured in the same process with native code on every
// hardware thread: fp32 FMA throughput (AVX-512, AVX2+FMA or plain C++, whichever the
// CPU has) and read bandwidth from memory. A layer's efficiency is stated against these
// as well as against what the Vulkan driver reaches (roofline.hpp).
#include <string>

namespace vkservo::bench {

struct NativePeak {
  double gflops = 0;  // fp32, 2 per FMA
  std::string isa;    // "avx512f", "avx2+fma" or "scalar"
  unsigned threads = 0;
};
NativePeak native_fma_peak(bool allow_avx512 = true);

struct NativeBandwidth {
  double gb_per_s = 0;  // bytes read per second
  unsigned threads = 0;
};
NativeBandwidth native_read_bandwidth();

}  // namespace vkservo::bench
