// End-to-end: one image pair, one servo iteration with the cached reference (at each
// --precision: fp32, fp16-weights, fp16; at fp32 also with no layer fused), and a cold start (context + program)
// with and without the pipeline cache, all on the same model; OpenCV DNN on the same ONNX
// file in the same process as the peer.
//
//   /usr/bin/python3 tools/export_onnx.py --arch paper --out build/paper_random.onnx
//   VKSERVO_BENCH_MODEL=build/paper_random.onnx build/bench/vkservo_bench_end_to_end
//       --benchmark_repetitions=3 --benchmark_report_aggregates_only=true   (one command)
// Without VKSERVO_BENCH_MODEL the built-in paper network (random weights) is used and the
// OpenCV rows are skipped.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/dnn.hpp>
#include <random>

#include "vkservo/core/error.hpp"
#include "vkservo/network/onnx_import.hpp"
#include "vkservo/network/siamese_program.hpp"
#include "vkservo/runtime/context.hpp"

namespace vkservo::bench {
namespace {

const char* model_path() { return std::getenv("VKSERVO_BENCH_MODEL"); }

network::NetworkDesc load() { return model_path() ? network::import_onnx(model_path()) : network::paper_network(1.0f); }

std::vector<float> random_image(const network::NetworkDesc& desc, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(-100, 100);
  std::vector<float> v(desc.image_shape().elements());
  for (float& x : v) x = dist(rng);
  return v;
}

// A program's setting: its precision, and whether layers are fused (the unfused rows
// measure what fusion saves, in the same run).
struct Setting {
  network::Precision precision = network::Precision::fp32;
  bool fused = true;
  auto operator<=>(const Setting&) const = default;
};

network::KernelPolicy policy_for(Setting setting) {
  network::KernelPolicy policy = network::KernelPolicy::from_environment();
  policy.precision = setting.precision;
  policy.fuse_layers = policy.fuse_layers && setting.fused;
  return policy;
}

// The program as a servo loop runs it (no timestamps: on lavapipe a timestamp pair costs
// ~60-100 us a command, bench roofline/dispatch), timed by the clock; and one with
// timestamps, run once after, for the device time the counters report.
struct Programs {
  std::unique_ptr<network::SiameseProgram> deployed, timed;
};

struct Shared {
  runtime::Context context;
  network::NetworkDesc desc = load();
  std::vector<float> a = random_image(desc, 1), b = random_image(desc, 2);
  // Made on first use; null where the device cannot hold that precision (the row says so).
  std::map<Setting, Programs> programs;
  Programs* at(Setting setting) {
    auto [it, added] = programs.try_emplace(setting);
    if (added) {
      try {
        it->second.deployed = std::make_unique<network::SiameseProgram>(context, desc, false, policy_for(setting));
        it->second.timed = std::make_unique<network::SiameseProgram>(context, desc, true, policy_for(setting));
      } catch (const ShaderError&) {
        it->second = {};
      }
    }
    return it->second.deployed ? &it->second : nullptr;
  }
};
Shared& shared() {
  static Shared s;
  return s;
}

void pair(benchmark::State& state, Setting setting) {
  Programs* programs = shared().at(setting);
  if (!programs) return state.SkipWithError("this device cannot run this precision (vkservo devices)");
  for (auto _ : state) benchmark::DoNotOptimize(programs->deployed->run_pair(shared().a, shared().b));
  programs->timed->run_pair(shared().a, shared().b);
  state.counters["device_ms"] = programs->timed->pair_sequence().total_milliseconds();
  state.counters["weight_MiB"] = static_cast<double>(programs->deployed->report().weight_bytes) / (1 << 20);
}

void cached_iteration(benchmark::State& state, Setting setting) {
  Programs* programs = shared().at(setting);
  if (!programs) return state.SkipWithError("this device cannot run this precision (vkservo devices)");
  programs->deployed->encode_reference(shared().a);
  for (auto _ : state) benchmark::DoNotOptimize(programs->deployed->estimate(shared().b));
  programs->timed->encode_reference(shared().a);
  programs->timed->estimate(shared().b);
  state.counters["device_ms"] = programs->timed->estimate_sequence().total_milliseconds();
}

// The fusions' saving, measured in turn: each iteration runs the unfused program's servo
// iteration, then the fused one's, so both meet the same noise (a shared machine drifts by
// more than the saving between two rows run a minute apart). Counters: each one's median.
void fusion_in_turn(benchmark::State& state) {
  Programs* fused = shared().at({network::Precision::fp32, true});
  Programs* unfused = shared().at({network::Precision::fp32, false});
  if (!fused || !unfused) return state.SkipWithError("this device cannot run fp32");
  fused->deployed->encode_reference(shared().a);
  unfused->deployed->encode_reference(shared().a);
  std::vector<double> with, without;
  using clock = std::chrono::steady_clock;
  for (auto _ : state) {
    const auto start = clock::now();
    benchmark::DoNotOptimize(unfused->deployed->estimate(shared().b));
    const auto middle = clock::now();
    benchmark::DoNotOptimize(fused->deployed->estimate(shared().b));
    without.push_back(std::chrono::duration<double, std::milli>(middle - start).count());
    with.push_back(std::chrono::duration<double, std::milli>(clock::now() - middle).count());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  state.counters["unfused_ms"] = median(without);
  state.counters["fused_ms"] = median(with);
}

void cold_start(benchmark::State& state, bool cache) {
  const network::NetworkDesc desc = load();
  const auto dir = std::filesystem::temp_directory_path() / "vkservo-bench-cache";
  std::filesystem::remove_all(dir);
  runtime::ContextOptions options = runtime::ContextOptions::from_environment();
  options.pipeline_cache_dir = cache ? dir : std::filesystem::path();
  if (cache) {  // warm the cache once
    runtime::Context context(options);
    network::SiameseProgram program(context, desc);
  }
  for (auto _ : state) {
    runtime::Context context(options);
    network::SiameseProgram program(context, desc);
  }
  std::filesystem::remove_all(dir);
}

void opencv_pair(benchmark::State& state) {
  if (!model_path()) {
    state.SkipWithError("set VKSERVO_BENCH_MODEL to an ONNX file to compare with OpenCV DNN");
    return;
  }
  Shared& s = shared();
  cv::dnn::Net net = cv::dnn::readNetFromONNX(model_path());
  const int shape[] = {1, int(s.desc.channels), int(s.desc.height), int(s.desc.width)};
  for (auto _ : state) {
    net.setInput(cv::Mat(4, shape, CV_32F, s.a.data()), "image_a");
    net.setInput(cv::Mat(4, shape, CV_32F, s.b.data()), "image_b");
    benchmark::DoNotOptimize(net.forward());
  }
}

}  // namespace
}  // namespace vkservo::bench

int main(int argc, char** argv) {
  using namespace vkservo::bench;
  using vkservo::network::Precision;
  const Setting settings[] = {
      {Precision::fp32, true}, {Precision::fp32, false}, {Precision::fp16_weights, true}, {Precision::fp16, true}};
  for (const Setting setting : settings) {
    const std::string suffix =
        (setting.precision == Precision::fp32 ? "" : "_" + std::string(vkservo::network::name(setting.precision))) +
        (setting.fused ? "" : "_unfused");
    benchmark::RegisterBenchmark(("end_to_end/pair" + suffix).c_str(), pair, setting)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("end_to_end/servo_iteration_cached_reference" + suffix).c_str(), cached_iteration,
                                 setting)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark("end_to_end/fusion_in_turn", fusion_in_turn)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->MinTime(2.0);
  benchmark::RegisterBenchmark("end_to_end/opencv_dnn_pair", opencv_pair)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("cold_start/pipeline_cache", [](benchmark::State& s) { cold_start(s, true); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("cold_start/no_pipeline_cache", [](benchmark::State& s) { cold_start(s, false); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::cout << "device: " << shared().context.info().name
            << ", model: " << (model_path() ? model_path() : "built-in paper network (random weights)") << "\n";
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
