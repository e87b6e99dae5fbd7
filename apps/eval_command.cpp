// `vkservo eval`: the paper's evaluation on the simulator's held-out test samples.
//   1. Single shot: every ordered pair of a connector's test samples (n^2 pairs, as the
//      paper forms them), per-axis mean absolute error per connector; for the totals also
//      with both orders of each pair averaged, and with the reference's tilt known.
//   2. Insertion: trials from random start poses, one-shot (one estimate, one move) and
//      iterative (the servo loop from up to --offset-mm / --offset-deg), and with
//      --known-tilt iterative again with the tilt prior, judged by the paper's insertion
//      tolerance table; the median number of images per converged run.
//   3. Hard cases: iterative runs from starts where only 100%, 50% or 30% of the
//      connector is visible, as the paper's iterative table.
// Per-pair and per-trial CSVs go to --out for tools/plot_eval.py.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "commands.hpp"
#include "eval_hard_cases.hpp"
#include "network_estimator.hpp"
#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/core/files.hpp"
#include "vkservo/servo/insertion_model.hpp"
#include "vkservo/servo/known_tilt.hpp"
#include "vkservo/servo/servo_loop.hpp"
#include "vkservo/servo/sim/dataset.hpp"
#include "vkservo/servo/sim/simulated_arm.hpp"

