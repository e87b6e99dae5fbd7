#pragma once
// Pose maths (Eigen, metres and radians inside, mm and degrees in reports).
//
// A sample's label is T_d2e: the transform from the default pose to the end-effector
// pose at which its image was taken. For a pair (A = reference, B = current) the network
// is trained on one of two labels, which the paper's text and the authors' code write
// differently:
//   paper: T_delta = T_A x T_B^-1, and the reference pose is T_delta x T_B;
//   code:  T_delta = T_B^-1 x T_A, and the reference pose is T_B x T_delta.
// Used by network/ (pose output) and servo/ alike; depends on Eigen only.
#include <Eigen/Geometry>

#include <array>
#include <string>

namespace vkservo {

using Pose = Eigen::Isometry3d;
using PoseVector7 = std::array<double, 7>;  // tx, ty, tz (m), qw, qx, qy, qz

enum class LabelConvention { paper, code };
std::string convention_name(LabelConvention convention);  // "paper (T_delta = T_A x T_B^-1)", ...

Pose make_pose(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation);
// Translation in metres; rotation R = Rz(yaw) Ry(pitch) Rx(roll), radians.
Pose pose_from_rpy(const Eigen::Vector3d& translation, double roll, double pitch, double yaw);
// Roll, pitch, yaw in radians of R = Rz(yaw) Ry(pitch) Rx(roll) (ZYX, as robot
// controllers and the paper's error tables use).
Eigen::Vector3d roll_pitch_yaw(const Eigen::Matrix3d& rotation);

// To and from the network's 7-vector; the quaternion is normalised (w >= 0) on the way
// in. InputError when a value is not finite or the quaternion is (nearly) zero.
PoseVector7 to_vector(const Pose& pose);
Pose from_vector(const PoseVector7& vector);

Pose pair_label(const Pose& reference, const Pose& current, LabelConvention convention);
Pose reference_from_label(const Pose& label, const Pose& current, LabelConvention convention);

// Per-axis absolute errors as the paper reports them: translation in mm, and the
// difference of the ZYX Euler angles in degrees (wrapped to [0, 180]).
struct AxisErrors {
  double x_mm = 0, y_mm = 0, z_mm = 0;
  double roll_deg = 0, pitch_deg = 0, yaw_deg = 0;
  double max_translation_mm() const;  // NaN when any axis is
  double max_rotation_deg() const;
};
AxisErrors axis_errors(const Pose& estimate, const Pose& truth);

// A fraction of the way from `from` to `to` on SE(3): slerp of the rotation, straight
// line of the translation (fraction 1 gives `to`).
Pose interpolate(const Pose& from, const Pose& to, double fraction);

// Both orders of a pair: swapping the images inverts the label (either convention), so
// the midpoint of `forward` and the inverse of `swapped` keeps what the two estimates
// agree on and cancels an error that does not turn with the order — e.g. a network's
// bias on two identical images, which would otherwise be where a servo loop settles.
Pose average_with_swapped(const Pose& forward, const Pose& swapped);

// InputError naming `what` when any entry is NaN or infinite, or the rotation is not one.
void check_pose(const Pose& pose, const std::string& what);

}  // namespace vkservo
