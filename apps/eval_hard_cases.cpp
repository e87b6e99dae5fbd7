#include "eval_hard_cases.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <iostream>

#include "vkservo/core/error.hpp"
#include "vkservo/core/files.hpp"
#include "vkservo/servo/insertion_model.hpp"
#include "vkservo/servo/servo_loop.hpp"
#include "vkservo/servo/sim/dataset.hpp"
#include "vkservo/servo/sim/simulated_arm.hpp"

namespace vkservo::apps {

void run_hard_cases(const HardCases& o, servo::PoseEstimator& estimator, std::mt19937& rng) {
  const std::filesystem::path dir = std::filesystem::path(o.data) / o.connector;
  if (!std::filesystem::exists(dir / "labels.csv")) {
    std::cout << "\nhard cases: no dataset at " << dir.string() << " (--hard-connector), skipped\n";
    return;
  }
  std::vector<servo::sim::Sample> test;
  for (const auto& s : servo::sim::read_labels(dir))
    if (s.split == "test") test.push_back(s);
  if (test.empty()) throw InputError(dir.string() + ": no test samples for the hard cases");
  const servo::sim::Renderer renderer(servo::sim::connector_scene(servo::sim::ConnectorSpec::parse(o.connector)),
                                      servo::sim::read_dataset_camera(dir));
  std::ostringstream csv;  // written whole at the end
  csv << "connector,visible,test,start_mm,start_deg,status,images,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg,inserted,reason\n";
  std::cout << "\nhard cases (" << o.connector << "; iterative from starts with part of the connector visible): "
            << (o.known_tilt ? "tilt known; " : "") << "images to converge, * = inserted\n";
  std::printf("%-8s %8s", "visible", "");
  for (int k = 0; k < o.tests; ++k) std::printf("  test %-3d", k + 1);
  std::printf("  inserted\n");
  for (const double fraction : {1.0, 0.5, 0.3}) {
    std::printf("%6.0f%% %9s", fraction * 100, "");
    int inserted_count = 0;
    for (int k = 0; k < o.tests; ++k) {
      std::uniform_int_distribution<size_t> pick(0, test.size() - 1);
      const Pose reference = test[pick(rng)].t_d2e;
      const Pose start = servo::sim::random_partly_visible_start(rng, renderer, reference, fraction);
      const servo::sim::RenderOptions look = servo::sim::RenderOptions::random(rng);
      servo::sim::SimulatedRobot robot(start);
      servo::sim::SimulatedCamera camera(renderer, robot, look);
      servo::ServoRun run;
      run.true_reference = reference;
      run.options.max_iterations = 100;
      if (o.known_tilt) run.known_tilt = servo::KnownTilt::of_reference(reference, renderer.camera());
      const servo::ServoResult r = servo::run_servo(renderer.render(reference, look), estimator, camera, robot, run);
      const AxisErrors& e = *r.final_error;
      const bool inserted = r.status == servo::ServoStatus::converged && servo::insertion_succeeds(e);
      inserted_count += inserted;
      const Pose offset = start * reference.inverse();
      csv << o.connector << "," << fraction << "," << k + 1 << "," << servo::translation_mm(offset) << ","
          << servo::rotation_deg(offset) << "," << servo::status_name(r.status) << "," << r.iterations.size() << ","
          << e.x_mm << "," << e.y_mm << "," << e.z_mm << "," << e.roll_deg << "," << e.pitch_deg << "," << e.yaw_deg << ","
          << inserted << ",\"" << r.reason << "\"\n";
      const std::string cell = r.status == servo::ServoStatus::converged ? std::to_string(r.iterations.size()) + (inserted ? "*" : "")
                                                                          : servo::status_name(r.status);
      std::printf("  %-8s", cell.c_str());
      std::fflush(stdout);
    }
    std::printf("  %d/%d\n", inserted_count, o.tests);
  }
  if (!o.out.empty()) write_file_atomically(std::filesystem::path(o.out) / "hard_cases.csv", csv.str());
}

}  // namespace vkservo::apps
