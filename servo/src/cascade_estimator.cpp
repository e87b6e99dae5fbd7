#include "vkservo/servo/cascade_estimator.hpp"

#include <string>

#include "vkservo/core/error.hpp"
#include "vkservo/servo/servo_loop.hpp"  // translation_mm, rotation_deg

namespace vkservo::servo {

CascadeEstimator::CascadeEstimator(std::vector<CascadeStage> stages) : stages_(std::move(stages)) {
  if (stages_.empty()) throw InputError("a cascade of estimators needs at least one stage");
  for (size_t k = 0; k < stages_.size(); ++k) {
    const CascadeStage& s = stages_[k];
    if (!s.estimator) throw InputError("cascade stage " + std::to_string(k) + " has no estimator");
    if (s.estimator->convention() != stages_.front().estimator->convention())
      throw InputError("cascade stage " + std::to_string(k) + "'s label convention (" +
                       convention_name(s.estimator->convention()) + ") differs from the first stage's (" +
                       convention_name(stages_.front().estimator->convention()) + ")");
    if (k >= 2 && !(s.reach_mm <= stages_[k - 1].reach_mm && s.reach_deg <= stages_[k - 1].reach_deg))
      throw InputError("cascade stage " + std::to_string(k) + "'s reach (" + std::to_string(s.reach_mm) + " mm, " +
                       std::to_string(s.reach_deg) + " deg) is wider than the stage before it");
    if (k >= 1 && !(s.reach_mm >= 0 && s.reach_deg >= 0))
      throw InputError("cascade stage " + std::to_string(k) + "'s reach must not be negative");
  }
}

void CascadeEstimator::set_reference(const cv::Mat& reference_image) {
  for (CascadeStage& s : stages_) s.estimator->set_reference(reference_image);
}

Pose CascadeEstimator::estimate(const cv::Mat& current_image) {
  Pose answer = stages_.front().estimator->estimate(current_image);
  last_stage_ = 0;
  for (size_t k = 1; k < stages_.size(); ++k) {
    if (translation_mm(answer) > stages_[k].reach_mm || rotation_deg(answer) > stages_[k].reach_deg) break;
    answer = stages_[k].estimator->estimate(current_image);
    last_stage_ = k;
  }
  return answer;
}

}  // namespace vkservo::servo
