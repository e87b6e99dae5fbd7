#pragma once
// A PoseEstimator that knows the truth (for tests and for judging the loop): it reads
// the robot's true pose, computes the exact delta to the reference pose, scales it
// (a bias: 0.5 always undershoots by half) and adds per-axis noise drawn uniformly in
// +-translation_noise_mm and +-rotation_noise_deg (the paper's single-shot claim is an
// error below 0.6 mm and 0.4 degrees).
#include <functional>
#include <random>

#include "vkservo/servo/interfaces.hpp"

namespace vkservo::servo {

struct OracleOptions {
  double translation_noise_mm = 0.0;  // per axis, uniform in +-this
  double rotation_noise_deg = 0.0;    // per axis (roll, pitch, yaw)
  double scale = 1.0;                 // fraction of the true delta reported
  uint32_t seed = 1;
  // When > 0: a delta farther than this (mm) is reported shrunk by (this / distance)^2, as a
  // network does beyond its trained range (at 6 mm: a goal 20 mm off reported 1.8 mm off),
  // the estimate growing as the robot comes closer.
  double saturation_mm = 0.0;
};

class OracleEstimator : public PoseEstimator {
 public:
  // `reference` and the robot's poses are T_d2e poses.
  OracleEstimator(const Robot& robot, const Pose& reference, OracleOptions options);
  void set_reference(const cv::Mat&) override {}
  Pose estimate(const cv::Mat&) override;

 private:
  const Robot& robot_;
  Pose reference_;
  OracleOptions options_;
  std::mt19937 rng_;
};

}  // namespace vkservo::servo
