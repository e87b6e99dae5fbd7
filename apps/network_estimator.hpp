#pragma once
// The Siamese network as the servo loop's PoseEstimator: the reference image encoded
// once, one arm plus the head per iteration. With `both_orders` the head also runs on
// the swapped pair and the two are averaged (servo::average_with_swapped): a second head
// run, a few percent of an iteration.
#include <memory>

#include "vkservo/network/siamese_program.hpp"
#include "vkservo/servo/interfaces.hpp"

namespace vkservo::apps {

class NetworkEstimator : public servo::PoseEstimator {
 public:
  NetworkEstimator(runtime::Context& context, network::NetworkDesc desc, bool both_orders = true);
  void set_reference(const cv::Mat& reference_image) override;
  servo::Pose estimate(const cv::Mat& current_image) override;
  servo::LabelConvention convention() const override { return convention_; }
  network::SiameseProgram& program() { return program_; }

 private:
  std::vector<float> prepare(const cv::Mat& image) const;
  network::PreprocessSpec preprocess_;
  uint32_t channels_, height_, width_;
  servo::LabelConvention convention_;
  bool both_orders_;
  std::vector<float> reference_features_;
  network::SiameseProgram program_;
};

// Two networks: a coarse one for the paper's range and a fine one for the last steps
// (trained on `vkservo dataset --group` pairs: small moves and yaw, no tilt between the
// images, so it is meant for runs with the tilt known). The fine one answers when the
// coarse estimate puts the goal within reach_mm and reach_deg.
class CascadeEstimator : public servo::PoseEstimator {
 public:
  CascadeEstimator(runtime::Context& context, network::NetworkDesc coarse, network::NetworkDesc fine,
                   bool both_orders = true, double reach_mm = 3.0, double reach_deg = 2.5);
  void set_reference(const cv::Mat& reference_image) override;
  servo::Pose estimate(const cv::Mat& current_image) override;
  servo::LabelConvention convention() const override { return coarse_.convention(); }
  NetworkEstimator& coarse() { return coarse_; }  // e.g. for runs without the fine model

 private:
  NetworkEstimator coarse_, fine_;
  double reach_mm_, reach_deg_;
};

}  // namespace vkservo::apps
