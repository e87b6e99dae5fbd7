#pragma once
// The paper's camera: 640x480, 70 degrees horizontal field of view, mounted on the side
// of the end-effector (so a rotation of the end-effector also moves the camera).
//
// Frames: the world has the scene plane at z = 0 (x right, y up seen from above), the
// female connector at the origin. The default end-effector pose is 15 cm above it with
// its z-axis pointing straight down. Robot poses are T_d2e (default -> end-effector);
// the end-effector in the world is T_world_default x T_d2e, the camera
// T_world_default x T_d2e x T_ee_camera (OpenCV camera axes: z forward, x right, y down).
#include <opencv2/core/matx.hpp>

#include "vkservo/servo/pose.hpp"

namespace vkservo::servo::sim {

struct CameraModel {
  int width = 640, height = 480;
  double horizontal_fov_deg = 70.0;
  double height_above_connector_m = 0.15;  // of the default pose
  // The camera 30 mm to the side of the tool axis, looking along it.
  Pose ee_to_camera = make_pose({0.030, 0.0, 0.0}, Eigen::Quaterniond::Identity());
  // The paper's camera carries 4 LEDs beside the lens. Lit from the camera, the scene
  // brightens towards the camera's foot on the plane (falling as cos/r^2), and its
  // satin finish shows a highlight there. Both stay put in the image when the camera
  // moves sideways and travel with the scene when it tilts: the cue that tells a
  // sideways move from a tilt, which the flat scene's geometry barely does.
  // The shipped models were trained with 0.5 and 0.5; 0 and 0 light the scene evenly.
  double ring_light = 0.5;  // 0..1: share of the light that comes from the LEDs
  double gloss = 0.5;       // 0..1: how far their highlight whitens what it falls on

  double focal_px() const;
  // Intrinsics with pixel centres at integer coordinates (OpenCV's convention).
  cv::Matx33d intrinsics() const;
  Pose world_from_default() const;
  // The camera in the world for an end-effector pose T_d2e.
  Pose world_from_camera(const Pose& t_d2e) const;
  bool lit_from_camera() const { return ring_light > 0 || gloss > 0; }
  void validate() const;  // InputError naming a ring light or gloss outside [0, 1]
};

}  // namespace vkservo::servo::sim
