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

// The fine model (models/fine-w025.onnx) on the pairs it is for: one tilt, a move of up to
// 2.5 mm per axis and a turn of up to 1.5 degrees about the tool axis, as `vkservo dataset
// --group` draws them. Measured when it was shipped: 0.167 mm, 0.259 deg (predicting no
// motion: 1.01 mm, 0.80 deg), plus ~30%.
constexpr double kFineBoundMm = 0.22, kFineBoundYawDeg = 0.34;

TEST_F(ShippedModel, FineModelOnFixedNearbyPairsStaysUnderItsBound) {
  const network::NetworkDesc desc = network::import_onnx(std::string(VKSERVO_MODEL_DIR) + "/fine-w025.onnx");
  network::SiameseProgram program(context(), desc);
  const auto prepare = [&](const cv::Mat& image) {
    return network::preprocess(image, desc.preprocess, desc.channels, desc.height, desc.width);
  };
  double model_mm = 0, model_yaw = 0, identity_mm = 0, identity_yaw = 0;
  int pairs = 0;
  for (const char* name : {"A1", "B3", "C2", "A2"}) {
    const servo::sim::Renderer renderer(servo::sim::connector_scene(servo::sim::ConnectorSpec::parse(name)));
    std::mt19937 rng(43);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < 3; ++k) {
      const servo::Pose a = servo::sim::sample_pose(rng);
      const servo::Pose b = servo::pose_from_rpy(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 2.5e-3, 0, 0, 0) * a *
                            servo::pose_from_rpy({0, 0, 0}, 0, 0, unit(rng) * 1.5 * M_PI / 180);
      const servo::Pose estimate =
          network::decode_pose(program.run_pair(prepare(renderer.render(a)), prepare(renderer.render(b))), desc.convention)
              .delta;
      const servo::Pose truth = servo::pair_label(a, b, desc.convention);
      const servo::AxisErrors e = servo::axis_errors(estimate, truth), none = servo::axis_errors(servo::Pose::Identity(), truth);
      model_mm += (e.x_mm + e.y_mm + e.z_mm) / 3, model_yaw += e.yaw_deg;
      identity_mm += (none.x_mm + none.y_mm + none.z_mm) / 3, identity_yaw += none.yaw_deg;
      ++pairs;
    }
  }
  std::cout << "fine model on " << pairs << " fixed nearby pairs: mean error " << model_mm / pairs << " mm, yaw "
            << model_yaw / pairs << " deg (predicting no motion: " << identity_mm / pairs << " mm, " << identity_yaw / pairs
            << " deg)\n";
  EXPECT_LT(model_mm / pairs, kFineBoundMm);
  EXPECT_LT(model_yaw / pairs, kFineBoundYawDeg);
}

}  // namespace
}  // namespace vkservo::testing
