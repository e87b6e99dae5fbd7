#pragma once
// The hard cases of the paper's iterative table, for `vkservo eval`: iterative runs from
// starts where only 100%, 50% or 30% of the connector is visible (moved sideways from a
// test pose, turned 5-10 degrees); images to converge and the insertion verdict, printed
// as a table and written to hard_cases.csv.
#include <random>
#include <string>

#include "vkservo/servo/interfaces.hpp"

namespace vkservo::apps {

struct HardCases {
  std::string data;       // holds one `vkservo dataset` directory per connector
  std::string connector;  // whose test poses are the references
  int tests = 3;          // per difficulty
  std::string out;        // directory for hard_cases.csv (empty: none written)
  bool known_tilt = false;  // run with the reference's tilt known (servo/known_tilt.hpp)
};

// Skipped with a note when the connector has no dataset under `data`.
void run_hard_cases(const HardCases& cases, servo::PoseEstimator& estimator, std::mt19937& rng);

}  // namespace vkservo::apps
