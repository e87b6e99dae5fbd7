#include "vkservo/servo/sim/camera_model.hpp"

#include <cmath>
#include <sstream>

#include "vkservo/runtime/error.hpp"

namespace vkservo::servo::sim {

double CameraModel::focal_px() const { return (width / 2.0) / std::tan(horizontal_fov_deg * M_PI / 360.0); }

cv::Matx33d CameraModel::intrinsics() const {
  const double f = focal_px();
  return {f, 0, (width - 1) / 2.0, 0, f, (height - 1) / 2.0, 0, 0, 1};
}

Pose CameraModel::world_from_default() const {
  // z down: a half turn about x.
  return make_pose({0, 0, height_above_connector_m}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())));
}

void CameraModel::validate() const {
  auto check = [](double value, const char* what) {
    if (!(value >= 0 && value <= 1)) {
      std::ostringstream text;
      text << what << " must lie in [0, 1], not " << value;
      throw InputError(text.str());
    }
  };
  check(ring_light, "the camera's ring light (--ring-light)");
  check(gloss, "the scene's gloss under it (--gloss)");
}

Pose CameraModel::world_from_camera(const Pose& t_d2e) const { return world_from_default() * t_d2e * ee_to_camera; }

}  // namespace vkservo::servo::sim
