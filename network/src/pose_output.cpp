#include "vkservo/network/pose_output.hpp"

namespace vkservo::network {

Pose PoseEstimate::target(const Pose& current) const { return reference_from_label(delta, current, convention); }

PoseEstimate decode_pose(const PoseVector& outputs, LabelConvention convention) {
  PoseVector7 v;
  std::copy(outputs.begin(), outputs.end(), v.begin());
  return {from_vector(v), convention};
}

}  // namespace vkservo::network
