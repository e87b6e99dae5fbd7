#include "vkservo/estimator/one_shot_forecast.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>

#include "vkservo/core/error.hpp"
#include "vkservo/core/number_text.hpp"
#include "vkservo/servo/insertion_model.hpp"

namespace vkservo::eval {
namespace {

void check_errors(const std::vector<AxisErrors>& errors) {
  if (errors.empty()) throw InputError("one-shot forecast: no pair errors (single shot not run, or one sample)");
}

// An error of 0 stays 0 at any scale, infinity included (where no error is the only kind
// that still inserts).
double times(double scale, double error) { return error == 0 ? 0 : scale * error; }

AxisMeans scaled_single_shot(const std::vector<PairOutcome>& pairs, double scale) {
  AxisMeans means;
  for (const PairOutcome& pair : pairs) {
    const AxisErrors& e = pair.single_shot;
    means.add(AxisErrors{times(scale, e.x_mm), times(scale, e.y_mm), times(scale, e.z_mm), times(scale, e.roll_deg),
                         times(scale, e.pitch_deg), times(scale, e.yaw_deg)});
  }
  return means;
}

}  // namespace

double inserted_share(const std::vector<AxisErrors>& errors, double scale) {
  check_errors(errors);
  if (std::isnan(scale) || scale < 0)
    throw InputError("one-shot forecast: the scale must be a number, not negative (got " + std::to_string(scale) + ")");
  // A relative hair of slack, as the table lookup has its own (1e-9 of a grid step there),
  // so that a pair exactly at its limit inserts. A limit of 0 (an error that is not finite)
  // never inserts, at scale 0 either; at an infinite scale only error-free pairs do.
  const auto inserts = [scale](const AxisErrors& e) {
    const double limit = servo::largest_inserting_scale(e);
    return limit > 0 && limit >= scale * (1 - 1e-9);
  };
  return double(std::count_if(errors.begin(), errors.end(), inserts)) / errors.size();
}

double scale_for_share(const std::vector<AxisErrors>& errors, double share) {
  check_errors(errors);
  if (!(share > 0 && share <= 1))
    throw InputError("one-shot forecast: the share must be in (0, 1] (got " + std::to_string(share) + ")");
  // The k-th largest of the pairs' own limits, k the fewest pairs that make the share.
  std::vector<double> limits;
  for (const AxisErrors& e : errors) limits.push_back(servo::largest_inserting_scale(e));
  const size_t k = std::clamp<size_t>(size_t(std::ceil(share * errors.size() - 1e-9)), 1, errors.size());
  std::nth_element(limits.begin(), limits.begin() + (k - 1), limits.end(), std::greater<>());
  return limits[k - 1];
}

std::vector<ForecastRow> one_shot_forecast(const std::vector<PairOutcome>& training,
                                           const std::vector<PairOutcome>& held, const std::vector<double>& shares,
                                           const std::vector<AccuracyBar>& bars) {
  std::vector<ForecastRow> rows;
  // Named variables, not a structured binding: clang 14 (the sanitizer build) cannot
  // capture one in the lambda below.
  for (const auto& entry : {std::pair{"training", &training}, std::pair{"held out", &held}}) {
    const std::string set = entry.first;
    const std::vector<PairOutcome>& pairs = *entry.second;
    if (pairs.empty()) continue;
    std::vector<AxisErrors> ends;
    for (const PairOutcome& pair : pairs) ends.push_back(pair.one_shot_end);
    const auto row = [&](const std::string& what, double scale) {
      rows.push_back({set, what, scale, inserted_share(ends, scale), scaled_single_shot(pairs, scale)});
    };
    row("today", 1);
    for (const double share : shares)
      row("for " + shortest_text(100 * share) + "% inserted", scale_for_share(ends, share));
    const AxisMeans today = scaled_single_shot(pairs, 1);
    for (const AccuracyBar& bar : bars) {
      if (!(bar.mm > 0 && bar.deg > 0))
        throw InputError("one-shot forecast: an accuracy bar must be above 0 mm and 0 deg (got " +
                         shortest_text(bar.mm) + " mm, " + shortest_text(bar.deg) + " deg)");
      double scale = std::numeric_limits<double>::infinity();
      for (int axis = 0; axis < 6; ++axis)
        if (today[axis] > 0) scale = std::min(scale, (axis < 3 ? bar.mm : bar.deg) / today[axis]);
      row("single shot <= " + shortest_text(bar.mm) + " mm, " + shortest_text(bar.deg) + " deg", scale);
    }
  }
  return rows;
}

std::string one_shot_forecast_table(const std::vector<ForecastRow>& rows) {
  std::ostringstream out;
  out << "one-shot forecast (one order; every test pair's one shot with its errors times one factor, judged by the "
         "tolerance table; single-shot error per axis there):\n";
  char line[320];
  std::snprintf(line, sizeof line, "%-10s %-34s %6s %9s %6s %6s %6s %7s %7s %7s %7s\n", "set", "errors", "scale",
                "inserted", "x mm", "y mm", "z mm", "roll", "pitch", "yaw", "pairs");
  out << line;
  for (const ForecastRow& r : rows) {
    const AxisMeans& m = r.single_shot;
    std::snprintf(line, sizeof line, "%-10s %-34s %6.3f %8.1f%% %6.2f %6.2f %6.2f %7.2f %7.2f %7.2f %7ld\n",
                  r.set.c_str(), r.what.c_str(), r.scale, 100 * r.share, m[0], m[1], m[2], m[3], m[4], m[5], m.count);
    out << line;
  }
  return out.str();
}

}  // namespace vkservo::eval
