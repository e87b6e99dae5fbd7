// The shipped model (models/) on fixed simulated pairs: its error must stay under a
// bound a little above what it measured when it was trained (docs/evaluation.md). A
// broken model file or importer gives errors of centimetres and tens of degrees.
#include <gtest/gtest.h>

#include <random>

#include "vkservo/network/onnx_import.hpp"
#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/network/siamese_program.hpp"
#include "vkservo/servo/sim/dataset.hpp"
#include "vulkan_fixture.hpp"

namespace vkservo::testing {
namespace {

// Measured on these pairs when the model was shipped (1.18 mm, 0.67 deg, 1.92 deg; the
// identity, predicting no motion, scores 3.32 mm, 2.58 deg, 8.99 deg), plus about 30%.
constexpr double kBoundMm = 1.55, kBoundRollPitchDeg = 0.9, kBoundYawDeg = 2.5;

class ShippedModel : public VulkanTest {};

TEST_F(ShippedModel, ErrorOnFixedPairsStaysUnderItsBound) {
  const network::NetworkDesc desc = network::import_onnx(std::string(VKSERVO_MODEL_DIR) + "/paper-w025.onnx");
  const auto prepare = [&](const cv::Mat& image) {
    return network::preprocess(image, desc.preprocess, desc.channels, desc.height, desc.width);
  };
  const servo::LabelConvention convention = desc.convention;
  network::SiameseProgram program(context(), desc);
  struct Sums {
    double mm = 0, roll_pitch = 0, yaw = 0;
    void add(const servo::AxisErrors& e) {
      mm += (e.x_mm + e.y_mm + e.z_mm) / 3;
      roll_pitch += (e.roll_deg + e.pitch_deg) / 2;
      yaw += e.yaw_deg;
    }
  } model, identity;  // identity: the error of predicting no motion, the floor of a useless model
  int pairs = 0;
  for (const char* name : {"A1", "B3", "C2", "A2"}) {
    const servo::sim::Renderer renderer(servo::sim::connector_scene(servo::sim::ConnectorSpec::parse(name)));
    std::mt19937 rng(42);  // fixed poses: the same pairs every run
    for (int k = 0; k < 3; ++k) {
      const servo::Pose a = servo::sim::sample_pose(rng), b = servo::sim::sample_pose(rng);
      const servo::Pose estimate =
          network::decode_pose(program.run_pair(prepare(renderer.render(a)), prepare(renderer.render(b))), convention).delta;
      const servo::Pose truth = servo::pair_label(a, b, convention);
      model.add(servo::axis_errors(estimate, truth));
      identity.add(servo::axis_errors(servo::Pose::Identity(), truth));
      ++pairs;
    }
  }
  std::cout << "shipped model on " << pairs << " fixed pairs: mean error " << model.mm / pairs << " mm, roll/pitch "
            << model.roll_pitch / pairs << " deg, yaw " << model.yaw / pairs << " deg (predicting no motion: "
            << identity.mm / pairs << " mm, " << identity.roll_pitch / pairs << " deg, " << identity.yaw / pairs << " deg)\n";
  EXPECT_LT(model.mm / pairs, kBoundMm);
  EXPECT_LT(model.roll_pitch / pairs, kBoundRollPitchDeg);
  EXPECT_LT(model.yaw / pairs, kBoundYawDeg);
}

}  // namespace
}  // namespace vkservo::testing
