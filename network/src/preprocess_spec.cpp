#include "vkservo/network/preprocess_spec.hpp"

#include <charconv>
#include <cmath>

#include "vkservo/core/error.hpp"
#include "vkservo/core/number_text.hpp"

namespace vkservo::network {

std::string PreprocessSpec::str() const {
  std::string text = scale == Scale::caffe_mean ? "0-255 minus mean (" : "scaled to [0, 1]";
  if (scale == Scale::caffe_mean)
    text += std::to_string(mean[0]).substr(0, 5) + ", " + std::to_string(mean[1]).substr(0, 5) + ", " +
            std::to_string(mean[2]).substr(0, 5) + ")";
  text += rgb ? ", RGB" : ", BGR";
  return crop ? text + ", crop " + crop->str() + " of the frame" : text;
}

std::string PreprocessSpec::Crop::str() const {
  std::string text;
  for (const double value : {x, y, width, height}) text += (text.empty() ? "" : ",") + shortest_text(value);
  return text;
}

PreprocessSpec::Crop PreprocessSpec::Crop::parse(const std::string& text) {
  // Quoted as given, cut short: the text comes from a model file, and may be anything.
  const std::string quoted = "crop window '" + (text.size() > 80 ? text.substr(0, 80) + "..." : text) + "'";
  const std::string expected = quoted + ": expected x,y,width,height as fractions of the frame";
  double v[4];
  const char* at = text.data();
  const char* const end = text.data() + text.size();
  for (int i = 0; i < 4; ++i) {
    const auto [next, error] = std::from_chars(at, end, v[i]);
    if (error != std::errc() || !std::isfinite(v[i])) throw InputError(expected);
    at = next;
    if (i < 3 && (at == end || *at++ != ',')) throw InputError(expected);
  }
  if (at != end) throw InputError(expected);
  constexpr double kSlack = 1e-9;  // x + width written as decimals may sum a hair past 1
  if (v[0] < 0 || v[1] < 0 || v[2] <= 0 || v[3] <= 0 || v[0] + v[2] > 1 + kSlack || v[1] + v[3] > 1 + kSlack)
    throw InputError(quoted + " is not inside the frame (x, y >= 0; width, height > 0; x + width " +
                     "and y + height at most 1)");
  return {v[0], v[1], v[2], v[3]};
}

}  // namespace vkservo::network
