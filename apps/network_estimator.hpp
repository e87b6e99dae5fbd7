#pragma once
// The Siamese network as the servo loop's PoseEstimator: the reference image encoded
// once, one arm plus the head per iteration. With `both_orders` the head also runs on
// the swapped pair and the two are averaged (average_with_swapped): a second head
// run, a few percent of an iteration.
#include <memory>
#include <string>
#include <vector>

#include "vkservo/network/siamese_program.hpp"
#include "vkservo/servo/cascade_estimator.hpp"
#include "vkservo/servo/interfaces.hpp"

namespace vkservo::apps {

class NetworkEstimator : public servo::PoseEstimator {
 public:
  NetworkEstimator(runtime::Context& context, network::NetworkDesc desc, bool both_orders = true,
                   const network::KernelPolicy& policy = network::KernelPolicy::from_environment());
  void set_reference(const cv::Mat& reference_image) override;
  Pose estimate(const cv::Mat& current_image) override;
  LabelConvention convention() const override { return convention_; }
  network::SiameseProgram& program() { return program_; }

 private:
  std::vector<float> prepare(const cv::Mat& image) const;
  network::PreprocessSpec preprocess_;
  uint32_t channels_, height_, width_;
  LabelConvention convention_;
  bool both_orders_;
  std::vector<float> reference_features_;
  network::SiameseProgram program_;
};

// The models as one estimator (servo::CascadeEstimator), widest first:
//  - wide (optional): trained on far pose differences (`vkservo dataset --radius-mm ...`),
//    answers while the goal is beyond the coarse model's reach; for the hard cases;
//  - coarse: the paper's model and range;
//  - fine (optional): trained on `vkservo dataset --group` pairs (small moves and yaw, no
//    tilt between the images), so meant for runs with the tilt known; answers when the
//    coarse estimate puts the goal within its reach.
struct ModelFiles {
  std::string wide, coarse, fine;  // ONNX paths; empty: no such stage
};
// The coarse model's pairs differ by up to ~14 mm and 20 deg of yaw; it still steers from
// 30 mm (the iterative trials), so it takes over a little beyond its training range.
constexpr double kCoarseReachMm = 20, kCoarseReachDeg = 15;
// The fine model's pairs differ by up to 5 mm per axis and 3 deg: inside that, with margin.
constexpr double kFineReachMm = 3, kFineReachDeg = 2.5;
struct NetworkCascade {
  std::unique_ptr<servo::CascadeEstimator> estimator;
  NetworkEstimator* coarse = nullptr;  // owned by estimator: the paper's one network on its own
  std::vector<std::string> stage_names;  // per stage: "wide", "coarse", "fine"
};
NetworkCascade make_network_cascade(runtime::Context& context, const ModelFiles& files, bool both_orders = true);

}  // namespace vkservo::apps
