#include <gtest/gtest.h>

#include <random>

#include "vkservo/core/angles.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/core/pose.hpp"

namespace vkservo::servo {
namespace {

constexpr double kDeg = kRadiansPerDegree;

Pose random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-0.5, 0.5), shift(-0.05, 0.05);
  return pose_from_rpy({shift(rng), shift(rng), shift(rng)}, angle(rng), angle(rng), angle(rng));
}

TEST(Pose, RollPitchYawIsZyxAndRoundTrips) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-1.2, 1.2);
  for (int trial = 0; trial < 100; ++trial) {
    const double roll = angle(rng), pitch = angle(rng), yaw = angle(rng);
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Vector3d rpy = roll_pitch_yaw(r);
    EXPECT_NEAR(rpy.x(), roll, 1e-9);
    EXPECT_NEAR(rpy.y(), pitch, 1e-9);
    EXPECT_NEAR(rpy.z(), yaw, 1e-9);
    EXPECT_LT((pose_from_rpy({0, 0, 0}, roll, pitch, yaw).linear() - r).norm(), 1e-12);
  }
}

TEST(Pose, SevenVectorRoundTripsAndNormalises) {
  std::mt19937 rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose p = random_pose(rng);
    PoseVector7 v = to_vector(p);
    EXPECT_GE(v[3], 0.0);
    for (int i = 3; i < 7; ++i) v[i] *= -3.0;  // scaled and sign-flipped: the same rotation
    EXPECT_LT((from_vector(v).matrix() - p.matrix()).norm(), 1e-12);
  }
  EXPECT_THROW(from_vector({0, 0, 0, 0, 0, 0, 0}), InputError);
  EXPECT_THROW(from_vector({0, NAN, 0, 1, 0, 0, 0}), InputError);
}

TEST(Pose, LabelsOfBothConventionsLeadBackToTheReference) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose a = random_pose(rng), b = random_pose(rng);
    for (LabelConvention c : {LabelConvention::paper, LabelConvention::code})
      EXPECT_LT((reference_from_label(pair_label(a, b, c), b, c).matrix() - a.matrix()).norm(), 1e-12);
  }
  // The two conventions differ unless the poses commute.
  const Pose a = pose_from_rpy({0.01, 0, 0}, 0, 0, 0.3), b = pose_from_rpy({0, 0.02, 0}, 0.2, 0, 0);
  EXPECT_GT(
      (pair_label(a, b, LabelConvention::paper).matrix() - pair_label(a, b, LabelConvention::code).matrix()).norm(),
      1e-3);
}

TEST(Pose, AxisErrorsInMillimetresAndDegrees) {
  const Pose truth = pose_from_rpy({0.010, -0.002, 0.150}, 1 * kDeg, -2 * kDeg, 3 * kDeg);
  const Pose estimate = pose_from_rpy({0.0106, -0.0024, 0.1497}, 1.25 * kDeg, -2.5 * kDeg, 2 * kDeg);
  const AxisErrors e = axis_errors(estimate, truth);
  EXPECT_NEAR(e.x_mm, 0.6, 1e-9);
  EXPECT_NEAR(e.y_mm, 0.4, 1e-9);
  EXPECT_NEAR(e.z_mm, 0.3, 1e-9);
  EXPECT_NEAR(e.roll_deg, 0.25, 1e-9);
  EXPECT_NEAR(e.pitch_deg, 0.5, 1e-9);
  EXPECT_NEAR(e.yaw_deg, 1.0, 1e-9);
  EXPECT_NEAR(e.max_translation_mm(), 0.6, 1e-9);
  EXPECT_NEAR(e.max_rotation_deg(), 1.0, 1e-9);
  // Yaw across +-180 degrees is a small error, not 359 degrees.
  EXPECT_NEAR(
      axis_errors(pose_from_rpy({0, 0, 0}, 0, 0, 179.5 * kDeg), pose_from_rpy({0, 0, 0}, 0, 0, -179.5 * kDeg)).yaw_deg,
      1.0, 1e-9);
}

TEST(Pose, InterpolationOnSe3) {
  std::mt19937 rng(8);
  const Pose a = random_pose(rng), b = random_pose(rng);
  EXPECT_LT((interpolate(a, b, 0.0).matrix() - a.matrix()).norm(), 1e-12);
  EXPECT_LT((interpolate(a, b, 1.0).matrix() - b.matrix()).norm(), 1e-12);
  const Pose half = interpolate(a, b, 0.5);
  EXPECT_LT((half.translation() - (a.translation() + b.translation()) / 2).norm(), 1e-12);
  // Halfway in rotation: equal angles to both ends.
  const double to_a = Eigen::AngleAxisd(half.linear().transpose() * a.linear()).angle();
  const double to_b = Eigen::AngleAxisd(half.linear().transpose() * b.linear()).angle();
  EXPECT_NEAR(to_a, to_b, 1e-9);
}

TEST(Pose, BothOrdersKeepAConsistentEstimateAndCancelAnErrorBlindToTheOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> mm(-0.01, 0.01), rad(-0.1, 0.1);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose delta = pose_from_rpy({mm(rng), mm(rng), mm(rng)}, rad(rng), rad(rng), rad(rng));
    // Swapping the images inverts the label: a consistent pair of estimates is kept.
    EXPECT_LT((average_with_swapped(delta, delta.inverse()).matrix() - delta.matrix()).norm(), 1e-12);
    // The same answer for both orders (a bias, as on identical images) cancels: the
    // rotation exactly, the translation but for the part the rotation turns (|t| angle / 2).
    const Pose bias = pose_from_rpy({mm(rng), mm(rng), mm(rng)}, rad(rng), rad(rng), rad(rng));
    const Pose left = average_with_swapped(bias, bias);
    EXPECT_LT(Eigen::AngleAxisd(left.linear()).angle(), 1e-11);
    EXPECT_LE(left.translation().norm(),
              0.5 * bias.translation().norm() * Eigen::AngleAxisd(bias.linear()).angle() + 1e-12);
  }
}

TEST(Pose, CheckPoseRefusesNanAndNonRotations) {
  Pose p = Pose::Identity();
  EXPECT_NO_THROW(check_pose(p, "start"));
  p.translation().x() = NAN;
  EXPECT_THROW(check_pose(p, "start"), InputError);
  Pose scaled = Pose::Identity();
  scaled.linear() *= 2.0;
  EXPECT_THROW(check_pose(scaled, "start"), InputError);
}

}  // namespace
}  // namespace vkservo::servo
