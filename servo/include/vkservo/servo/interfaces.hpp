#pragma once
// What the servo loop drives: the same interfaces for the simulator and a real arm.
#include <opencv2/core/mat.hpp>

#include "vkservo/servo/pose.hpp"

namespace vkservo::servo {

// Estimates, from the current image, the transform that takes the current pose to the
// reference pose, in the paper's convention: reference = delta x current.
class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  virtual void set_reference(const cv::Mat& reference_image) = 0;
  virtual Pose estimate(const cv::Mat& current_image) = 0;
};

class Camera {
 public:
  virtual ~Camera() = default;
  // Throws InputError when nothing of the scene is visible.
  virtual cv::Mat capture() = 0;
};

// Poses of the end-effector as T_d2e: relative to the default pose.
class Robot {
 public:
  virtual ~Robot() = default;
  virtual Pose pose() const = 0;
  virtual void move_to(const Pose& target) = 0;
};

}  // namespace vkservo::servo
