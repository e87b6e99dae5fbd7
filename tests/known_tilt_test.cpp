// The tilt prior (servo/known_tilt.hpp) against the camera geometry worked out by hand,
// and in the servo loop with an estimator that errs only along the look-alike direction.
#include <gtest/gtest.h>

#include <random>

#include "vkservo/core/angles.hpp"
#include "vkservo/servo/insertion_model.hpp"
#include "vkservo/servo/known_tilt.hpp"
#include "vkservo/servo/servo_loop.hpp"
#include "vkservo/servo/sim/dataset.hpp"
#include "vkservo/servo/sim/simulated_arm.hpp"

namespace vkservo::servo {
namespace {

constexpr double kDeg = kRadiansPerDegree;
const sim::CameraModel kCamera;

Pose tool_from_camera_pose(const Pose& world_from_camera) {
  return kCamera.world_from_default().inverse() * world_from_camera * kCamera.ee_to_camera.inverse();
}

// The view from `tool` with the camera turned by `turn` about its own centre and then
// slid, at the same height, until its optical axis meets the base where it did before:
// to first order the same image — the error a network makes when it cannot tell a
// sideways move from a tilt.
Pose look_alike(const Pose& tool, const Eigen::Matrix3d& turn) {
  const Pose before = kCamera.world_from_camera(tool);
  const Eigen::Vector3d c = before.translation(), axis = before.linear().col(2);
  const Eigen::Vector3d seen = c - axis * (c.z() / axis.z());  // where the optical axis meets z = 0
  Pose after = before;
  after.linear() = before.linear() * turn;
  const Eigen::Vector3d new_axis = after.linear().col(2);
  after.translation() = seen + new_axis * (c.z() / new_axis.z());  // back along the new axis to height c.z
  return tool_from_camera_pose(after);
}

TEST(KnownTilt, AnEstimateThatAlreadyHasTheTiltIsLeftAsItIs) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose reference = sim::sample_pose(rng);
    // Moved, and turned about its own tool axis only.
    const Pose estimate =
        pose_from_rpy({0.003, -0.002, 0.004}, 0, 0, 0) * reference * pose_from_rpy({0, 0, 0}, 0, 0, 0.05);
    const Pose fixed = with_known_tilt(estimate, KnownTilt::of_reference(reference));
    EXPECT_LT((fixed.matrix() - estimate.matrix()).norm(), 1e-9);
  }
}

