#include "network_estimator.hpp"

#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"

namespace vkservo::apps {

NetworkEstimator::NetworkEstimator(runtime::Context& context, network::NetworkDesc desc)
    : preprocess_(desc.preprocess),
      channels_(desc.channels),
      height_(desc.height),
      width_(desc.width),
      convention_(desc.convention),
      program_(context, std::move(desc)) {}

std::vector<float> NetworkEstimator::prepare(const cv::Mat& image) const {
  return network::preprocess(image, preprocess_, channels_, height_, width_);
}

void NetworkEstimator::set_reference(const cv::Mat& reference_image) { program_.encode_reference(prepare(reference_image)); }

servo::Pose NetworkEstimator::estimate(const cv::Mat& current_image) {
  return network::decode_pose(program_.estimate(prepare(current_image)), convention_).delta;
}

}  // namespace vkservo::apps
