// `vkservo info` and `vkservo estimate`: an ONNX model on the chosen device.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "kernel_options.hpp"
#include "model_options.hpp"
#include "vkservo/core/angles.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/network/onnx_import.hpp"
#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/network/siamese_program.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/servo/image_input.hpp"

namespace vkservo::apps {
namespace {

std::string describe_model(const network::NetworkDesc& desc) {
  std::ostringstream out;
  out << "architecture " << desc.architecture << ", input " << desc.channels << "x" << desc.height << "x" << desc.width
      << " per image, preprocessing: " << desc.preprocess.str() << ", label convention "
      << convention_name(desc.convention) << "\n";
  return out.str();
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0 : values[values.size() / 2];
}

}  // namespace

void add_info_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("info", "Layers, shapes and memory of an ONNX model on the chosen device");
  auto options = std::make_shared<ModelOptions>();
  options->add_to(command);
  command->callback([options] {
    network::NetworkDesc desc = options->load();
    const std::string header = describe_model(desc);
    runtime::Context context;
    // Planned, not built: the report needs the layers' shapes and variants, not their weights on the device.
    const network::ProgramReport report =
        network::SiameseProgram::plan_report(context, std::move(desc), cli_kernel_policy(options->precision));
    std::cout << options->model << ": " << header << "device: " << context.info().name << "\n" << report.str();
  });
}

void add_estimate_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("estimate", "Relative pose between a reference and a current image, as JSON");
  auto options = std::make_shared<ModelOptions>();
  auto reference = std::make_shared<std::string>(), current = std::make_shared<std::string>();
  auto repeat = std::make_shared<int>(3);
  options->add_to(command);
  command->add_option("reference", *reference, "image taken at the pose to return to (image A)")->required();
  command->add_option("current", *current, "image taken at the current pose (image B)")->required();
  command->add_option("--repeat", *repeat, "runs to time (the median is printed)")->check(CLI::Range(1, 1000));
  command->callback([options, reference, current, repeat] {
    // The network is checked and planned on the device before any image is resized to its input.
    // No timestamps, as a servo loop runs it: on lavapipe a timestamp pair costs more than a small layer.
    runtime::Context context;
    network::SiameseProgram program(context, options->load(), /*timestamps=*/false,
                                    cli_kernel_policy(options->precision));
    const network::NetworkDesc& desc = program.desc();
    const auto image_a = network::preprocess(servo::read_image(*reference), desc.preprocess, desc.channels, desc.height,
                                             desc.width, *reference);
    const auto image_b = network::preprocess(servo::read_image(*current), desc.preprocess, desc.channels, desc.height,
                                             desc.width, *current);
    const LabelConvention convention = desc.convention;
    network::PoseVector raw{};
    std::vector<double> pair_ms, cached_ms;
    using clock = std::chrono::steady_clock;
    for (int i = 0; i < *repeat; ++i) {
      const auto start = clock::now();
      raw = program.run_pair(image_a, image_b);
      pair_ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - start).count());
    }
    program.encode_reference(image_a);
    for (int i = 0; i < *repeat; ++i) {
      const auto start = clock::now();
      program.estimate(image_b);
      cached_ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - start).count());
    }
    const network::PoseEstimate pose = network::decode_pose(raw, convention);
    const PoseVector7 v = to_vector(pose.delta);
    const Eigen::Vector3d rpy = degrees(roll_pitch_yaw(pose.delta.linear()));
    const Eigen::Vector3d mm = pose.delta.translation() * 1000.0;
    std::cout << std::fixed << std::setprecision(4) << "{\n"
              << "  \"translation_mm\": [" << mm.x() << ", " << mm.y() << ", " << mm.z() << "],\n"
              << "  \"quaternion_wxyz\": [" << v[3] << ", " << v[4] << ", " << v[5] << ", " << v[6] << "],\n"
              << "  \"roll_pitch_yaw_deg\": [" << rpy.x() << ", " << rpy.y() << ", " << rpy.z() << "],\n"
              << "  \"label_convention\": \"" << (convention == LabelConvention::paper ? "paper" : "code") << "\",\n"
              << std::setprecision(2) << "  \"ms_per_pair\": " << median(pair_ms) << ",\n"
              << "  \"ms_per_estimate_with_cached_reference\": " << median(cached_ms) << ",\n"
              << "  \"device\": \"" << context.info().name << "\"\n}\n";
  });
}

}  // namespace vkservo::apps
