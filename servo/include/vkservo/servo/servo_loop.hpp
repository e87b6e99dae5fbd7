#pragma once
// The servo loop: capture, estimate the delta to the reference pose, command
// T_target = delta x T_current (the paper's convention; T_current x delta for the code's),
// or a part of that step, until the estimate says the reference is reached, or a limit
// is hit.
//
// Far from the goal the loop takes `gain` of each estimated step. Once the estimated
// step is within the fine radius it takes `fine_gain` of it: each new image then averages
// into the pose (a first-order filter), so the final error is well below the error of
// one estimate. Every move is capped at max_step_mm / max_step_deg. It stops (converged) when, after at least
// `min_fine_iterations` fine steps, the estimated step is below the stop thresholds.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vkservo/servo/interfaces.hpp"
#include "vkservo/servo/known_tilt.hpp"

namespace vkservo::servo {

struct ServoOptions {
  double gain = 1.0;
  double fine_gain = 0.3;
  double fine_translation_mm = 2.0, fine_rotation_deg = 1.0;
  double stop_translation_mm = 1.0, stop_rotation_deg = 0.6;
  // 10, not 8: the network's estimates undershoot. B1's iterative trial 10 came within the
  // fine radius 2.9 mm off in x (its estimate said 2.0) and closed x0.83 an image at gain
  // 0.3 (estimates ~0.6 of the truth): 8 fine steps left it 0.61 mm off, outside the
  // insertion tolerance; with 10 it inserts.
  int min_fine_iterations = 10;
  // Trust region: a network is accurate only within the pose differences it was trained
  // on (the paper's: up to 10 mm and 20 degrees), so far from the goal, where its estimate
  // is a direction more than a distance, each move is at most this long.
  double max_step_mm = 10, max_step_deg = 10;
  // Drift: once the estimate says the goal is within the fine radius, a consistent
  // estimator keeps the robot near there; if the robot has since moved farther than this
  // (the estimate does not shrink as it moves, e.g. along a direction the camera cannot
  // tell apart), the run ends as diverged instead of wandering off.
  double max_fine_drift_mm = 5, max_fine_drift_deg = 2.5;
  int max_iterations = 60;
  // Diverged: the estimated step grew this many iterations in a row (outside the fine
  // radius), or a command would leave this box around the default pose (or, from a start
  // outside it, move farther out). 8, not 4: from beyond its trained range the network
  // reports a few mm where the goal is 10-25 mm off, and its estimate grows as the robot
  // comes into that range (B2's iterative trials 12 and 15 grew 4 times while their true
  // error fell from 18 to 10 and 24 to 7.5 mm, and insert when let on).
  int growth_limit = 8;
  double workspace_mm = 150, workspace_deg = 60;

  void validate() const;  // InputError naming a gain outside (0, 1] or a limit below 1
};

enum class ServoStatus { converged, diverged, not_converged };
std::string status_name(ServoStatus status);

struct ServoIteration {
  int index = 0;
  Pose pose;                         // where the robot was when the image was taken
  Pose estimate;                     // the estimated delta to the reference
  Pose command;                      // where the robot was sent
  double step_mm = 0, step_deg = 0;  // size of the estimated delta
  bool fine = false;
  std::optional<AxisErrors> error;  // of `pose` against the true reference, when known
};

struct ServoResult {
  ServoStatus status = ServoStatus::not_converged;
  std::string reason;
  std::vector<ServoIteration> iterations;
  Pose final_pose = Pose::Identity();
  std::optional<AxisErrors> final_error;  // against the true reference, when known
  std::vector<cv::Mat> images;            // one per iteration when asked for
};

struct ServoRun {
  ServoOptions options;
  std::optional<Pose> true_reference;  // the simulator knows it: errors get logged
  bool keep_images = false;
  // The reference's tilt, when the base is level (known_tilt.hpp): every estimate's tilt is
  // replaced by it and the image's evidence goes into x and y.
  std::optional<KnownTilt> known_tilt;
  std::function<void(const ServoIteration&)> on_iteration;  // e.g. print each one
};

// InputError (bad pose, bad options) is thrown; a camera that sees nothing or an
// estimate that is not a pose ends the run as diverged with the reason.
ServoResult run_servo(const cv::Mat& reference_image, PoseEstimator& estimator, Camera& camera, Robot& robot,
                      const ServoRun& run);

// Size of a transform: translation norm in mm and rotation angle in degrees.
double translation_mm(const Pose& pose);
double rotation_deg(const Pose& pose);

}  // namespace vkservo::servo
