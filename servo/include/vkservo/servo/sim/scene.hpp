#pragma once
// The scene plane: a texture with its physical size, lying at z = 0 centred on the
// world origin. Built-in scenes are the paper's: a white A4 sheet, a white base and a
// female connector drawn at sub-pixel resolution: shapes A (blue, D-sub shell), B (white
// body, grey socket), C (black body, metal shell), sizes 1-3 (2 rows of 5+4 pins, 3 rows
// of 5 like VGA, 2 rows of 13+12) — nine connectors, A1 ... C3. Any image can be the
// texture instead (a photo of one's own part), given its size in millimetres.
#include <opencv2/core/mat.hpp>

#include <string>

namespace vkservo::servo::sim {

struct ConnectorSpec {
  char shape = 'A';  // A, B or C
  int size = 1;      // 1, 2 or 3
  std::string name() const { return std::string(1, shape) + std::to_string(size); }
  // "B2" -> {B, 2}; InputError naming the text otherwise.
  static ConnectorSpec parse(const std::string& text);
};

struct SceneTexture {
  cv::Mat image;         // 8-bit BGR
  double mm_per_px = 0;  // texel size
  // Texel (u, v) has its centre at plane point (x, y) = (left + u s, top - v s) in mm.
  double left_mm = 0, top_mm = 0;

  double width_mm() const { return image.cols * mm_per_px; }
  double height_mm() const { return image.rows * mm_per_px; }
  // Plane points (metres, z = 0) of the connector's outline corners, for tests and checks.
  cv::Rect2d connector_mm;  // the connector body's extent on the plane (mm)
};

// The paper's scene; `offset_mm` moves the connector (and base) on the sheet.
SceneTexture connector_scene(const ConnectorSpec& connector, cv::Point2d offset_mm = {0, 0}, double mm_per_px = 0.125);

// An image file as the scene, `width_mm` x `height_mm`, centred on the origin.
// InputError naming the file when it cannot be read or a size is not positive.
SceneTexture texture_from_file(const std::string& path, double width_mm, double height_mm);

}  // namespace vkservo::servo::sim
