#pragma once
// How the one-shot insertion rate follows single-shot accuracy, from measurements rather
// than an assumed error distribution: the final pose errors of the one shot on every test
// pair (evaluation.hpp) all multiplied by one factor, their spread across pairs and axes
// kept, and judged by the paper's tolerance table (servo/insertion_model.hpp). For small
// errors the final error is linear in the network's, so the factor is the one the
// network's errors need: "one shot inserts 50% when the errors are 0.55x today's".
#include <string>
#include <vector>

#include "vkservo/estimator/evaluation.hpp"

namespace vkservo::eval {

// The share of the errors that insert when each is multiplied by `scale` (>= 0).
// InputError for no errors or a negative or non-finite scale.
double inserted_share(const std::vector<AxisErrors>& errors, double scale = 1);

// The largest scale at which at least `share` (0 < share <= 1) of the errors insert.
// InputError for no errors or a share outside (0, 1].
double scale_for_share(const std::vector<AxisErrors>& errors, double share);

struct ForecastRow {
  std::string set;      // "training", "held out"
  double share = 0;     // of the pairs whose one shot inserts at `scale`
  double scale = 1;     // on today's errors
  bool today = false;   // the errors as measured (scale 1), not a wanted share's row
  AxisMeans single_shot;  // the per-axis mean single-shot errors there (today's times scale)
};

// Today's row and one per wanted share, for the training connectors' pairs and (when any)
// the held-out ones.
std::vector<ForecastRow> one_shot_forecast(const std::vector<PairOutcome>& training,
                                           const std::vector<PairOutcome>& held,
                                           const std::vector<double>& shares = {0.5, 0.975});

// The table as `vkservo eval` prints it.
std::string one_shot_forecast_table(const std::vector<ForecastRow>& rows);

}  // namespace vkservo::eval
