#include "vkservo/servo/oracle_estimator.hpp"

namespace vkservo::servo {

OracleEstimator::OracleEstimator(const Robot& robot, const Pose& reference, OracleOptions options)
    : robot_(robot), reference_(reference), options_(options), rng_(options.seed) {}

Pose OracleEstimator::estimate(const cv::Mat&) {
  const Pose truth = pair_label(reference_, robot_.pose(), LabelConvention::paper);
  const Pose scaled = interpolate(Pose::Identity(), truth, options_.scale);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double t = options_.translation_noise_mm * 1e-3, r = options_.rotation_noise_deg * M_PI / 180.0;
  const Eigen::Vector3d rpy = roll_pitch_yaw(scaled.linear());
  return pose_from_rpy(scaled.translation() + Eigen::Vector3d(t * unit(rng_), t * unit(rng_), t * unit(rng_)),
                       rpy.x() + r * unit(rng_), rpy.y() + r * unit(rng_), rpy.z() + r * unit(rng_));
}

}  // namespace vkservo::servo
