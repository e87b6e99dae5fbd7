#include "vkservo/network/roofline.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "vkservo/network/kernel_shader.hpp"
#include "vkservo/runtime/buffer.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/descriptor_arena.hpp"
#include "vkservo/runtime/pipeline.hpp"
#include "vkservo/runtime/sequence.hpp"
#include "vkservo/runtime/transfer.hpp"

namespace vkservo::network {
namespace {
constexpr uint32_t kLocal = 1024;  // where the device takes it: the fewest workgroups to schedule
constexpr uint32_t kIterations = 2048;
constexpr uint32_t kInvocations = 1 << 16;
constexpr uint64_t kCopyBytes = 64ull << 20;
// The largest power of two up to kLocal that the device's workgroup limits take.
uint32_t local_size(const runtime::DeviceInfo& info) {
  uint32_t local = kLocal;
  while (local > 1 && (local > info.max_compute_workgroup_invocations || local > info.max_compute_workgroup_size[0]))
    local /= 2;
  return local;
}
}  // namespace

RooflineSample measure_peak_flops(runtime::Context& context) {
  const uint32_t local = local_size(context.info());
  const auto& pipeline =
      context.pipeline({kernel_shader(shaders::ShaderId::roofline_fma), {local, 1, 1}, {{"ITERATIONS", kIterations}}});
  runtime::Buffer out(context, uint64_t{kInvocations} * 16, runtime::MemoryUse::device, "fma out");
  runtime::DescriptorArena arena(context, 1, 1);
  const runtime::BufferSlice bindings[] = {runtime::BufferSlice::whole(out)};
  runtime::Sequence sequence(context, true);
  sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), std::span<const std::byte>{},
                    {kInvocations / local, 1, 1}, {}, {bindings[0]}, "peak fma");
  sequence.run();
  sequence.run();
  return {sequence.total_milliseconds(), double{kInvocations} * kIterations * 8 * 4 * 2, 0};
}

RooflineSample measure_copy_bandwidth(runtime::Context& context) {
  const uint32_t local = local_size(context.info());
  const auto& pipeline = context.pipeline({kernel_shader(shaders::ShaderId::roofline_copy), {local, 1, 1}, {}});
  runtime::Buffer in(context, kCopyBytes, runtime::MemoryUse::device, "copy in");
  runtime::Buffer out(context, kCopyBytes, runtime::MemoryUse::device, "copy out");
  runtime::DescriptorArena arena(context, 1, 2);
  const runtime::BufferSlice bindings[] = {runtime::BufferSlice::whole(in), runtime::BufferSlice::whole(out)};
  runtime::Sequence sequence(context, true);
  const uint32_t count = static_cast<uint32_t>(kCopyBytes / 16);
  sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), runtime::PushConstants(pipeline).set("count", count),
                    runtime::linear_grid(count, local, context.info()), {bindings[0]}, {bindings[1]}, "copy");
  sequence.run();  // first touch of fresh memory is not bandwidth
  sequence.run();
  return {sequence.total_milliseconds(), 0, 2.0 * kCopyBytes};
}

RooflineSample measure_texel_read_bandwidth(runtime::Context& context) {
  const uint32_t local = local_size(context.info());
  constexpr uint32_t kTexelsPerInvocation = 64;
  const uint32_t invocations = static_cast<uint32_t>(kCopyBytes / 16 / kTexelsPerInvocation);
  const auto& pipeline = context.pipeline({kernel_shader(shaders::ShaderId::roofline_texel),
                                           {local, 1, 1},
                                           {{"TEXELS", kTexelsPerInvocation}},
                                           {VK_FORMAT_R32G32B32A32_SFLOAT}});
  runtime::Buffer in(context, kCopyBytes, runtime::MemoryUse::device, "texel in");
  runtime::Buffer out(context, uint64_t{invocations} * 16, runtime::MemoryUse::device, "texel sums");
  runtime::DescriptorArena arena(context, 1, 2);
  const runtime::BufferSlice bindings[] = {runtime::BufferSlice::whole(in), runtime::BufferSlice::whole(out)};
  runtime::Sequence sequence(context, true);
  sequence.dispatch(pipeline, arena.allocate(pipeline, bindings), std::span<const std::byte>{},
                    {invocations / local, 1, 1}, {bindings[0]}, {bindings[1]}, "texel read");
  sequence.run();  // first touch of fresh memory is not bandwidth
  sequence.run();
  return {sequence.total_milliseconds(), 0, double(kCopyBytes)};
}

DispatchCost measure_dispatch_cost(runtime::Context& context) {
  const auto& pipeline = context.pipeline({kernel_shader(shaders::ShaderId::roofline_copy), {16, 1, 1}, {}});
  runtime::Buffer in(context, 256, runtime::MemoryUse::device, "dispatch in");
  runtime::Buffer out(context, 256, runtime::MemoryUse::device, "dispatch out");
  runtime::DescriptorArena arena(context, 2 * kDispatchCount, 4 * kDispatchCount);
  const runtime::BufferSlice bindings[] = {runtime::BufferSlice::whole(in), runtime::BufferSlice::whole(out)};
  // Timed twice: with timestamps around each dispatch (as `vkservo tune` and the per-layer
  // tables see them) and without (as a servo loop runs).
  auto record = [&](bool timestamps) {
    auto sequence = std::make_unique<runtime::Sequence>(context, timestamps);
    for (uint32_t i = 0; i < kDispatchCount; ++i)  // each writes what the next overwrites: a barrier between
      sequence->dispatch(pipeline, arena.allocate(pipeline, bindings),
                         runtime::PushConstants(pipeline).set("count", 16u), {1, 1, 1}, {bindings[0]}, {bindings[1]},
                         "dispatch");
    sequence->finish();
    sequence->run();  // the driver's first-run work is not the steady cost
    return sequence;
  };
  auto median_wall_us = [](runtime::Sequence& sequence) {
    std::vector<double> wall;
    for (int run = 0; run < 9; ++run) {
      const auto start = std::chrono::steady_clock::now();
      sequence.run();
      wall.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(wall.begin(), wall.end());
    return wall[wall.size() / 2] / kDispatchCount;
  };
  const auto timed = record(true), plain = record(false);
  DispatchCost cost;
  cost.wall_us_timestamped = median_wall_us(*timed);
  cost.device_us = timed->total_milliseconds() * 1e3 / kDispatchCount;
  cost.wall_us = median_wall_us(*plain);
  return cost;
}

Roofline Roofline::measure(runtime::Context& context) {
  const RooflineSample fma = measure_peak_flops(context);
  const RooflineSample copy = measure_copy_bandwidth(context);
  const RooflineSample texel = measure_texel_read_bandwidth(context);
  Roofline roofline;
  roofline.gflops = fma.flops / fma.milliseconds * 1e-6;
  roofline.gb_per_s = std::max(copy.bytes / copy.milliseconds, texel.bytes / texel.milliseconds) * 1e-6;
  return roofline;
}

double Roofline::share(const OpCase& op, double milliseconds) const {
  if (gflops <= 0 || gb_per_s <= 0 || milliseconds <= 0) return 0;
  const double least_ms = std::max(op_flops(op) / gflops, static_cast<double>(op_bytes(op)) / gb_per_s) * 1e-6;
  return least_ms / milliseconds;
}

}  // namespace vkservo::network
