#include "vkservo/servo/insertion_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vkservo::servo {
namespace {

// Table I of the paper; rows: rotation 0.00, 0.25, ..., 2.25 degrees; columns:
// translation 0.0, 0.1, ..., 0.7 mm. 1 = the insertion succeeded.
constexpr int kTable[10][8] = {
    {1, 1, 1, 1, 1, 1, 1, 0},  // 0.00 deg
    {1, 1, 1, 1, 1, 1, 1, 0},  // 0.25
    {1, 1, 1, 1, 1, 0, 0, 0},  // 0.50
    {1, 1, 1, 1, 0, 0, 0, 0},  // 0.75
    {1, 1, 1, 0, 0, 0, 0, 0},  // 1.00
    {1, 1, 1, 0, 0, 0, 0, 0},  // 1.25
    {1, 1, 0, 0, 0, 0, 0, 0},  // 1.50
    {1, 1, 0, 0, 0, 0, 0, 0},  // 1.75
    {1, 1, 0, 0, 0, 0, 0, 0},  // 2.00
    {0, 0, 0, 0, 0, 0, 0, 0},  // 2.25
};

// Grid index at or above `value`; a hair of slack so that 0.3 mm is cell 3, not 4.
int grid_index(double value, double step) { return static_cast<int>(std::ceil(value / step - 1e-9)); }

}  // namespace

bool tolerance_table(int translation_index, int rotation_index) {
  if (translation_index < 0 || rotation_index < 0 || translation_index > 7 || rotation_index > 9) return false;
  return kTable[rotation_index][translation_index] == 1;
}

bool insertion_succeeds(double max_translation_mm, double max_rotation_deg) {
  if (!std::isfinite(max_translation_mm) || !std::isfinite(max_rotation_deg)) return false;
  return tolerance_table(grid_index(std::abs(max_translation_mm), kToleranceStepMm),
                         grid_index(std::abs(max_rotation_deg), kToleranceStepDeg));
}

bool insertion_succeeds(const AxisErrors& e) {
  return insertion_succeeds(e.max_translation_mm(), e.max_rotation_deg());
}

double largest_inserting_scale(const AxisErrors& e) {
  for (const double v : {e.x_mm, e.y_mm, e.z_mm, e.roll_deg, e.pitch_deg, e.yaw_deg})
    if (!std::isfinite(v)) return 0;
  const double t = std::abs(e.max_translation_mm()), r = std::abs(e.max_rotation_deg());
  constexpr double kNoLimit = std::numeric_limits<double>::infinity();
  // A scale inserts when the scaled error lies inside some successful cell (the table's
  // successes are closed downwards), so the answer is the best cell's limit.
  double best = 0;
  for (int ri = 0; ri < 10; ++ri)
    for (int ti = 0; ti < 8; ++ti) {
      if (!tolerance_table(ti, ri)) continue;
      const double by_translation = t > 0 ? ti * kToleranceStepMm / t : kNoLimit;
      const double by_rotation = r > 0 ? ri * kToleranceStepDeg / r : kNoLimit;
      best = std::max(best, std::min(by_translation, by_rotation));
    }
  return best;
}

}  // namespace vkservo::servo
