#pragma once
// The network's 7 outputs as a rigid transform.
//
// Layout: (tx, ty, tz) in metres, then a quaternion (qw, qx, qy, qz), normalised here
// (the PyTorch models normalise it too; a model without that step still works).
// What the transform means depends on the label convention the model was trained with
// (network_desc.hpp): for images A (reference) and B (current), taken at poses T_A and
// T_B (each T_d2e: default pose -> end-effector pose),
//   paper: delta = T_A x T_B^-1, so the reference pose is delta x T_B;
//   code:  delta = T_B^-1 x T_A, so the reference pose is T_B x delta.
#include <Eigen/Geometry>

#include "vkservo/network/network_desc.hpp"
#include "vkservo/network/siamese_program.hpp"

namespace vkservo::network {

struct PoseEstimate {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // metres
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  LabelConvention convention = LabelConvention::paper;

  Eigen::Isometry3d delta() const;
  // The pose at which the reference image was taken, given the current one.
  Eigen::Isometry3d target(const Eigen::Isometry3d& current) const;
};

// InputError when the outputs are not finite or the quaternion is (nearly) zero.
PoseEstimate decode_pose(const PoseVector& outputs, LabelConvention convention);

// Roll, pitch, yaw in radians with R = Rz(yaw) * Ry(pitch) * Rx(roll) (ZYX, as robot
// controllers and the paper's error tables use).
Eigen::Vector3d roll_pitch_yaw(const Eigen::Matrix3d& rotation);

}  // namespace vkservo::network
