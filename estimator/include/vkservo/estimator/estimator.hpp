#pragma once
// vkservo::Estimator: what a user of the library wants from it. Open a model (and
// optionally the wide and fine models of the cascade) on a Vulkan device, give it the
// reference image once, then camera frames; get poses with timings.
//
//   vkservo::Estimator estimator({.model = "models/paper-w025.onnx"});
//   estimator.set_reference(cv::imread("reference.png"));
//   vkservo::PoseEstimate e = estimator.estimate(cv::imread("frame.png"));
//   robot.move_to(e.target(robot.pose()));
//
// Images are 8-bit BGR (or grey) as OpenCV gives them; each model resizes them to its
// input. The servo loop takes the estimator through servo_estimator().
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "vkservo/core/error.hpp"  // what it throws: InputError, ModelError, DeviceError
#include "vkservo/core/pose.hpp"
#include "vkservo/estimator/network_estimator.hpp"
#include "vkservo/network/kernel_policy.hpp"
#include "vkservo/runtime/context.hpp"
#include "vkservo/servo/camera_geometry.hpp"
#include "vkservo/servo/cascade_estimator.hpp"

namespace vkservo {

struct EstimatorOptions {
  // The paper's network (the cascade's coarse stage): an ONNX export (tools/export_onnx.py,
  // or any two-input Siamese export the importer takes). Required.
  std::string model;
  // Optional stages (network_estimator.hpp, ModelFiles): far starts, and the last steps.
  std::string wide_model, fine_model;
  // Vulkan: device (index or name substring), validation, cache directory, limits.
  // Default: runtime::ContextOptions::from_environment() (VKSERVO_DEVICE, ...).
  std::optional<runtime::ContextOptions> context;
  // Kernel variants and tuning. Default: network::KernelPolicy::from_environment()
  // (VKSERVO_CONV_KERNEL, VKSERVO_TUNE, ...).
  std::optional<network::KernelPolicy> kernels;
  // How weights and activations are held on the device: fp32, fp16_weights (half the
  // weight bytes) or fp16 (the activations too); arithmetic stays fp32
  // (network/kernel_policy.hpp). Set, it replaces the kernels' precision.
  std::optional<network::Precision> precision;
  // Estimate from both orders of each pair and average them (a second head run).
  bool both_orders = true;
  // The level-base prior (servo/known_tilt.hpp): the base does not tilt, so the tilt of the
  // pose to reach is the reference's, from the arm's kinematics. Used by estimate() when
  // the reference's and the current robot poses are given; the camera's geometry is needed.
  std::optional<servo::CameraGeometry> level_base;
};

struct PoseEstimate {
  // The estimated delta between the current and the reference pose, as the model gives it
  // under `convention` (core/pose.hpp).
  Pose delta = Pose::Identity();
  LabelConvention convention = LabelConvention::paper;
  // Which model answered: "wide", "coarse" or "fine".
  std::string stage = "coarse";
  // Milliseconds: resizing and normalising the image on the host; the network's
  // submissions on the device (wall clock, waits included); the whole call.
  double preprocess_ms = 0, device_ms = 0, total_ms = 0;
  // The pose to move the robot to (T_d2e), given where it is now.
  Pose target(const Pose& current) const { return reference_from_label(delta, current, convention); }
};

class Estimator {
 public:
  // Opens the device and loads every model (ModelError naming the file and node on a bad
  // model, InputError on bad options, DeviceError without a usable device).
  explicit Estimator(EstimatorOptions options);
  // On a context the caller owns (and keeps alive longer than the estimator).
  Estimator(runtime::Context& context, EstimatorOptions options);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  // The image of the pose to return to. With the level-base prior, also the robot's
  // pose when it was taken.
  void set_reference(const cv::Mat& reference_image, std::optional<Pose> reference_pose = std::nullopt);
  bool has_reference() const { return has_reference_; }
  // The delta from the current image to the reference (InputError before
  // set_reference()). With the level-base prior and both robot poses known, the delta
  // is corrected so that target() has the reference's tilt.
  PoseEstimate estimate(const cv::Mat& current_image, std::optional<Pose> current_pose = std::nullopt);
  // One pair on its own; the reference becomes `reference_image`.
  PoseEstimate estimate_pair(const cv::Mat& reference_image, const cv::Mat& current_image);

  // The cascade as the servo loop's estimator (servo::run_servo); the loop applies the
  // level-base prior itself (ServoRun::known_tilt).
  servo::PoseEstimator& servo_estimator() { return *cascade_; }
  // The paper's network alone (the coarse stage), e.g. for per-pair evaluations.
  NetworkEstimator& coarse() { return *coarse_; }
  const network::NetworkDesc& model() const { return coarse_->program().desc(); }
  const std::vector<std::string>& stage_names() const { return stage_names_; }
  // The stage that gave the cascade's last estimate, also through servo_estimator().
  const std::string& last_stage_name() const { return stage_names_[cascade_->last_stage()]; }
  const runtime::DeviceInfo& device() const { return context_->info(); }
  runtime::Context& context() { return *context_; }
  const EstimatorOptions& options() const { return options_; }

 private:
  void load();
  EstimatorOptions options_;
  std::unique_ptr<runtime::Context> owned_context_;
  runtime::Context* context_;
  std::unique_ptr<servo::CascadeEstimator> cascade_;
  NetworkEstimator* coarse_ = nullptr;     // owned by cascade_
  std::vector<NetworkEstimator*> stages_;  // owned by cascade_, widest first
  std::vector<std::string> stage_names_;
  std::optional<Pose> reference_pose_;
  bool has_reference_ = false;
};

}  // namespace vkservo
