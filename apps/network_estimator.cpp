#include "network_estimator.hpp"

#include "kernel_options.hpp"

#include "vkservo/network/onnx_import.hpp"
#include "vkservo/network/pose_output.hpp"
#include "vkservo/network/preprocess.hpp"
#include "vkservo/core/error.hpp"
#include "vkservo/servo/servo_loop.hpp"

namespace vkservo::apps {

NetworkEstimator::NetworkEstimator(runtime::Context& context, network::NetworkDesc desc, bool both_orders,
                                   const network::KernelPolicy& policy)
    : preprocess_(desc.preprocess),
      channels_(desc.channels),
      height_(desc.height),
      width_(desc.width),
      convention_(desc.convention),
      both_orders_(both_orders),
      program_(context, std::move(desc), false, policy) {}

std::vector<float> NetworkEstimator::prepare(const cv::Mat& image) const {
  return network::preprocess(image, preprocess_, channels_, height_, width_);
}

void NetworkEstimator::set_reference(const cv::Mat& reference_image) {
  if (both_orders_) reference_features_ = program_.encode_features(prepare(reference_image));
  else program_.encode_reference(prepare(reference_image));
}

Pose NetworkEstimator::estimate(const cv::Mat& current_image) {
  if (!both_orders_) return network::decode_pose(program_.estimate(prepare(current_image)), convention_).delta;
  if (reference_features_.empty()) throw InputError("estimate() before set_reference()");
  const std::vector<float> current = program_.encode_features(prepare(current_image));
  return average_with_swapped(network::decode_pose(program_.run_head(reference_features_, current), convention_).delta,
                                     network::decode_pose(program_.run_head(current, reference_features_), convention_).delta);
}

NetworkCascade make_network_cascade(runtime::Context& context, const ModelFiles& files, bool both_orders) {
  if (files.coarse.empty()) throw InputError("the model cascade needs the coarse model (--model)");
  auto load = [&](const std::string& path) { return std::make_unique<NetworkEstimator>(context, network::import_onnx(path), both_orders, cli_kernel_policy());
  };
  std::vector<servo::CascadeStage> stages;
  NetworkCascade cascade;
  if (!files.wide.empty()) {
    stages.push_back({load(files.wide)});
    cascade.stage_names.push_back("wide");
  }
  auto coarse = load(files.coarse);
  cascade.coarse = coarse.get();
  stages.push_back({std::move(coarse), kCoarseReachMm, kCoarseReachDeg});
  cascade.stage_names.push_back("coarse");
  if (!files.fine.empty()) {
    stages.push_back({load(files.fine), kFineReachMm, kFineReachDeg});
    cascade.stage_names.push_back("fine");
  }
  cascade.estimator = std::make_unique<servo::CascadeEstimator>(std::move(stages));
  return cascade;
}

}  // namespace vkservo::apps
