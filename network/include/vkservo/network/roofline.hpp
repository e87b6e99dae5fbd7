#pragma once
// The device's own ceiling, measured with the same runtime: peak fp32 FMA throughput,
// device-memory copy bandwidth and texel-buffer read bandwidth. `vkservo tune` states each
// layer as a share of it; the kernel bench prints it beside the hardware's native peaks.
#include "vkservo/network/op_case.hpp"

namespace vkservo::runtime {
class Context;
}

namespace vkservo::network {

struct RooflineSample {
  double milliseconds = 0;
  double flops = 0;  // arithmetic done (FMA shader)
  double bytes = 0;  // bytes read + written (copy shader)
};

RooflineSample measure_peak_flops(runtime::Context& context);
RooflineSample measure_copy_bandwidth(runtime::Context& context);
// Bytes read through an RGBA32F texel buffer (as the texel kernels read their operands).
RooflineSample measure_texel_read_bandwidth(runtime::Context& context);

// What one more dispatch costs: kDispatchCount dispatches of one tiny workgroup each, one
// after the other with a barrier between (as the program records its layers), per dispatch:
// the wall time of a submission without timestamps (as a servo loop runs), and with a
// timestamp pair around each dispatch its wall and device time.
inline constexpr uint32_t kDispatchCount = 64;
struct DispatchCost {
  double wall_us = 0, wall_us_timestamped = 0, device_us = 0;
};
DispatchCost measure_dispatch_cost(runtime::Context& context);

// The two ceilings of the roofline model: arithmetic and the faster way of reading memory.
struct Roofline {
  double gflops = 0;
  double gb_per_s = 0;
  static Roofline measure(runtime::Context& context);
  // The least time `op` could take under both ceilings, as a share of `milliseconds`
  // (1: at the roofline); 0 when the roofline is unknown.
  double share(const OpCase& op, double milliseconds) const;
};

}  // namespace vkservo::network
