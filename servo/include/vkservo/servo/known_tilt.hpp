#pragma once
// A prior for a connector on a level base, as in the paper's rig: the base does not tilt
// between the reference image and now, so the tilt (roll and pitch) of the pose to reach
// is known from the arm's kinematics — the tool axis the reference image was taken with.
// Only x, y, z and yaw are left to the image.
//
// Why it helps: seen from 15 cm, a 1 mm move sideways and a 0.32 degree tilt shift the
// image alike (docs/evaluation.md), and a network trained on both splits the shift
// between them unreliably. Given the tilt, the estimate is read as what it says about
// the image: the target keeps its yaw, takes the known tilt, and its translation is
// solved so that the base plane appears where the estimated target would see it.
#include <Eigen/Core>

#include "vkservo/core/pose.hpp"
#include "vkservo/servo/camera_geometry.hpp"

namespace vkservo::servo {

struct KnownTilt {
  // The tool's z-axis at the reference, in the default frame (need not be unit length).
  Eigen::Vector3d reference_axis = Eigen::Vector3d::UnitZ();
  // Intrinsics, camera mount and where the base plane is (world z = 0).
  CameraGeometry camera;
  // Tilt disagreement up to which the estimate's tilt is read as a sideways move. The
  // look-alike holds for small turns; far from the goal the coarse network's tilt can be
  // several degrees off, and each degree would become ~2.6 mm of move (from 15 cm). Beyond
  // this the re-solved shift is scaled down to what this many degrees give.
  double max_resolved_tilt_deg = 2.0;

  static KnownTilt of_reference(const Pose& reference, const CameraGeometry& camera = {});
};

// The pose with the known tilt nearest to `estimated_target` (the smallest turn that
// brings its tool axis onto the reference's), translated so that a grid of image points
// on the base plane project where they do from `estimated_target` (least squares). When
// the estimated target does not see the plane, only the tilt is replaced. When its tilt
// is more than `max_resolved_tilt_deg` off, the change of translation is scaled by
// max_resolved_tilt_deg / disagreement.
Pose with_known_tilt(const Pose& estimated_target, const KnownTilt& tilt);

}  // namespace vkservo::servo
