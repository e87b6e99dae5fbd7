#pragma once
// A robot that goes exactly where it is told and a camera that renders what it sees:
// the simulator behind the servo loop's interfaces.
#include "vkservo/servo/interfaces.hpp"
#include "vkservo/servo/sim/renderer.hpp"

namespace vkservo::servo::sim {

class SimulatedRobot : public Robot {
 public:
  explicit SimulatedRobot(const Pose& start) { move_to(start); }
  Pose pose() const override { return pose_; }
  void move_to(const Pose& target) override {
    check_pose(target, "the commanded pose");
    pose_ = target;
  }

 private:
  Pose pose_ = Pose::Identity();
};

class SimulatedCamera : public Camera {
 public:
  SimulatedCamera(const Renderer& renderer, const Robot& robot, RenderOptions options = {})
      : renderer_(renderer), robot_(robot), options_(options) {}
  cv::Mat capture() override {
    // Fresh sensor noise for every frame; the shadow and spot stay where they are (the
    // camera rides on the arm, the lights do not move), as they were in the reference.
    ++options_.noise_seed;
    return renderer_.render(robot_.pose(), options_);
  }

 private:
  const Renderer& renderer_;
  const Robot& robot_;
  RenderOptions options_;
};

}  // namespace vkservo::servo::sim
