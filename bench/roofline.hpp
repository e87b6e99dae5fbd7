#pragma once
// The device's own ceiling, measured with the same runtime: peak fp32 FMA throughput,
// device-memory copy bandwidth and texel-buffer read bandwidth.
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
// Bytes read through an RGBA32F texel buffer (as the texel kernels read their operands).
RooflineSample measure_texel_read_bandwidth(runtime::Context& context);

}  // namespace vkservo::bench
