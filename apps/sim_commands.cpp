// `vkservo render` and `vkservo dataset`: the simulator on its own.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "sim_options.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/servo/sim/dataset.hpp"
#include "vkservo/servo/sim/image_output.hpp"

namespace vkservo::apps {

void add_render_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("render", "Render the simulated camera's view at a pose to a PNG");
  auto scene = std::make_shared<SceneOptions>();
  auto look = std::make_shared<LookOptions>();
  auto light = std::make_shared<CameraLightOptions>();
  auto pose = std::make_shared<std::string>("0,0,0,0,0,0");
  auto out = std::make_shared<std::string>();
  scene->add_to(command);
  look->add_to(command);
  light->add_to(command);
  command->add_option("--pose", *pose, "end-effector pose relative to the default pose: x,y,z,roll,pitch,yaw (mm, deg)");
  command->add_option("--seed", look->seed, "seed of random lighting and noise");
  command->add_option("--out", *out, "PNG to write")->required();
  command->callback([scene, look, light, pose, out] {
    // The format is known before anything is rendered (OpenCV picks it by extension).
    if (std::filesystem::is_directory(*out) || std::filesystem::path(*out).extension().empty() ||
        !cv::haveImageWriter(*out))
      throw InputError("--out " + *out + ": not an image file name OpenCV can write (e.g. render.png)");
    const servo::sim::Renderer renderer(scene->build(), light->build());
    const cv::Mat image = renderer.render(parse_pose(*pose), look->build());
    servo::sim::write_image(*out, image);
    std::cout << "wrote " << *out << " (" << image.cols << "x" << image.rows << ")\n";
  });
}

void add_dataset_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("dataset", "Write a training dataset as the paper collected it");
  auto options = std::make_shared<servo::sim::DatasetOptions>();
  auto connector = std::make_shared<std::string>("A1");
  auto plain = std::make_shared<bool>(false);
  auto light = std::make_shared<CameraLightOptions>();
  auto out = std::make_shared<std::string>();
  command->add_option("--out", *out, "new (or empty) directory for the PNGs and labels.csv")->required();
  light->add_to(command);
  command->add_option("--connector", *connector, "A1 ... C3");
  command->add_option("--count", options->count, "samples (at most 1000000)")
      ->check(CLI::Range(1, servo::sim::kMaxDatasetImages));
  command->add_option("--seed", options->seed, "seed of the poses and lighting");
  command->add_flag("--no-augment", *plain, "plain lighting, no noise or blur");
  command->add_option("--group", options->group,
                      "fine-model data: groups of this many samples sharing a tilt, moved by up to --group-mm per axis "
                      "and turned about the tool axis by up to --group-deg (1: the paper's sampling)");
  command->add_option("--group-mm", options->group_mm, "largest move of a group member per axis");
  command->add_option("--group-deg", options->group_deg, "largest turn of a group member about the tool axis");
  command->add_option("--radius-mm", options->ranges.radius_mm, "sideways range: a disc of this radius (paper: 5)");
  command->add_option("--height-mm", options->ranges.height_mm, "upwards range (paper: 10)");
  command->add_option("--tilt-deg", options->ranges.roll_pitch_deg, "roll and pitch range, +- (paper: 5)");
  command->add_option("--yaw-deg", options->ranges.yaw_deg, "yaw range, +- (paper: 10)");
  command->add_flag("--resume", options->resume,
                   "finish an interrupted run of the same command (its images are kept in the hidden .NAME.partial "
                   "beside --out)");
  command->add_option("--min-visible", options->min_visible,
                      "redraw poses that see less than this fraction of the connector (0 ... 1; for wide ranges)");
  command->callback([options, connector, plain, light, out] {
    options->directory = *out;
    options->camera = light->build();
    options->connector = servo::sim::ConnectorSpec::parse(*connector);
    options->augment = !*plain;
    const auto start = std::chrono::steady_clock::now();
    servo::sim::write_dataset(*options, [&](int done, int count) {
      if (done % 10 != 0 && done != count) return;
      const int width = 40, filled = done * width / count;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] " << done << "/" << count
                << "  " << static_cast<int>(done / std::max(seconds, 1e-3)) << " samples/s" << std::flush;
    });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "\n";
    std::cout << "wrote " << options->count << " samples of " << *connector << " to " << *out << " in " << seconds
              << " s (labels.csv: file,split,x_m,y_m,z_m,qw,qx,qy,qz = T_d2e)\n";
  });
}

}  // namespace vkservo::apps
