#include "network_estimator.hpp"

#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/runtime/error.hpp"
#include "vkservo/servo/servo_loop.hpp"

namespace vkservo::apps {

NetworkEstimator::NetworkEstimator(runtime::Context& context, network::NetworkDesc desc, bool both_orders)
    : preprocess_(desc.preprocess),
      channels_(desc.channels),
      height_(desc.height),
      width_(desc.width),
      convention_(desc.convention),
      both_orders_(both_orders),
      program_(context, std::move(desc)) {}

std::vector<float> NetworkEstimator::prepare(const cv::Mat& image) const {
  return network::preprocess(image, preprocess_, channels_, height_, width_);
}

void NetworkEstimator::set_reference(const cv::Mat& reference_image) {
  if (both_orders_) reference_features_ = program_.encode_features(prepare(reference_image));
  else program_.encode_reference(prepare(reference_image));
}

servo::Pose NetworkEstimator::estimate(const cv::Mat& current_image) {
  if (!both_orders_) return network::decode_pose(program_.estimate(prepare(current_image)), convention_).delta;
  if (reference_features_.empty()) throw InputError("estimate() before set_reference()");
  const std::vector<float> current = program_.encode_features(prepare(current_image));
  return servo::average_with_swapped(network::decode_pose(program_.run_head(reference_features_, current), convention_).delta,
                                     network::decode_pose(program_.run_head(current, reference_features_), convention_).delta);
}

CascadeEstimator::CascadeEstimator(runtime::Context& context, network::NetworkDesc coarse, network::NetworkDesc fine,
                                   bool both_orders, double reach_mm, double reach_deg)
    : coarse_(context, std::move(coarse), both_orders),
      fine_(context, std::move(fine), both_orders),
      reach_mm_(reach_mm),
      reach_deg_(reach_deg) {
  if (coarse_.convention() != fine_.convention())
    throw InputError("the fine model's label convention (" + servo::convention_name(fine_.convention()) +
                     ") differs from the coarse model's (" + servo::convention_name(coarse_.convention()) + ")");
}

void CascadeEstimator::set_reference(const cv::Mat& reference_image) {
  coarse_.set_reference(reference_image);
  fine_.set_reference(reference_image);
}

servo::Pose CascadeEstimator::estimate(const cv::Mat& current_image) {
  const servo::Pose coarse = coarse_.estimate(current_image);
  const bool within_reach = servo::translation_mm(coarse) <= reach_mm_ && servo::rotation_deg(coarse) <= reach_deg_;
  return within_reach ? fine_.estimate(current_image) : coarse;
}

}  // namespace vkservo::apps
