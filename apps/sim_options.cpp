#include "sim_options.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "number_checks.hpp"
#include "vkservo/core/angles.hpp"
#include "vkservo/core/error.hpp"

namespace vkservo::apps {

void SceneOptions::add_to(CLI::App* command) {
  command->add_option("--connector", connector, "A1 ... C3: shape A (blue), B (white), C (black), size 1-3");
  command->add_option("--texture", texture, "an image file as the scene instead of a connector")
      ->check(CLI::ExistingFile);
  command->add_option("--texture-size", texture_size, "the texture's width and height in mm")
      ->expected(2)
      ->check(finite_in(1, 10000));
  command->add_option("--connector-offset", offset_mm, "move the connector on the sheet: x y in mm")
      ->expected(2)
      ->check(finite_in(-1000, 1000));
}

servo::sim::SceneTexture SceneOptions::build() const {
  if (!texture.empty()) {
    if (texture_size.size() != 2) throw InputError("--texture needs --texture-size WIDTH HEIGHT (mm)");
    return servo::sim::texture_from_file(texture, texture_size[0], texture_size[1]);
  }
  return servo::sim::connector_scene(servo::sim::ConnectorSpec::parse(connector), {offset_mm[0], offset_mm[1]});
}

void LookOptions::add_to(CLI::App* command) {
  command->add_option("--gradient", render.gradient, "uneven lighting, 0-1")->check(finite_in(0, 1));
  command->add_option("--shadow", render.shadow, "darkness of the arm's shadow, 0-1")->check(finite_in(0, 1));
  command->add_option("--specular", render.specular, "brightness of a specular spot, 0-1")->check(finite_in(0, 1));
  command->add_option("--noise", render.noise_sigma, "sensor noise (standard deviation, 0-255 scale)")
      ->check(finite_in(0, 255));
  // Past 50 px a blur is a grey field; 1e5 ran for two minutes and 6.8 GB.
  command->add_option("--blur", render.blur_sigma, "blur in pixels, 0-50")->check(finite_in(0, 50));
  command->add_option("--occlusion", render.occlusion, "fraction of the connector covered, 0-1")
      ->check(finite_in(0, 1));
  command->add_flag("--random-lighting", random, "draw lighting, noise and blur at random (from --seed)");
}

servo::sim::RenderOptions LookOptions::build() const {
  servo::sim::RenderOptions o = render;
  if (random) {
    std::mt19937 rng(seed);
    const double occlusion = o.occlusion;
    o = servo::sim::RenderOptions::random(rng);
    o.occlusion = occlusion;
  }
  o.seed = seed;
  o.validate();
  return o;
}

void CameraLightOptions::add_to(CLI::App* command) {
  command->add_option("--ring-light", camera.ring_light, "share of the light from the camera's own LEDs, 0-1")
      ->capture_default_str()
      ->check(finite_in(0, 1));
  command->add_option("--gloss", camera.gloss, "peak of the LEDs' highlight on the scene, 0-1")
      ->capture_default_str()
      ->check(finite_in(0, 1));
}

servo::sim::CameraModel CameraLightOptions::build() const {
  camera.validate();
  return camera;
}

Pose parse_pose(const std::string& text) {
  std::stringstream in(text);
  double v[6];
  std::string cell;
  for (int i = 0; i < 6; ++i) {
    if (!std::getline(in, cell, ','))
      throw InputError("pose '" + text + "': expected x,y,z,roll,pitch,yaw (mm, degrees)");
    try {
      v[i] = std::stod(cell);
    } catch (const std::exception&) {
      throw InputError("pose '" + text + "': '" + cell + "' is not a number");
    }
    // A pose of the simulated arm: within a metre and a turn of the default.
    const double limit = i < 3 ? 1000.0 : 360.0;
    if (!std::isfinite(v[i]) || std::abs(v[i]) > limit)
      throw InputError("pose '" + text + "': '" + cell + "' is not a finite value within +-" +
                       std::to_string(static_cast<int>(limit)) + (i < 3 ? " mm" : " deg"));
  }
  if (std::getline(in, cell, ','))
    throw InputError("pose '" + text + "': more than 6 values (x,y,z,roll,pitch,yaw in mm and degrees)");
  const double d = kRadiansPerDegree;
  return pose_from_rpy({v[0] * 1e-3, v[1] * 1e-3, v[2] * 1e-3}, v[3] * d, v[4] * d, v[5] * d);
}

std::string format_pose(const Pose& pose) {
  const Eigen::Vector3d t = pose.translation() * 1e3, r = degrees(roll_pitch_yaw(pose.linear()));
  char text[160];
  std::snprintf(text, sizeof text, "%7.2f %7.2f %7.2f mm %7.2f %7.2f %7.2f deg", t.x(), t.y(), t.z(), r.x(), r.y(),
                r.z());
  return text;
}

}  // namespace vkservo::apps
