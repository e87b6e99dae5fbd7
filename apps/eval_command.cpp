// `vkservo eval`: the paper's evaluation on the simulator's held-out test samples.
//   1. Single shot: every ordered pair of a connector's test samples (n^2 pairs, as the
//      paper forms them), per-axis mean absolute error per connector.
//   2. Insertion: trials from random start poses, one-shot (one estimate, one move) and
//      iterative (the servo loop from up to --offset-mm / --offset-deg), judged by the
//      paper's insertion tolerance table; the median number of images per converged run.
//   3. Hard cases: iterative runs from starts where only 100%, 50% or 30% of the
//      connector is visible, as the paper's iterative table.
// Per-pair and per-trial CSVs go to --out for tools/plot_eval.py.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "commands.hpp"
#include "eval_hard_cases.hpp"
#include "network_estimator.hpp"
#include "vkservo/network/onnx_import.hpp"
#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/runtime/error.hpp"
#include "vkservo/servo/insertion_model.hpp"
#include "vkservo/servo/servo_loop.hpp"
#include "vkservo/servo/sim/dataset.hpp"
#include "vkservo/servo/sim/simulated_arm.hpp"

namespace vkservo::apps {
namespace {

struct EvalOptions {
  std::string model, data, out = "eval";
  std::vector<std::string> connectors{"A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"};
  std::string held_out = "A2";
  int pairs = 2500, trials = 25;
  int hard_tests = 3;  // per difficulty, as the paper's iterative table
  std::string hard_connector = "A1";
  double offset_mm = 30, offset_deg = 20;
  uint32_t seed = 1;
};

struct Mean {
  double sum[6] = {0, 0, 0, 0, 0, 0};
  long count = 0;
  void add(const servo::AxisErrors& e) {
    const double v[6] = {e.x_mm, e.y_mm, e.z_mm, e.roll_deg, e.pitch_deg, e.yaw_deg};
    for (int i = 0; i < 6; ++i) sum[i] += v[i];
    ++count;
  }
  double operator[](int i) const { return count ? sum[i] / count : 0; }
};

struct Trials {
  int one_shot = 0, iterative = 0, count = 0;
  std::vector<int> images;  // of the converged iterative runs
};

void print_trials(const std::string& name, Trials& t, const char* note = "") {
  std::sort(t.images.begin(), t.images.end());
  const std::string median = t.images.empty() ? "-" : std::to_string(t.images[t.images.size() / 2]);
  std::printf("%-10s %8d %9.1f%% %9.1f%% %14s%s\n", name.c_str(), t.count, 100.0 * t.one_shot / std::max(t.count, 1),
              100.0 * t.iterative / std::max(t.count, 1), median.c_str(), note);
}

void print_row(const std::string& name, const Mean& m, const char* note = "") {
  std::printf("%-10s %6.2f %6.2f %6.2f   %6.2f %6.2f %6.2f  %7ld%s\n", name.c_str(), m[0], m[1], m[2], m[3], m[4], m[5],
              m.count, note);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("eval", "The paper's evaluation of a model on the simulator's test samples");
  auto o = std::make_shared<EvalOptions>();
  command->add_option("--model", o->model, "ONNX model")->required()->check(CLI::ExistingFile);
  command->add_option("--data", o->data, "directory holding one `vkservo dataset` directory per connector (A1 ... C3)")
      ->required()
      ->check(CLI::ExistingDirectory);
  command->add_option("--connectors", o->connectors, "connectors to evaluate")->delimiter(',');
  command->add_option("--held-out", o->held_out, "the connector left out of training (marked in the tables)");
  command->add_option("--pairs", o->pairs, "largest number of test pairs per connector (n^2 from the first n samples)");
  command->add_option("--trials", o->trials, "insertion trials per connector");
  command->add_option("--offset-mm", o->offset_mm, "largest start offset of the iterative trials");
  command->add_option("--offset-deg", o->offset_deg, "largest start rotation of the iterative trials");
  command->add_option("--hard-tests", o->hard_tests, "tests per difficulty of the hard cases (0: none)");
  command->add_option("--hard-connector", o->hard_connector, "connector of the hard cases");
  command->add_option("--seed", o->seed, "seed of the trials");
  command->add_option("--out", o->out, "directory for single_shot.csv and insertion.csv");
  command->callback([o] {
    runtime::Context context;
    const network::NetworkDesc desc = network::import_onnx(o->model);
    std::filesystem::create_directories(o->out);
    std::ofstream pairs_csv(std::filesystem::path(o->out) / "single_shot.csv");
    pairs_csv << "connector,held_out,reference,current,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg\n";
    std::ofstream trials_csv(std::filesystem::path(o->out) / "insertion.csv");
    trials_csv << "connector,held_out,mode,trial,status,images,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg,inserted\n";
    std::cout << "model " << o->model << " (" << desc.architecture << ", " << desc.height << "x" << desc.width << ") on "
              << context.info().name << "\n\nsingle shot, test pairs (mean absolute error per axis):\n";
    std::printf("%-10s %6s %6s %6s   %6s %6s %6s  %7s\n", "connector", "e_x", "e_y", "e_z", "e_roll", "e_pitch", "e_yaw",
                "pairs");
    std::printf("%-10s %6s %6s %6s   %6s %6s %6s\n", "", "mm", "mm", "mm", "deg", "deg", "deg");

    NetworkEstimator estimator(context, desc);
    network::SiameseProgram& program = estimator.program();
    Mean training_mean, held_mean;
    std::map<std::string, Trials> trials;
    std::mt19937 rng(o->seed);
    for (const std::string& name : o->connectors) {
      const std::filesystem::path dir = std::filesystem::path(o->data) / name;
      if (!std::filesystem::exists(dir / "labels.csv")) {
        std::printf("%-10s (no dataset at %s)\n", name.c_str(), dir.c_str());
        continue;
      }
      const bool held = name == o->held_out;
      std::vector<servo::sim::Sample> test;
      for (const auto& s : servo::sim::read_labels(dir))
        if (s.split == "test") test.push_back(s);
      const int n = std::min<int>(static_cast<int>(test.size()), static_cast<int>(std::sqrt(double(o->pairs))));
      std::vector<std::vector<float>> features;
      for (int i = 0; i < n; ++i)
        features.push_back(program.encode_features(network::preprocess(
            network::read_image((dir / test[i].file).string()), desc.preprocess, desc.channels, desc.height, desc.width)));
      Mean mean;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const servo::Pose estimate = network::decode_pose(program.run_head(features[i], features[j]), desc.convention).delta;
          const servo::Pose truth = servo::pair_label(test[i].t_d2e, test[j].t_d2e, desc.convention);
          const servo::AxisErrors e = servo::axis_errors(estimate, truth);
          mean.add(e);
          pairs_csv << name << "," << held << "," << i << "," << j << "," << e.x_mm << "," << e.y_mm << "," << e.z_mm << ","
                    << e.roll_deg << "," << e.pitch_deg << "," << e.yaw_deg << "\n";
        }
      print_row(name, mean, held ? "  (held out)" : "");
      Mean& group = held ? held_mean : training_mean;
      for (int k = 0; k < 6; ++k) group.sum[k] += mean.sum[k];
      group.count += mean.count;

      // Insertion trials: the reference at a random test pose; one shot starts at another
      // test pose, the servo loop from up to the given offsets.
      const servo::sim::Renderer renderer(servo::sim::connector_scene(servo::sim::ConnectorSpec::parse(name)));
      Trials& t = trials[name];
      for (int trial = 0; trial < o->trials; ++trial) {
        std::uniform_int_distribution<size_t> pick(0, test.size() - 1);
        const servo::Pose reference = test[pick(rng)].t_d2e;
        const servo::sim::RenderOptions look = servo::sim::RenderOptions::random(rng);
        const cv::Mat reference_image = renderer.render(reference, look);
        auto record = [&](const char* mode, const servo::ServoResult& r) {
          const servo::AxisErrors& e = *r.final_error;
          const bool inserted = r.status == servo::ServoStatus::converged && servo::insertion_succeeds(e);
          trials_csv << name << "," << held << "," << mode << "," << trial << "," << servo::status_name(r.status) << ","
                     << r.iterations.size() << "," << e.x_mm << "," << e.y_mm << "," << e.z_mm << "," << e.roll_deg << ","
                     << e.pitch_deg << "," << e.yaw_deg << "," << inserted << "\n";
          return inserted;
        };
        {  // one shot: one estimate from a random test pose, one full move
          servo::sim::SimulatedRobot robot(test[pick(rng)].t_d2e);
          servo::sim::SimulatedCamera camera(renderer, robot, look);
          servo::ServoRun run;
          run.true_reference = reference;
          run.options.max_iterations = 1;
          servo::ServoResult r = servo::run_servo(reference_image, estimator, camera, robot, run);
          r.status = servo::ServoStatus::converged;  // one shot is judged by where it ends
          t.one_shot += record("one_shot", r);
        }
        {
          servo::sim::SimulatedRobot robot(servo::sim::random_start_offset(rng, o->offset_mm, o->offset_deg, 0.0) * reference);
          servo::sim::SimulatedCamera camera(renderer, robot, look);
          servo::ServoRun run;
          run.true_reference = reference;
          const servo::ServoResult r = servo::run_servo(reference_image, estimator, camera, robot, run);
          t.iterative += record("iterative", r);
          if (r.status == servo::ServoStatus::converged) t.images.push_back(static_cast<int>(r.iterations.size()));
        }
        ++t.count;
      }
    }
    print_row("training", training_mean);
    if (held_mean.count) print_row("held out", held_mean);

    std::cout << "\ninsertion trials (paper's tolerance table): one shot from a random test pose; iterative from up to "
              << o->offset_mm << " mm / " << o->offset_deg << " deg\n";
    std::printf("%-10s %8s %10s %10s %14s\n", "connector", "trials", "one shot", "iterative", "median images");
    Trials train_total, held_total;
    for (auto& [name, t] : trials) {
      print_trials(name, t, name == o->held_out ? "  (held out)" : "");
      Trials& total = name == o->held_out ? held_total : train_total;
      total.one_shot += t.one_shot, total.iterative += t.iterative, total.count += t.count;
      total.images.insert(total.images.end(), t.images.begin(), t.images.end());
    }
    if (train_total.count) print_trials("training", train_total);
    if (held_total.count) print_trials("held out", held_total);
    if (o->hard_tests > 0) run_hard_cases({o->data, o->hard_connector, o->hard_tests, o->out}, estimator, rng);
    std::cout << "\nwrote " << o->out << "/single_shot.csv, insertion.csv" << (o->hard_tests > 0 ? ", hard_cases.csv" : "")
              << " (plots: tools/plot_eval.py " << o->out << ")\n";
  });
}

}  // namespace vkservo::apps
