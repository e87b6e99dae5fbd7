#include "vkservo/network/pose_output.hpp"

namespace vkservo::network {

servo::Pose PoseEstimate::target(const servo::Pose& current) const {
  return servo::reference_from_label(delta, current, convention);
}

PoseEstimate decode_pose(const PoseVector& outputs, LabelConvention convention) {
  servo::PoseVector7 v;
  std::copy(outputs.begin(), outputs.end(), v.begin());
  return {servo::from_vector(v), convention};
}

}  // namespace vkservo::network
