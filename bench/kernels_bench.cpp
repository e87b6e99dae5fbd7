// Per-kernel benchmark: every layer of the paper's network at its real shape, in every
// kernel variant the device runs (those the tuner chooses from), timed with GPU timestamps (manual time = device time
// of the dispatches), with GFLOP/s for compute-bound layers and GB/s of weights for dense
// layers. In the same process: the driver's roofline (FMA, storage copy, texel read
// shaders on the same device) and the silicon's (native FMA and read bandwidth on every
// hardware thread), so each layer can be stated as a share of both. Each op's output is
// checked against the CPU reference before it is timed. Rows "paper-fp16-weights/..." and
// "paper-fp16/..." time the same layers with fp16 weights (conv, dense) and with fp16
// weights and activations (every layer): --precision's cost or gain per kernel.
//
//   build/bench/vkservo_bench_kernels --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//       --benchmark_out=build/kernels.json --benchmark_out_format=json   (one command)
#include <benchmark/benchmark.h>

#include <iostream>
#include <memory>

#include "native_peak.hpp"
#include "op_check.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/kernel_tuner.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vkservo/network/roofline.hpp"
#include "vkservo/runtime/context.hpp"

namespace vkservo::bench {
namespace {

runtime::Context& shared_context() {
  static runtime::Context context;
  return context;
}

void time_op(benchmark::State& state, const network::OpCase& op, const network::KernelPolicy& policy) {
  runtime::Context& context = shared_context();
  const reference::OpData data = reference::random_op_data(op, 1234);
  // Correctness first: a wrong kernel's speed means nothing. fp16 storage adds its
  // rounding, a few u = 2^-11 (tests/fp16_storage_test.cpp bounds it); a wrong kernel errs by ~1.
  const double tolerance = policy.precision == network::Precision::fp32 ? 1e-5 : 8.0 / 2048;
  reference::OpCheck check;
  try {
    check = reference::check_op(context, op, data, 1, policy);
  } catch (const Error& e) {  // a variant that cannot hold this precision here
    state.SkipWithError(e.what());
    return;
  }
  if (check.comparison.max_error > tolerance) {
    state.SkipWithError(("output differs from the CPU reference: " + check.comparison.str()).c_str());
    return;
  }
  network::LayerChain chain(context, op.input, /*timestamps=*/true, policy);
  chain.add(network::LayerDesc{op.name, op.params, data.weight, data.bias});
  chain.build();
  chain.run(data.input);  // warm-up
  const double flops = chain.layers().front()->flops(op.input);
  const uint32_t element = network::activation_element_bytes(policy.precision);
  const double bytes = static_cast<double>(chain.layers().front()->weight_bytes() + op.input.bytes(element) +
                                           chain.output_shape().bytes(element));
  for (auto _ : state) {
    chain.run(data.input);
    state.SetIterationTime(chain.sequence().total_milliseconds() * 1e-3);
  }
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GB/s"] = benchmark::Counter(bytes * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void peak_flops(benchmark::State& state) {
  double flops = 0;
  for (auto _ : state) {
    const network::RooflineSample s = network::measure_peak_flops(shared_context());
    state.SetIterationTime(s.milliseconds * 1e-3);
    flops = s.flops;
  }
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void bandwidth(benchmark::State& state, network::RooflineSample (*measure)(runtime::Context&)) {
  double bytes = 0;
  for (auto _ : state) {
    const network::RooflineSample s = measure(shared_context());
    state.SetIterationTime(s.milliseconds * 1e-3);
    bytes = s.bytes;
  }
  state.counters["GB/s"] = benchmark::Counter(bytes * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

// Native rows: time = 1 s per GFLOP (or GB) so the rate also reads as a time.
void native_fma(benchmark::State& state, bool avx512) {
  NativePeak peak;
  for (auto _ : state) {
    peak = native_fma_peak(avx512);
    state.SetIterationTime(1.0 / peak.gflops);
  }
  state.SetLabel(peak.isa + ", " + std::to_string(peak.threads) + " threads");
  state.counters["GFLOP/s"] = peak.gflops;
}

// One more dispatch in a recorded sequence: what fusing two layers into one would save.
void dispatch_cost(benchmark::State& state) {
  network::DispatchCost cost;
  for (auto _ : state) {
    cost = network::measure_dispatch_cost(shared_context());
    state.SetIterationTime(cost.wall_us * 1e-6);
  }
  state.counters["device_us"] = cost.device_us;
  state.counters["wall_us"] = cost.wall_us;
  state.counters["wall_us_timestamped"] = cost.wall_us_timestamped;
}

void native_read(benchmark::State& state) {
  NativeBandwidth read;
  for (auto _ : state) {
    read = native_read_bandwidth();
    state.SetIterationTime(1.0 / read.gb_per_s);
  }
  state.SetLabel(std::to_string(read.threads) + " threads");
  state.counters["GB/s"] = read.gb_per_s;
}

}  // namespace
}  // namespace vkservo::bench

int main(int argc, char** argv) {
  using namespace vkservo;
  auto* runtime_copy = &network::measure_copy_bandwidth;
  auto* texel_read = &network::measure_texel_read_bandwidth;
  benchmark::RegisterBenchmark("roofline/peak_fma", bench::peak_flops)->UseManualTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("roofline/copy", bench::bandwidth, runtime_copy)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("roofline/texel_read", bench::bandwidth, texel_read)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("roofline/dispatch", bench::dispatch_cost)
      ->UseManualTime()
      ->Iterations(3)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("native/fma_avx2", bench::native_fma, false)->UseManualTime()->Iterations(3);
  if (__builtin_cpu_supports("avx512f"))
    benchmark::RegisterBenchmark("native/fma_avx512", bench::native_fma, true)->UseManualTime()->Iterations(3);
  benchmark::RegisterBenchmark("native/read", bench::native_read)->UseManualTime()->Iterations(3);
  const runtime::DeviceInfo& device = bench::shared_context().info();
  using network::Precision;
  for (Precision precision : {Precision::fp32, Precision::fp16_weights, Precision::fp16})
    for (const network::OpCase& op : network::paper_op_cases(2, 1)) {
      const bool weights = std::holds_alternative<network::Conv2dParams>(op.params) ||
                           std::holds_alternative<network::DenseParams>(op.params);
      if (precision == Precision::fp16_weights && !weights) continue;
      const std::string group =
          precision == Precision::fp32 ? "paper" : "paper-" + std::string(network::name(precision));
      for (auto [variant, policy] : network::KernelTuner::variants(op, device)) {
        policy.precision = precision;
        benchmark::RegisterBenchmark(
            (group + "/" + op.name + "/" + variant + "/" + op.input.str()).c_str(),
            [op, policy = policy](benchmark::State& state) { bench::time_op(state, op, policy); })
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.5);
      }
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::cout << "device: " << device.name << " (" << device.driver << ")\n";
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
