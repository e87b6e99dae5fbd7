// What --precision fp16-weights costs in accuracy and saves in memory, on a model and the
// held-out test samples of `vkservo dataset` directories: every ordered pair of the first
// n test samples per connector (as `vkservo eval` runs the single shot, one order, the
// paper's way), estimated by the same model held at fp32 and at fp16 weights in one
// process. Prints per axis each precision's mean error against the labels and how far
// fp16 moves the estimate (median, 99th percentile, largest), then the device memory.
//
//   build/bench/vkservo_bench_precision models/paper-w025.onnx build/lit1k [pairs per connector, default 2500]
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "vkservo/core/error.hpp"
#include "vkservo/core/pose.hpp"
#include "vkservo/estimator/network_estimator.hpp"
#include "vkservo/network/onnx_import.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/servo/sim/dataset.hpp"

namespace {

using vkservo::AxisErrors;
using vkservo::Pose;
using Axes = std::array<double, 6>;

Axes axes(const AxisErrors& e) { return {e.x_mm, e.y_mm, e.z_mm, e.roll_deg, e.pitch_deg, e.yaw_deg}; }

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

int run(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: " << argv[0] << " MODEL.onnx DATA_DIR [PAIRS_PER_CONNECTOR]\n";
    return 2;
  }
  const std::string model = argv[1];
  const std::filesystem::path data = argv[2];
  const int max_pairs = argc > 3 ? std::stoi(argv[3]) : 2500;
  vkservo::runtime::Context context;
  vkservo::network::KernelPolicy policy = vkservo::network::KernelPolicy::from_environment();
  policy.precision = vkservo::network::Precision::fp32;
  vkservo::NetworkEstimator full(context, vkservo::network::import_onnx(model), false, policy);
  policy.precision = vkservo::network::Precision::fp16_weights;
  vkservo::NetworkEstimator half(context, vkservo::network::import_onnx(model), false, policy);
  const vkservo::LabelConvention convention = full.convention();

  Axes error_full{}, error_half{};
  std::array<std::vector<double>, 6> moves;
  std::vector<std::filesystem::path> connectors;
  for (const auto& entry : std::filesystem::directory_iterator(data))
    if (std::filesystem::exists(entry.path() / "labels.csv")) connectors.push_back(entry.path());
  std::sort(connectors.begin(), connectors.end());
  if (connectors.empty()) throw vkservo::InputError(data.string() + " holds no dataset directories (labels.csv)");
  size_t pairs = 0;
  for (const auto& dir : connectors) {
    std::vector<vkservo::servo::sim::Sample> test;
    for (const auto& s : vkservo::servo::sim::read_labels(dir))
      if (s.split == "test") test.push_back(s);
    const int n = std::min<int>(static_cast<int>(test.size()), static_cast<int>(std::sqrt(double(max_pairs))));
    std::vector<std::vector<float>> features_full, features_half;
    for (int i = 0; i < n; ++i) {
      const cv::Mat image = vkservo::network::read_image((dir / test[i].file).string());
      features_full.push_back(full.features(image));
      features_half.push_back(half.features(image));
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Pose truth = vkservo::pair_label(test[i].t_d2e, test[j].t_d2e, convention);
        const Pose a = full.delta(features_full[i], features_full[j]);
        const Pose b = half.delta(features_half[i], features_half[j]);
        const Axes ea = axes(vkservo::axis_errors(a, truth)), eb = axes(vkservo::axis_errors(b, truth));
        const Axes move = axes(vkservo::axis_errors(b, a));
        for (int k = 0; k < 6; ++k) {
          error_full[k] += ea[k];
          error_half[k] += eb[k];
          moves[k].push_back(move[k]);
        }
        ++pairs;
      }
    std::cerr << dir.filename().string() << ": " << n * n << " pairs\n";
  }

  const char* names[6] = {"x mm", "y mm", "z mm", "roll deg", "pitch deg", "yaw deg"};
  std::cout << "model " << model << ", " << pairs << " test pairs of " << connectors.size() << " connectors, device "
            << context.info().name << "\n\n| axis | mean error fp32 | mean error fp16-weights | fp16 moves the estimate: median | 99th pct | largest |\n"
            << "| --- | --- | --- | --- | --- | --- |\n"
            << std::fixed << std::setprecision(4);
  for (int k = 0; k < 6; ++k)
    std::cout << "| " << names[k] << " | " << error_full[k] / double(pairs) << " | " << error_half[k] / double(pairs)
              << " | " << percentile(moves[k], 0.5) << " | " << percentile(moves[k], 0.99) << " | "
              << percentile(moves[k], 1.0) << " |\n";
  const auto memory = [](const vkservo::network::SiameseProgram& p) {
    const auto r = p.report();
    return std::to_string(r.weight_bytes / 1024) + " KiB weights, " + std::to_string(r.device_bytes / 1024) + " KiB in all";
  };
  std::cout << "\ndevice memory: fp32 " << memory(full.program()) << "; fp16-weights " << memory(half.program()) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "vkservo_bench_precision: " << e.what() << "\n";
    return 1;
  }
}
