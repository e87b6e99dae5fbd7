#pragma once
// Where the camera is and how it projects: the paper's 640x480 camera with a 70 degree
// horizontal field of view, mounted on the side of the end-effector (so a rotation of the
// end-effector also moves the camera). Geometry only: what lights the scene belongs to the
// simulator (sim::CameraModel), so the servo's priors (known_tilt.hpp) work for a real
// camera as well.
//
// Frames: the world has the scene plane at z = 0 (x right, y up seen from above), the
// female connector at the origin. The default end-effector pose is 15 cm above it with
// its z-axis pointing straight down. Robot poses are T_d2e (default -> end-effector);
// the end-effector in the world is T_world_default x T_d2e, the camera
// T_world_default x T_d2e x T_ee_camera (OpenCV camera axes: z forward, x right, y down).
#include <opencv2/core/matx.hpp>

#include "vkservo/core/pose.hpp"

namespace vkservo::servo {

struct CameraGeometry {
  int width = 640, height = 480;
  double horizontal_fov_deg = 70.0;
  double height_above_connector_m = 0.15;  // of the default pose
  // The camera 30 mm to the side of the tool axis, looking along it.
  Pose ee_to_camera = make_pose({0.030, 0.0, 0.0}, Eigen::Quaterniond::Identity());

  double focal_px() const;
  // Intrinsics with pixel centres at integer coordinates (OpenCV's convention).
  cv::Matx33d intrinsics() const;
  Pose world_from_default() const;
  // The camera in the world for an end-effector pose T_d2e.
  Pose world_from_camera(const Pose& t_d2e) const;
};

}  // namespace vkservo::servo
