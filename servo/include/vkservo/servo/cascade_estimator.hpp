#pragma once
// Several estimators, each trained for a narrower range of pose differences: a wide one
// that brings far starts in (the paper's hard cases), the paper's coarse model, a fine one
// for the last steps. The widest always answers first; each narrower stage takes over when
// the answer so far puts the goal within that stage's reach, so near the goal the finest
// trusted model has the last word and far away no model is asked outside its range.
#include <limits>
#include <memory>
#include <vector>

#include "vkservo/servo/interfaces.hpp"

namespace vkservo::servo {

struct CascadeStage {
  std::unique_ptr<PoseEstimator> estimator;
  // The goal must be within both for this stage to answer (the first stage's is ignored).
  double reach_mm = std::numeric_limits<double>::infinity();
  double reach_deg = std::numeric_limits<double>::infinity();
};

class CascadeEstimator : public PoseEstimator {
 public:
  // Widest first; reaches must shrink from stage to stage. InputError when there are no
  // stages, a stage has no estimator, the reaches do not shrink, or the stages' label
  // conventions differ.
  explicit CascadeEstimator(std::vector<CascadeStage> stages);
  void set_reference(const cv::Mat& reference_image) override;
  Pose estimate(const cv::Mat& current_image) override;
  LabelConvention convention() const override { return stages_.front().estimator->convention(); }

  // Which stage gave the last estimate (0: the widest).
  size_t last_stage() const { return last_stage_; }

 private:
  std::vector<CascadeStage> stages_;
  size_t last_stage_ = 0;
};

}  // namespace vkservo::servo