namespace vkservo::apps {
namespace {

struct EvalOptions {
  ModelFiles models;
  std::string data, out;  // no --out: tables only
  std::vector<std::string> connectors{"A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"};
  std::string held_out = "A2";
  int pairs = 2500, trials = 25;
  int hard_tests = 3;  // per difficulty, as the paper's iterative table
  std::string hard_connector = "A1";
  double offset_mm = 30, offset_deg = 20;
  uint32_t seed = 1;
  bool one_order = false, known_tilt = false;
};

struct Mean {
  double sum[6] = {0, 0, 0, 0, 0, 0};
  long count = 0;
  void add(const AxisErrors& e) {
    const double v[6] = {e.x_mm, e.y_mm, e.z_mm, e.roll_deg, e.pitch_deg, e.yaw_deg};
    for (int i = 0; i < 6; ++i) sum[i] += v[i];
    ++count;
  }
  double operator[](int i) const { return count ? sum[i] / count : 0; }
};

// The single-shot methods: the network as the paper runs it, both orders of the pair
// averaged (average_with_swapped), and that with the reference's tilt known.
enum Method { one_order, both_orders, known_tilt, method_count };
const char* const method_names[method_count] = {"one_order", "both_orders", "known_tilt"};

struct Trials {
  int one_shot = 0, iterative = 0, tilt = 0, count = 0;
  std::vector<int> images, tilt_images;  // of the converged iterative runs
  void add(const Trials& t) {
    one_shot += t.one_shot, iterative += t.iterative, tilt += t.tilt, count += t.count;
    images.insert(images.end(), t.images.begin(), t.images.end());
    tilt_images.insert(tilt_images.end(), t.tilt_images.begin(), t.tilt_images.end());
  }
};

std::string median(std::vector<int> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? "-" : std::to_string(values[values.size() / 2]);
}

void print_trials(const std::string& name, const Trials& t, bool with_tilt, const char* note = "") {
  const double n = std::max(t.count, 1);
  std::printf("%-10s %8d %9.1f%% %9.1f%% %14s", name.c_str(), t.count, 100.0 * t.one_shot / n, 100.0 * t.iterative / n,
              median(t.images).c_str());
  if (with_tilt) std::printf(" %11.1f%% %14s", 100.0 * t.tilt / n, median(t.tilt_images).c_str());
  std::printf("%s\n", note);
}

void print_row(const std::string& name, const Mean& m, const char* note = "") {
  std::printf("%-10s %6.2f %6.2f %6.2f   %6.2f %6.2f %6.2f  %7ld%s\n", name.c_str(), m[0], m[1], m[2], m[3], m[4], m[5],
              m.count, note);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("eval", "The paper's evaluation of a model on the simulator's test samples");
  auto o = std::make_shared<EvalOptions>();
  command->add_option("--model", o->models.coarse, "ONNX model")->required()->check(CLI::ExistingFile);
  command->add_option("--data", o->data, "directory holding one `vkservo dataset` directory per connector (A1 ... C3)")
      ->required()
      ->check(CLI::ExistingDirectory);
  command->add_option("--connectors", o->connectors, "connectors to evaluate")->delimiter(',');
  command->add_option("--held-out", o->held_out, "the connector left out of training (marked in the tables)");
  command->add_option("--pairs", o->pairs, "largest number of test pairs per connector (n^2 from the first n samples)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--trials", o->trials, "insertion trials per connector")->check(CLI::NonNegativeNumber);
  command->add_option("--offset-mm", o->offset_mm, "largest start offset of the iterative trials");
  command->add_option("--offset-deg", o->offset_deg, "largest start rotation of the iterative trials");
  command->add_option("--hard-tests", o->hard_tests, "tests per difficulty of the hard cases (0: none)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--hard-connector", o->hard_connector, "connector of the hard cases");
  command->add_option("--seed", o->seed, "seed of the trials");
  command->add_flag("--one-order", o->one_order,
                    "servo trials estimate from (reference, current) only, not both orders averaged");
  command->add_flag("--known-tilt", o->known_tilt,
                    "also run the iterative trials with the reference's tilt known, and the hard cases only so");
  command->add_option("--fine-model", o->models.fine,
                      "a second model for the last steps of the known-tilt trials (servo --fine-model)")
      ->check(CLI::ExistingFile);
  command->add_option("--wide-model", o->models.wide,
                      "a model for far starts in the known-tilt trials and the hard cases (servo --wide-model)")
      ->check(CLI::ExistingFile);
  command->add_option("--out", o->out, "new (or empty) directory for single_shot.csv, insertion.csv, hard_cases.csv");
  command->callback([o] {
    if ((!o->models.fine.empty() || !o->models.wide.empty()) && !o->known_tilt)
      throw InputError("--fine-model and --wide-model take part in the known-tilt trials: add --known-tilt (see servo --help)");
    if (!o->out.empty()) check_output_directory(o->out);  // before any work: nothing is overwritten
    runtime::Context context;
    // The coarse network alone is the paper's way; the known-tilt trials and hard cases
    // run the whole cascade (the coarse network alone when no other model is given).
    // Every model is loaded before anything is written.
    // Every connector's test samples are read (and checked) before anything is written.
    std::map<std::string, std::vector<servo::sim::Sample>> tests;
    for (const std::string& name : o->connectors) {
      const std::filesystem::path dir = std::filesystem::path(o->data) / name;
      if (!std::filesystem::exists(dir / "labels.csv")) continue;  // reported in the table
      std::vector<servo::sim::Sample>& test = tests[name];
      for (const auto& s : servo::sim::read_labels(dir))
        if (s.split == "test") test.push_back(s);
      if (test.empty())
        throw InputError((dir / "labels.csv").string() + ": no test samples (split 'test') for connector " + name +
                         " (a dataset of at least 10 images has some)");
    }
    const NetworkCascade cascade = make_network_cascade(context, o->models, !o->one_order);
    NetworkEstimator& estimator = *cascade.coarse;
    servo::PoseEstimator& tilt_estimator = *cascade.estimator;
    network::SiameseProgram& program = estimator.program();
    const network::NetworkDesc& desc = program.desc();
    std::ostringstream pairs_csv, trials_csv;  // written whole at the end

    pairs_csv << "connector,held_out,method,reference,current,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg\n";
    pairs_csv << std::fixed << std::setprecision(4);  // 0.1 um and 0.0001 deg: far below any error here
    trials_csv << "connector,held_out,mode,trial,status,images,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg,inserted\n";
    std::cout << "model " << o->models.coarse << " (" << desc.architecture << ", " << desc.height << "x" << desc.width << ") on "
              << context.info().name << "\n\nsingle shot, test pairs (mean absolute error per axis):\n";
    std::printf("%-10s %6s %6s %6s   %6s %6s %6s  %7s\n", "connector", "e_x", "e_y", "e_z", "e_roll", "e_pitch", "e_yaw",
                "pairs");
    std::printf("%-10s %6s %6s %6s   %6s %6s %6s\n", "", "mm", "mm", "mm", "deg", "deg", "deg");

    Mean training_mean[method_count], held_mean[method_count];
    std::map<std::string, Trials> trials;
    std::mt19937 rng(o->seed);
    for (const std::string& name : o->connectors) {
      const std::filesystem::path dir = std::filesystem::path(o->data) / name;
      if (!std::filesystem::exists(dir / "labels.csv")) {
        std::printf("%-10s (no dataset at %s)\n", name.c_str(), dir.c_str());
        continue;
      }
      const bool held = name == o->held_out;
      const std::vector<servo::sim::Sample>& test = tests.at(name);
      const int n = std::min<int>(static_cast<int>(test.size()), static_cast<int>(std::sqrt(double(o->pairs))));
      std::vector<std::vector<float>> features;
      for (int i = 0; i < n; ++i)
        features.push_back(program.encode_features(network::preprocess(
            network::read_image((dir / test[i].file).string()), desc.preprocess, desc.channels, desc.height, desc.width)));
      // Trials are rendered with the camera the test images were taken with.
      const servo::sim::Renderer renderer(servo::sim::connector_scene(servo::sim::ConnectorSpec::parse(name)),
                                          servo::sim::read_dataset_camera(dir));
      std::vector<Pose> estimates(size_t(n) * n);  // [i * n + j]: reference i, current j
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          estimates[i * n + j] = network::decode_pose(program.run_head(features[i], features[j]), desc.convention).delta;
      Mean mean[method_count];
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const Pose& current = test[j].t_d2e;
          const Pose truth = pair_label(test[i].t_d2e, current, desc.convention);
          Pose estimate[method_count];
          estimate[one_order] = estimates[i * n + j];
          estimate[both_orders] = average_with_swapped(estimates[i * n + j], estimates[j * n + i]);
          const Pose target = servo::with_known_tilt(
              reference_from_label(estimate[both_orders], current, desc.convention),
              servo::KnownTilt::of_reference(test[i].t_d2e, renderer.camera()));
          estimate[known_tilt] = pair_label(target, current, desc.convention);
          for (int m = 0; m < method_count; ++m) {
            const AxisErrors e = axis_errors(estimate[m], truth);
            mean[m].add(e);
            pairs_csv << name << "," << held << "," << method_names[m] << "," << i << "," << j << "," << e.x_mm << ","
                      << e.y_mm << "," << e.z_mm << "," << e.roll_deg << "," << e.pitch_deg << "," << e.yaw_deg << "\n";
          }
        }
      print_row(name, mean[one_order], held ? "  (held out)" : "");
      for (int m = 0; m < method_count; ++m) {
        Mean& group = held ? held_mean[m] : training_mean[m];
        for (int k = 0; k < 6; ++k) group.sum[k] += mean[m].sum[k];
        group.count += mean[m].count;
      }

      // Insertion trials: the reference at a random test pose; one shot starts at another
      // test pose, the servo loop from up to the given offsets.
      Trials& t = trials[name];
      for (int trial = 0; trial < o->trials; ++trial) {
        std::uniform_int_distribution<size_t> pick(0, test.size() - 1);
        const Pose reference = test[pick(rng)].t_d2e;
        const servo::sim::RenderOptions look = servo::sim::RenderOptions::random(rng);
        const cv::Mat reference_image = renderer.render(reference, look);
        auto record = [&](const char* mode, const servo::ServoResult& r) {
          const AxisErrors& e = *r.final_error;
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
        const Pose start = servo::sim::random_start_offset(rng, o->offset_mm, o->offset_deg, 0.0) * reference;
        for (const bool tilt : {false, true}) {  // the same start with and without the tilt prior
          if (tilt && !o->known_tilt) continue;
          servo::sim::SimulatedRobot robot(start);
          servo::sim::SimulatedCamera camera(renderer, robot, look);
          servo::ServoRun run;
          run.true_reference = reference;
          if (tilt) run.known_tilt = servo::KnownTilt::of_reference(reference, renderer.camera());
          const servo::ServoResult r = servo::run_servo(reference_image, tilt ? tilt_estimator : estimator, camera, robot, run);
          (tilt ? t.tilt : t.iterative) += record(tilt ? "iterative_known_tilt" : "iterative", r);
          if (r.status == servo::ServoStatus::converged)
            (tilt ? t.tilt_images : t.images).push_back(static_cast<int>(r.iterations.size()));
        }
        ++t.count;
      }
    }
    print_row("training", training_mean[one_order]);
    if (held_mean[one_order].count) print_row("held out", held_mean[one_order]);
    std::cout << "both orders of each pair averaged:\n";
    print_row("training", training_mean[both_orders]);
    if (held_mean[both_orders].count) print_row("held out", held_mean[both_orders]);
    std::cout << "both orders, and the reference's tilt known (roll and pitch from the kinematics, known_tilt.hpp):\n";
    print_row("training", training_mean[known_tilt]);
    if (held_mean[known_tilt].count) print_row("held out", held_mean[known_tilt]);

    std::cout << "\ninsertion trials (paper's tolerance table), estimates from " << (o->one_order ? "one order" : "both orders")
              << ": one shot from a random test pose; iterative from up to " << o->offset_mm << " mm / " << o->offset_deg
              << " deg" << (o->known_tilt ? ", without and with the tilt known" : "")
              << (o->models.wide.empty() ? "" : "; with the tilt known, the wide model " + o->models.wide + " for far starts")
              << (o->models.fine.empty() ? "" : "; with the tilt known, the fine model " + o->models.fine + " for the last steps")
              << "\n";
    std::printf("%-10s %8s %10s %10s %14s", "connector", "trials", "one shot", "iterative", "median images");
    if (o->known_tilt) std::printf(" %12s %14s", "known tilt", "median images");
    std::printf("\n");
    Trials train_total, held_total;
    for (auto& [name, t] : trials) {
      print_trials(name, t, o->known_tilt, name == o->held_out ? "  (held out)" : "");
      (name == o->held_out ? held_total : train_total).add(t);
    }
    if (train_total.count) print_trials("training", train_total, o->known_tilt);
    if (held_total.count) print_trials("held out", held_total, o->known_tilt);
    if (!o->out.empty()) {
      create_output_directory(o->out);
      write_file_atomically(std::filesystem::path(o->out) / "single_shot.csv", pairs_csv.str());
      write_file_atomically(std::filesystem::path(o->out) / "insertion.csv", trials_csv.str());
    }
    if (o->hard_tests > 0)  // with the prior (and fine model) when asked for: the method that inserts
      run_hard_cases({o->data, o->hard_connector, o->hard_tests, o->out, o->known_tilt}, tilt_estimator, rng);
    if (!o->out.empty())
      std::cout << "\nwrote " << o->out << "/single_shot.csv, insertion.csv" << (o->hard_tests > 0 ? ", hard_cases.csv" : "")
                << " (plots: tools/plot_eval.py " << o->out << ")\n";
  });
}

}  // namespace vkservo::apps
