#pragma once
// Whether a connector insertion succeeds from a final pose error: the paper's insertion
// tolerance table (Table I, measured on connector A1). Translation offsets 0.0-0.7 mm
// were applied to x, y and z together and rotation offsets 0.00-2.25 degrees to roll,
// pitch and yaw together. A general error is judged by its largest translation and its
// largest rotation component, rounded up to the table's grid (0.1 mm, 0.25 degrees): the
// cell at or beyond the error must be a success.
#include "vkservo/core/pose.hpp"

namespace vkservo::servo {

inline constexpr double kToleranceStepMm = 0.1;
inline constexpr double kToleranceStepDeg = 0.25;

// Table I cell: translation offset index 0..7 (x 0.1 mm), rotation index 0..9 (x 0.25 deg).
bool tolerance_table(int translation_index, int rotation_index);

bool insertion_succeeds(double max_translation_mm, double max_rotation_deg);
bool insertion_succeeds(const AxisErrors& final_error);

// The largest factor the error can be multiplied by and still insert: where a pose error
// falls out of the table as it grows (or back in as an estimator improves with the
// error's shape kept). Infinity for no error, 0 for one that is not finite.
double largest_inserting_scale(const AxisErrors& error);

}  // namespace vkservo::servo
