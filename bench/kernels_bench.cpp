// Per-kernel benchmark: every layer of the paper's network at its real shape, timed with
// GPU timestamps (manual time = device time of the dispatches), with GFLOP/s for
// compute-bound layers and GB/s of weights for dense layers. The roofline shaders run
// in the same process on the same device. Each op's output is checked against the CPU
// reference before it is timed.
//
//   build/bench/vkservo_bench_kernels --benchmark_repetitions=5 \
//       --benchmark_report_aggregates_only=true --benchmark_out=docs/bench/kernels.json
#include <benchmark/benchmark.h>

#include <iostream>
#include <memory>

#include "op_check.hpp"
#include "roofline.hpp"
#include "vkservo/network/layer_chain.hpp"
#include "vkservo/runtime/context.hpp"

namespace vkservo::bench {
namespace {

runtime::Context& shared_context() {
  static runtime::Context context;
  return context;
}

void time_op(benchmark::State& state, const network::OpCase& op) {
  runtime::Context& context = shared_context();
  const reference::OpData data = reference::random_op_data(op, 1234);
  // Correctness first: a wrong kernel's speed means nothing.
  const reference::OpCheck check = reference::check_op(context, op, data);
  if (check.comparison.max_error > 1e-5) {
    state.SkipWithError(("output differs from the CPU reference: " + check.comparison.str()).c_str());
    return;
  }
  network::LayerChain chain(context, op.input, /*timestamps=*/true);
  chain.add(network::LayerDesc{op.name, op.params, data.weight, data.bias});
  chain.build();
  chain.run(data.input);  // warm-up
  const double flops = chain.layers().front()->flops(op.input);
  const double bytes = static_cast<double>(chain.layers().front()->weight_bytes() + op.input.bytes() +
                                     chain.output_shape().bytes());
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
    const RooflineSample s = measure_peak_flops(shared_context());
    state.SetIterationTime(s.milliseconds * 1e-3);
    flops = s.flops;
  }
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void copy_bandwidth(benchmark::State& state) {
  double bytes = 0;
  for (auto _ : state) {
    const RooflineSample s = measure_copy_bandwidth(shared_context());
    state.SetIterationTime(s.milliseconds * 1e-3);
    bytes = s.bytes;
  }
  state.counters["GB/s"] = benchmark::Counter(bytes * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace
}  // namespace vkservo::bench

int main(int argc, char** argv) {
  using namespace vkservo;
  benchmark::RegisterBenchmark("roofline/peak_fma", bench::peak_flops)->UseManualTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("roofline/copy", bench::copy_bandwidth)->UseManualTime()->Unit(benchmark::kMillisecond);
  for (const network::OpCase& op : network::paper_op_cases(2, 1))
    benchmark::RegisterBenchmark(("paper/" + op.name + "/" + op.input.str()).c_str(),
                                 [op](benchmark::State& state) { bench::time_op(state, op); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::cout << "device: " << bench::shared_context().info().name << "\n";
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
