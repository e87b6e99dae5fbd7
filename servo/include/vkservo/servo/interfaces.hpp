#pragma once
// What the servo loop drives: the same interfaces for the simulator and a real arm.
#include <opencv2/core/mat.hpp>

#include "vkservo/core/pose.hpp"

namespace vkservo::servo {

// Estimates, from the current image, the delta between the current and the reference
// pose as a network trained on `convention()` outputs it (reference = delta x current
// for the paper's convention, current x delta for the code's).
class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  virtual void set_reference(const cv::Mat& reference_image) = 0;
  virtual Pose estimate(const cv::Mat& current_image) = 0;
  virtual LabelConvention convention() const { return LabelConvention::paper; }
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
