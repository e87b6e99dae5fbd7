// The shipped model (models/) on fixed simulated pairs: its error must stay under a
// bound a little above what it measured when it was trained (docs/evaluation.md). A
// broken model file or importer gives errors of centimetres and tens of degrees.
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <utility>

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

struct Sums {
  double mm = 0, roll_pitch = 0, yaw = 0;
  void add(const servo::AxisErrors& e) {
    mm += (e.x_mm + e.y_mm + e.z_mm) / 3;
    roll_pitch += (e.roll_deg + e.pitch_deg) / 2;
    yaw += e.yaw_deg;
  }
};

// Summed errors of a shipped model, and of predicting no motion (the floor of a useless
// model), on 3 fixed pairs of each of four connectors; `make_pair` draws a pair's poses
// from a generator seeded with `seed` per connector, so every run sees the same pairs.
struct Scores {
  Sums model, identity;
  int pairs = 0;
};
using PairMaker = std::function<std::pair<servo::Pose, servo::Pose>(std::mt19937&)>;

Scores score_on_fixed_pairs(runtime::Context& context, const std::string& model_file, uint32_t seed,
                            const PairMaker& make_pair) {
  const network::NetworkDesc desc = network::import_onnx(std::string(VKSERVO_MODEL_DIR) + "/" + model_file);
  const auto prepare = [&](const cv::Mat& image) {
    return network::preprocess(image, desc.preprocess, desc.channels, desc.height, desc.width);
  };
  network::SiameseProgram program(context, desc);
  Scores scores;
  for (const char* name : {"A1", "B3", "C2", "A2"}) {
    const servo::sim::Renderer renderer(servo::sim::connector_scene(servo::sim::ConnectorSpec::parse(name)));
    std::mt19937 rng(seed);
    for (int k = 0; k < 3; ++k) {
      const auto [a, b] = make_pair(rng);
      const servo::Pose estimate =
          network::decode_pose(program.run_pair(prepare(renderer.render(a)), prepare(renderer.render(b))), desc.convention)
              .delta;
      const servo::Pose truth = servo::pair_label(a, b, desc.convention);
      scores.model.add(servo::axis_errors(estimate, truth));
      scores.identity.add(servo::axis_errors(servo::Pose::Identity(), truth));
      ++scores.pairs;
    }
  }
  return scores;
}

class ShippedModel : public VulkanTest {};

TEST_F(ShippedModel, ErrorOnFixedPairsStaysUnderItsBound) {
  const Scores s = score_on_fixed_pairs(context(), "paper-w025.onnx", 42, [](std::mt19937& rng) {
    const servo::Pose a = servo::sim::sample_pose(rng);
    return std::pair(a, servo::sim::sample_pose(rng));
  });
  const int n = s.pairs;
  std::cout << "shipped model on " << n << " fixed pairs: mean error " << s.model.mm / n << " mm, roll/pitch "
            << s.model.roll_pitch / n << " deg, yaw " << s.model.yaw / n << " deg (predicting no motion: "
            << s.identity.mm / n << " mm, " << s.identity.roll_pitch / n << " deg, " << s.identity.yaw / n << " deg)\n";
  EXPECT_LT(s.model.mm / n, kBoundMm);
  EXPECT_LT(s.model.roll_pitch / n, kBoundRollPitchDeg);
  EXPECT_LT(s.model.yaw / n, kBoundYawDeg);
}

// The fine model (models/fine-w025.onnx) on the pairs it is for: one tilt, a move of up to
// 2.5 mm per axis and a turn of up to 1.5 degrees about the tool axis, as `vkservo dataset
// --group` draws them. Measured when it was shipped: 0.167 mm, 0.259 deg (predicting no
// motion: 1.01 mm, 0.80 deg), plus ~30%.
constexpr double kFineBoundMm = 0.22, kFineBoundYawDeg = 0.34;

TEST_F(ShippedModel, FineModelOnFixedNearbyPairsStaysUnderItsBound) {
  const Scores s = score_on_fixed_pairs(context(), "fine-w025.onnx", 43, [](std::mt19937& rng) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const servo::Pose a = servo::sim::sample_pose(rng);
    const servo::Pose b = servo::pose_from_rpy(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 2.5e-3, 0, 0, 0) * a *
                          servo::pose_from_rpy({0, 0, 0}, 0, 0, unit(rng) * 1.5 * M_PI / 180);
    return std::pair(a, b);
  });
  const int n = s.pairs;
  std::cout << "fine model on " << n << " fixed nearby pairs: mean error " << s.model.mm / n << " mm, yaw "
            << s.model.yaw / n << " deg (predicting no motion: " << s.identity.mm / n << " mm, " << s.identity.yaw / n
            << " deg)\n";
  EXPECT_LT(s.model.mm / n, kFineBoundMm);
  EXPECT_LT(s.model.yaw / n, kFineBoundYawDeg);
}

}  // namespace
}  // namespace vkservo::testing
