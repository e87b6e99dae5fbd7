#include "servo_report.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vkservo/core/error.hpp"
#include "vkservo/servo/sim/image_output.hpp"

namespace vkservo::apps {
namespace {

void label(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.45) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

void write_image_strip(const servo::ServoResult& result, const cv::Mat& reference, const std::filesystem::path& path) {
  // The reference, then up to 9 iterations spread over the run.
  const int tile_w = 213, tile_h = 160, n = static_cast<int>(result.images.size());
  std::vector<int> picks;
  for (int k = 0; k < std::min(n, 9); ++k) picks.push_back(n <= 9 ? k : k * (n - 1) / 8);
  cv::Mat strip(tile_h, tile_w * (1 + static_cast<int>(picks.size())), CV_8UC3, cv::Scalar(40, 40, 40));
  auto place = [&](const cv::Mat& image, int slot, const std::string& text) {
    cv::Mat tile;
    cv::resize(image, tile, cv::Size(tile_w, tile_h), 0, 0, cv::INTER_AREA);
    tile.copyTo(strip(cv::Rect(slot * tile_w, 0, tile_w, tile_h)));
    label(strip, text, {slot * tile_w + 6, 18});
  };
  place(reference, 0, "reference");
  for (size_t s = 0; s < picks.size(); ++s) {
    const servo::ServoIteration& it = result.iterations[picks[s]];
    std::string text = "#" + std::to_string(it.index);
    if (it.error) {
      char e[64];
      std::snprintf(e, sizeof e, " %.2fmm %.2fdeg", it.error->max_translation_mm(), it.error->max_rotation_deg());
      text += e;
    }
    place(result.images[picks[s]], static_cast<int>(s) + 1, text);
  }
  servo::sim::write_image(path, strip);
}

void write_error_plot(const servo::ServoResult& result, const std::filesystem::path& path) {
  const int w = 720, h = 420, left = 70, right = 20, top = 30, bottom = 50;
  cv::Mat plot(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const int n = static_cast<int>(result.iterations.size()) + 1;  // + the final pose
  const double lo = -2, hi = 2;                                  // log10 of 0.01 ... 100
  auto x_of = [&](int i) { return left + (w - left - right) * i / std::max(n - 1, 1); };
  auto y_of = [&](double v) {
    const double l = std::clamp(std::log10(std::max(v, 1e-2)), lo, hi);
    return static_cast<int>(top + (h - top - bottom) * (hi - l) / (hi - lo));
  };
  for (double d = lo; d <= hi; d += 1) {
    const int y = y_of(std::pow(10, d));
    cv::line(plot, {left, y}, {w - right, y}, cv::Scalar(225, 225, 225));
    char text[16];
    std::snprintf(text, sizeof text, "%g", std::pow(10, d));
    cv::putText(plot, text, {8, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  }
  // The insertion tolerance: 0.6 mm at 0.25 degrees.
  cv::line(plot, {left, y_of(0.6)}, {w - right, y_of(0.6)}, cv::Scalar(120, 200, 120), 1, cv::LINE_AA);
  cv::line(plot, {left, y_of(0.25)}, {w - right, y_of(0.25)}, cv::Scalar(200, 170, 120), 1, cv::LINE_AA);
  std::vector<AxisErrors> errors;
  for (const auto& it : result.iterations)
    if (it.error) errors.push_back(*it.error);
  if (result.final_error) errors.push_back(*result.final_error);
  const cv::Scalar red(40, 40, 220), blue(200, 90, 30);
  for (size_t i = 0; i + 1 < errors.size(); ++i) {
    cv::line(plot, {x_of(int(i)), y_of(errors[i].max_translation_mm())},
             {x_of(int(i + 1)), y_of(errors[i + 1].max_translation_mm())}, red, 2, cv::LINE_AA);
    cv::line(plot, {x_of(int(i)), y_of(errors[i].max_rotation_deg())},
             {x_of(int(i + 1)), y_of(errors[i + 1].max_rotation_deg())}, blue, 2, cv::LINE_AA);
  }
  cv::rectangle(plot, {left, top}, {w - right, h - bottom}, cv::Scalar(0, 0, 0));
  cv::putText(plot, "largest per-axis error vs iteration: translation (mm, red), rotation (deg, blue)", {left, 20},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(plot, "iteration (last point: final pose)   green: 0.6 mm, tan: 0.25 deg", {left, h - 15},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  servo::sim::write_image(path, plot);
}

}  // namespace vkservo::apps