TEST(KnownTilt, ATurnOfTheCameraBecomesTheSidewaysMoveThatShowsTheBaseAlike) {
  // Level camera 15 cm above the base, turned by d about its x-axis: its optical axis
  // now meets the base Z tan(d) away along the camera's -y. With the tilt put back, the
  // view that matches best is the level camera moved that far (the grid reaches 40% of
  // the image out, where the turn's shift grows by up to ~1 + 0.28^2, hence 10%).
  for (const double d_deg : {0.3, -0.6, 1.0}) {
    const Pose reference = Pose::Identity();
    const Pose camera0 = kCamera.world_from_camera(reference);
    Pose turned = camera0;
    turned.linear() = camera0.linear() * Eigen::AngleAxisd(d_deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Pose fixed = with_known_tilt(tool_from_camera_pose(turned), KnownTilt::of_reference(reference));
    EXPECT_LT(rotation_deg(Pose(fixed.linear() * reference.linear().transpose())), 1e-9);
    const Eigen::Vector3d moved = kCamera.world_from_camera(fixed).translation() - camera0.translation();
    const double along_y = moved.dot(camera0.linear().col(1)) * 1e3, expected = -150.0 * std::tan(d_deg * kDeg);
    EXPECT_NEAR(along_y, expected, 0.1 * std::abs(expected)) << d_deg << " deg";
    EXPECT_LT(std::abs(moved.dot(camera0.linear().col(0))) * 1e3, 0.02 * std::abs(expected));
    EXPECT_LT(std::abs(moved.dot(camera0.linear().col(2))) * 1e3, 0.1 * std::abs(expected));
  }
}

TEST(KnownTilt, ATiltFarOffMovesOnlyAsFarAsTheCapAllows) {
  // Far from the goal a coarse estimate's tilt can be degrees off; read as a look-alike,
  // 6 degrees would be a 16 mm slide. Beyond the cap (2 degrees) the slide is scaled to
  // what the cap gives, i.e. cap/disagreement of the uncapped one; within it, untouched.
  const Pose reference = Pose::Identity();
  const Pose camera0 = kCamera.world_from_camera(reference);
  for (const double d_deg : {1.5, 4.0, 6.0}) {
    Pose turned = camera0;
    turned.linear() = camera0.linear() * Eigen::AngleAxisd(d_deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Pose estimate = tool_from_camera_pose(turned);
    KnownTilt uncapped = KnownTilt::of_reference(reference);
    uncapped.max_resolved_tilt_deg = 90;
    const KnownTilt capped = KnownTilt::of_reference(reference);
    const Eigen::Vector3d full = with_known_tilt(estimate, uncapped).translation() - estimate.translation();
    const Pose fixed = with_known_tilt(estimate, capped);
    const Eigen::Vector3d moved = fixed.translation() - estimate.translation();
    const double kept = std::min(1.0, capped.max_resolved_tilt_deg / d_deg);
    EXPECT_LT((moved - kept * full).norm() * 1e3, 1e-6) << d_deg << " deg";
    EXPECT_NEAR(full.norm() * 1e3, 150.0 * std::tan(d_deg * kDeg), 0.15 * 150.0 * std::tan(d_deg * kDeg));
    EXPECT_LT(rotation_deg(Pose(fixed.linear() * reference.linear().transpose())), 1e-9);
  }
}

// Knows the truth, but reports a look-alike of the reference (a fixed turn of the camera
// and the slide that hides it), as the shipped model does along x-pitch and y-roll.
class LookAlikeEstimator : public PoseEstimator {
 public:
  LookAlikeEstimator(const Robot& robot, const Pose& reference, const Eigen::Matrix3d& turn)
      : robot_(robot), seen_target_(look_alike(reference, turn)) {}
  void set_reference(const cv::Mat&) override {}
  Pose estimate(const cv::Mat&) override { return pair_label(seen_target_, robot_.pose(), LabelConvention::paper); }

 private:
  const Robot& robot_;
  Pose seen_target_;
};

class BlankCamera : public Camera {
 public:
  cv::Mat capture() override { return {}; }
};

TEST(KnownTilt, TheServoLoopInsertsDespiteALookAlikeErrorOnlyWithTheTiltKnown) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  int inserted_blind = 0, inserted_known = 0, trials = 20;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose reference = sim::sample_pose(rng);
    const double about_y = angle(rng);  // one draw a statement, in the order the bounds were set with
    const double about_x = angle(rng);
    const Eigen::Matrix3d turn = (Eigen::AngleAxisd(about_x * kDeg, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(about_y * kDeg, Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
    const Pose start = sim::random_start_offset(rng, 30, 20) * reference;
    const double slide_mm = 150.0 * std::tan(Eigen::AngleAxisd(turn).angle());
    for (const bool known : {false, true}) {
      sim::SimulatedRobot robot(start);
      LookAlikeEstimator estimator(robot, reference, turn);
      BlankCamera camera;
      ServoRun run;
      run.true_reference = reference;
      if (known) run.known_tilt = KnownTilt::of_reference(reference, kCamera);
      const ServoResult result = run_servo({}, estimator, camera, robot, run);
      ASSERT_EQ(result.status, ServoStatus::converged) << result.reason;
      (known ? inserted_known : inserted_blind) += insertion_succeeds(*result.final_error);
      // The look-alike matches the view at its centre only, the prior the whole view: they
      // part by up to ~10% of the slide for a level camera (test above), up to ~1.6x that
      // with the reference tilted by up to 5 degrees.
      if (known) {
        EXPECT_LT(result.final_error->max_translation_mm(), 0.2 * slide_mm + 0.05);
        EXPECT_LT(result.final_error->max_rotation_deg(), 0.05);
      }
    }
  }
  std::cout << "look-alike errors up to 1.5 deg: " << inserted_blind << "/" << trials << " inserted without the tilt, "
            << inserted_known << "/" << trials << " with it\n";
  EXPECT_GE(inserted_known, trials * 9 / 10);
  EXPECT_LT(inserted_blind, trials / 2);
}

}  // namespace
}  // namespace vkservo::servo
