#include "vkservo/estimator/estimator.hpp"

#include <chrono>
#include <limits>

#include "vkservo/core/error.hpp"
#include "vkservo/estimator/model_files.hpp"
#include "vkservo/network/onnx_import.hpp"
#include "vkservo/servo/known_tilt.hpp"

namespace vkservo {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

Estimator::Estimator(EstimatorOptions options)
    : options_(std::move(options)),
      owned_context_(std::make_unique<runtime::Context>(
          options_.context ? *options_.context : runtime::ContextOptions::from_environment())),
      context_(owned_context_.get()) {
  load();
}

Estimator::Estimator(runtime::Context& context, EstimatorOptions options)
    : options_(std::move(options)), context_(&context) {
  load();
}

Estimator::~Estimator() = default;

void Estimator::load() {
  if (options_.model.empty())
    throw InputError("the estimator needs a model (EstimatorOptions::model, --model): the paper's network as ONNX");
  // Every model is imported and planned on the device before any image is given.
  network::KernelPolicy kernels = options_.kernels ? *options_.kernels : network::KernelPolicy::from_environment();
  if (options_.precision) kernels.precision = *options_.precision;
  auto add = [&](const std::string& path, const char* name, double reach_mm, double reach_deg,
                 std::vector<servo::CascadeStage>& stages) {
    auto stage = std::make_unique<NetworkEstimator>(*context_, network::import_onnx(find_model(path).string()),
                                                    options_.both_orders, kernels);
    stages_.push_back(stage.get());
    stage_names_.push_back(name);
    stages.push_back({std::move(stage), reach_mm, reach_deg});
  };
  std::vector<servo::CascadeStage> stages;
  constexpr double kAnywhere = std::numeric_limits<double>::infinity();
  if (!options_.wide_model.empty()) add(options_.wide_model, "wide", kAnywhere, kAnywhere, stages);
  add(options_.model, "coarse", kCoarseReachMm, kCoarseReachDeg, stages);
  coarse_ = stages_.back();
  if (!options_.fine_model.empty()) add(options_.fine_model, "fine", kFineReachMm, kFineReachDeg, stages);
  cascade_ = std::make_unique<servo::CascadeEstimator>(std::move(stages));
}

void Estimator::set_reference(const cv::Mat& reference_image, std::optional<Pose> reference_pose) {
  has_reference_ = false;
  cascade_->set_reference(reference_image);
  reference_pose_ = reference_pose;
  has_reference_ = true;
}

PoseEstimate Estimator::estimate(const cv::Mat& current_image, std::optional<Pose> current_pose) {
  if (!has_reference_)
    throw InputError("estimate() before set_reference(): give the estimator the reference image first");
  double preprocess_before = 0, device_before = 0;
  for (const NetworkEstimator* stage : stages_)
    preprocess_before += stage->preprocess_ms(), device_before += stage->device_ms();
  const auto start = Clock::now();
  PoseEstimate result;
  result.convention = cascade_->convention();
  result.delta = cascade_->estimate(current_image);
  result.stage = stage_names_[cascade_->last_stage()];
  if (options_.level_base && reference_pose_ && current_pose) {
    const servo::KnownTilt tilt = servo::KnownTilt::of_reference(*reference_pose_, *options_.level_base);
    const Pose target = servo::with_known_tilt(result.target(*current_pose), tilt);
    result.delta = pair_label(target, *current_pose, result.convention);
  }
  result.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  for (const NetworkEstimator* stage : stages_)
    result.preprocess_ms += stage->preprocess_ms(), result.device_ms += stage->device_ms();
  result.preprocess_ms -= preprocess_before;
  result.device_ms -= device_before;
  return result;
}

PoseEstimate Estimator::estimate_pair(const cv::Mat& reference_image, const cv::Mat& current_image) {
  set_reference(reference_image);
  return estimate(current_image);
}

}  // namespace vkservo
