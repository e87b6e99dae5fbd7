#pragma once
// The device's own ceiling, measured with the same runtime: peak fp32 FMA throughput
// and device-memory copy bandwidth.
namespace vkservo::runtime {
class Context;
}

namespace vkservo::bench {

struct RooflineSample {
  double milliseconds = 0;
  double flops = 0;  // arithmetic done (FMA shader)
  double bytes = 0;  // bytes read + written (copy shader)
};

RooflineSample measure_peak_flops(runtime::Context& context);
RooflineSample measure_copy_bandwidth(runtime::Context& context);

}  // namespace vkservo::bench
