#include "vkservo/network/pose_output.hpp"

#include <cmath>

#include "vkservo/runtime/error.hpp"

namespace vkservo::network {

Eigen::Isometry3d PoseEstimate::delta() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation.toRotationMatrix();
  t.translation() = translation;
  return t;
}

Eigen::Isometry3d PoseEstimate::target(const Eigen::Isometry3d& current) const {
  return convention == LabelConvention::paper ? delta() * current : current * delta();
}

PoseEstimate decode_pose(const PoseVector& v, LabelConvention convention) {
  for (float x : v)
    if (!std::isfinite(x)) throw InputError("the network's output is not finite (NaN or infinity)");
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (q.norm() < 1e-6) throw InputError("the network's quaternion output is zero: no rotation can be read from it");
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one of the two equal quaternions, for stable printing
  return {Eigen::Vector3d(v[0], v[1], v[2]), q, convention};
}

Eigen::Vector3d roll_pitch_yaw(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

}  // namespace vkservo::network
