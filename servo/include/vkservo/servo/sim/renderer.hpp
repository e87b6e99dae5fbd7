#pragma once
// Renders what the camera sees at an end-effector pose. The scene is a plane, so the
// view is exactly a homography of its texture, H = K [r1 r2 t] A (A: texel -> plane
// metres), applied with cv::warpPerspective at twice the resolution and averaged 2x2
// down (anti-aliasing). Lighting changes, sensor noise, blur and occlusion are options,
// as the paper tested against them.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <random>

#include "vkservo/core/pose.hpp"
#include "vkservo/servo/sim/camera_model.hpp"
#include "vkservo/servo/sim/scene.hpp"

namespace vkservo::servo::sim {

struct RenderOptions {
  double gradient = 0;            // 0..1: brightness lost across the image (uneven lighting)
  double gradient_angle_deg = 0;  // its direction in the image
  double shadow = 0;              // 0..1: darkness of the arm's soft shadow over part of the view
  double specular = 0;            // 0..1: brightness of a specular spot
  double noise_sigma = 0;         // sensor noise, standard deviation on the 0-255 scale
  double blur_sigma = 0;          // Gaussian blur in pixels (defocus, motion)
  double occlusion = 0;           // 0..1: fraction of the connector's width covered by an occluder
  uint32_t seed = 0;              // where the shadow and spot fall
  uint32_t noise_seed = 0;        // the sensor noise, drawn anew per frame by a camera

  // A random mix of all of the above, for training data that is robust to them.
  static RenderOptions random(std::mt19937& rng);
  void validate() const;  // InputError naming the option out of range
};

class Renderer {
 public:
  explicit Renderer(SceneTexture scene, CameraModel camera = {});

  // 8-bit BGR, camera.width x camera.height. InputError when the camera looks away from
  // the scene (the connector is behind it or wholly outside the image) or the pose is not
  // finite; a connector partly in view is rendered (the paper's hard cases).
  cv::Mat render(const Pose& t_d2e, const RenderOptions& options = {}) const;

  // Where a point of the scene plane (mm) appears in the image (pixel centres at integers).
  cv::Point2d project_mm(const Pose& t_d2e, cv::Point2d plane_mm) const;
  // Fraction of the connector body's area inside the image (0 ... 1); none when part of
  // it lies behind the camera.
  std::optional<double> visible_fraction(const Pose& t_d2e) const;
  // Texel coordinates to image pixels.
  cv::Matx33d homography(const Pose& t_d2e) const;

  const CameraModel& camera() const { return camera_; }
  const SceneTexture& scene() const { return scene_; }

 private:
  void check_visible(const Pose& t_d2e) const;
  SceneTexture scene_;
  CameraModel camera_;
};

}  // namespace vkservo::servo::sim
