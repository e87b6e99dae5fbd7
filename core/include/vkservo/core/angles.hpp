#pragma once
// Degrees and radians: poses are held in radians, people and the paper's tables speak
// degrees. One home for the conversion (M_PI is not standard C++).
#include <Eigen/Core>
#include <numbers>

namespace vkservo {

inline constexpr double kPi = std::numbers::pi;
// For `value * kRadiansPerDegree`; radians() and degrees() multiply, then divide.
inline constexpr double kRadiansPerDegree = kPi / 180.0;
inline constexpr double kDegreesPerRadian = 180.0 / kPi;

constexpr double radians(double degrees) { return degrees * kPi / 180.0; }
constexpr double degrees(double radians) { return radians * 180.0 / kPi; }
inline Eigen::Vector3d degrees(const Eigen::Vector3d& radians) { return radians * 180.0 / kPi; }

}  // namespace vkservo
