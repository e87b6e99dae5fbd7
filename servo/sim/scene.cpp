#include "vkservo/servo/sim/scene.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vkservo/core/error.hpp"
#include "vkservo/servo/image_input.hpp"

namespace vkservo::servo::sim {
namespace {

constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 texel

// Millimetres on the plane to texel coordinates (fixed point for cv::fillPoly).
struct Canvas {
  SceneTexture& scene;
  cv::Point px(double x_mm, double y_mm) const {
    const double u = (x_mm - scene.left_mm) / scene.mm_per_px, v = (scene.top_mm - y_mm) / scene.mm_per_px;
    return {static_cast<int>(std::lround(u * (1 << kShift))), static_cast<int>(std::lround(v * (1 << kShift)))};
  }
  void polygon(const std::vector<cv::Point2d>& mm, cv::Scalar color) {
    std::vector<cv::Point> points;
    for (const auto& p : mm) points.push_back(px(p.x, p.y));
    cv::fillPoly(scene.image, std::vector<std::vector<cv::Point>>{points}, color, cv::LINE_AA, kShift);
  }
  void rect(double cx, double cy, double w, double h, cv::Scalar color) {
    polygon({{cx - w / 2, cy - h / 2}, {cx + w / 2, cy - h / 2}, {cx + w / 2, cy + h / 2}, {cx - w / 2, cy + h / 2}},
            color);
  }
  void circle(double cx, double cy, double r_mm, cv::Scalar color) {
    cv::circle(scene.image, px(cx, cy), static_cast<int>(std::lround(r_mm / scene.mm_per_px * (1 << kShift))), color,
               cv::FILLED, cv::LINE_AA, kShift);
  }
  // A D-sub shell: wide at the top, narrower at the bottom, corners cut.
  void trapezoid(double cx, double cy, double top_w, double bottom_w, double h, cv::Scalar color) {
    const double c = 1.0;  // corner cut
    polygon({{cx - top_w / 2 + c, cy + h / 2},
             {cx + top_w / 2 - c, cy + h / 2},
             {cx + top_w / 2, cy + h / 2 - c},
             {cx + bottom_w / 2, cy - h / 2 + c},
             {cx + bottom_w / 2 - c, cy - h / 2},
             {cx - bottom_w / 2 + c, cy - h / 2},
             {cx - bottom_w / 2, cy - h / 2 + c},
             {cx - top_w / 2, cy + h / 2 - c}},
            color);
  }
};

struct Layout {
  std::vector<int> pins_per_row;
  double shell_w, shell_h;
};

Layout layout(int size) {
  switch (size) {
    case 1: return {{5, 4}, 16.9, 8.3};     // DE-9
    case 2: return {{5, 5, 5}, 16.9, 9.2};  // DE-15 (VGA)
    default: return {{13, 12}, 38.9, 8.3};  // DB-25
  }
}

}  // namespace

ConnectorSpec ConnectorSpec::parse(const std::string& text) {
  if (text.size() == 2 && (text[0] == 'A' || text[0] == 'B' || text[0] == 'C') && text[1] >= '1' && text[1] <= '3')
    return {text[0], text[1] - '0'};
  throw InputError("connector '" + text + "' is not one of A1 ... C3 (shape A, B or C, size 1, 2 or 3)");
}

SceneTexture connector_scene(const ConnectorSpec& connector, cv::Point2d offset, double mm_per_px) {
  SceneTexture scene;
  scene.mm_per_px = mm_per_px;
  const double sheet_w = 297, sheet_h = 210;  // A4, landscape
  scene.image =
      cv::Mat(static_cast<int>(std::lround(sheet_h / mm_per_px)), static_cast<int>(std::lround(sheet_w / mm_per_px)),
              CV_8UC3, cv::Scalar(236, 238, 240));  // white paper, slightly warm
  scene.left_mm = -sheet_w / 2 + mm_per_px / 2;
  scene.top_mm = sheet_h / 2 - mm_per_px / 2;
  Canvas canvas{scene};
  const double x = offset.x, y = offset.y;
  const Layout l = layout(connector.size);

  // The white frustum base seen from above: its sloped sides a little darker than the top.
  const double base_w = l.shell_w + 34, base_h = l.shell_h + 30;
  canvas.rect(x, y, base_w + 10, base_h + 10, cv::Scalar(214, 216, 218));
  canvas.rect(x, y, base_w, base_h, cv::Scalar(246, 247, 248));

  const double body_w = l.shell_w + 14, body_h = l.shell_h + 8;
  scene.connector_mm = cv::Rect2d(x - body_w / 2, y - body_h / 2, body_w, body_h);
  cv::Scalar body, shell, socket, hole;
  switch (connector.shape) {
    case 'A': body = {170, 95, 30}, shell = {120, 60, 15}, socket = {60, 30, 10}, hole = {20, 15, 10}; break;
    case 'B': body = {250, 250, 250}, shell = {200, 200, 200}, socket = {150, 150, 150}, hole = {40, 40, 40}; break;
    default: body = {28, 28, 30}, shell = {185, 185, 180}, socket = {45, 45, 48}, hole = {10, 10, 10}; break;
  }
  canvas.rect(x, y, body_w, body_h, body);
  // Screw posts either side of the shell.
  canvas.circle(x - (l.shell_w / 2 + 3.5), y, 1.6, hole);
  canvas.circle(x + (l.shell_w / 2 + 3.5), y, 1.6, hole);
  canvas.trapezoid(x, y, l.shell_w + 1.6, l.shell_w - 2.0, l.shell_h + 1.6, shell);
  canvas.trapezoid(x, y, l.shell_w, l.shell_w - 3.2, l.shell_h, socket);
  const double pitch = connector.size == 2 ? 2.29 : 2.77, row_pitch = connector.size == 2 ? 1.98 : 2.84;
  const int rows = static_cast<int>(l.pins_per_row.size());
  for (int r = 0; r < rows; ++r) {
    const int pins = l.pins_per_row[r];
    const double py = y + (rows - 1) * row_pitch / 2 - r * row_pitch;
    for (int p = 0; p < pins; ++p) {
      const double px = x + (p - (pins - 1) / 2.0) * pitch;
      if (connector.shape == 'B') canvas.rect(px, py, 1.1, 1.1, hole);
      else canvas.circle(px, py, 0.55, hole);
    }
  }
  return scene;
}

SceneTexture texture_from_file(const std::string& path, double width_mm, double height_mm) {
  if (!(width_mm > 0) || !(height_mm > 0)) throw InputError("texture " + path + ": its size in mm must be positive");
  const cv::Mat image = read_color_image(path, "texture");
  SceneTexture scene;
  scene.image = image;
  scene.mm_per_px = width_mm / image.cols;
  if (std::abs(height_mm / image.rows - scene.mm_per_px) > 0.01 * scene.mm_per_px)
    cv::resize(image, scene.image, cv::Size(image.cols, static_cast<int>(std::lround(height_mm / scene.mm_per_px))));
  scene.left_mm = -width_mm / 2 + scene.mm_per_px / 2;
  scene.top_mm = height_mm / 2 - scene.mm_per_px / 2;
  scene.connector_mm = cv::Rect2d(-width_mm / 4, -height_mm / 4, width_mm / 2, height_mm / 2);
  return scene;
}

}  // namespace vkservo::servo::sim
