#pragma once
// The simulated camera: the paper's geometry (camera_geometry.hpp) and the light it
// carries onto the scene.
#include "vkservo/servo/camera_geometry.hpp"

namespace vkservo::servo::sim {

struct CameraModel : CameraGeometry {
  // The paper's camera carries 4 LEDs beside the lens. Lit from the camera, the scene
  // brightens towards the camera's foot on the plane (falling as cos/r^2), and its
  // satin finish shows a highlight there. Both stay put in the image when the camera
  // moves sideways and travel with the scene when it tilts: the cue that tells a
  // sideways move from a tilt, which the flat scene's geometry barely does.
  // The shipped models were trained with 0.5 and 0.5; 0 and 0 light the scene evenly.
  double ring_light = 0.5;  // 0..1: share of the light that comes from the LEDs
  double gloss = 0.5;       // 0..1: how far their highlight whitens what it falls on

  bool lit_from_camera() const { return ring_light > 0 || gloss > 0; }
  void validate() const;  // InputError naming a ring light or gloss outside [0, 1]
};

}  // namespace vkservo::servo::sim
