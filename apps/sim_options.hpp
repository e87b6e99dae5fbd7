#pragma once
// Options shared by the simulator commands: the scene, poses as "x,y,z,roll,pitch,yaw"
// (mm and degrees, T_d2e: relative to the default pose), lighting.
#include <CLI/CLI.hpp>

#include <string>

#include "vkservo/core/pose.hpp"
#include "vkservo/servo/sim/renderer.hpp"

namespace vkservo::apps {

struct SceneOptions {
  std::string connector = "A1";
  std::string texture;               // an image file instead of a connector
  std::vector<double> texture_size;  // its width and height in mm
  std::vector<double> offset_mm{0, 0};

  void add_to(CLI::App* command);
  servo::sim::SceneTexture build() const;
};

struct LookOptions {
  servo::sim::RenderOptions render;
  bool random = false;
  uint32_t seed = 1;

  void add_to(CLI::App* command);
  servo::sim::RenderOptions build() const;
};

// The camera's own LEDs (CameraModel::ring_light, gloss).
struct CameraLightOptions {
  servo::sim::CameraModel camera;

  void add_to(CLI::App* command);
  servo::sim::CameraModel build() const;  // InputError naming a value out of range
};

// "x,y,z,roll,pitch,yaw" in mm and degrees -> pose; InputError naming the text.
Pose parse_pose(const std::string& text);
std::string format_pose(const Pose& pose);  // the same units

}  // namespace vkservo::apps
