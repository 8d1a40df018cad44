// The vision tests' rendered table: a 2 x 2 m arena with walls, optionally a red box at (1.5, 1.5),
// and two tagged robots (ids 4 and 5) side by side at y = 0.6, `spacing` apart, the second turned
// 0.3 rad, moving at 0.2 m/s (the second also turning at 0.1 rad/s); the default overhead camera.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "overhead_camera.hpp"
#include "smbc/control/plant.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/vision/pipeline.hpp"

namespace smbc::test {

struct TwoRobotTable {
  calibration::CameraModel camera = overhead_camera();
  sim::World world;
  sim::Renderer renderer{camera, sim::RenderParams{}};
  std::vector<sim::RobotState> robots;
  std::vector<vision::PipelineRobot> config;

  TwoRobotTable(double spacing, const std::array<Eigen::Vector2d, 2>& goals, bool box = true) {
    world.arena = {0.0, 0.0, 2.0, 2.0, true};
    if (box) world.obstacles.push_back(sim::Box{{1.5, 1.5}, {0.2, 0.3}, 0.3});
    for (int i = 0; i < 2; ++i) {
      sim::RobotState r;
      r.pose = {0.5 + spacing * i, 0.6, 0.3 * i};
      r.velocity = {0.2, 0.1 * i};
      r.look.tag.id = 4 + i;
      robots.push_back(r);
      vision::PipelineRobot c;
      c.name = "r" + std::to_string(i);
      c.tag.id = r.look.tag.id;
      c.tag.height = r.look.height;
      c.goal = goals[static_cast<std::size_t>(i)];
      config.push_back(c);
    }
  }
  vision::PipelineParams params() const {
    vision::PipelineParams p;
    p.grid = {0.01, 0.0, 0.0, 2.0, 2.0};
    return p;
  }
  cv::Mat frame(double t, std::uint64_t k) const { return renderer.render(world, t, robots, k); }
  // The robots move at their velocities for dt.
  void advance(double dt) {
    for (auto& r : robots) r.pose = control::integrate_pose(r.pose, r.velocity, dt);
  }
};

}  // namespace smbc::test
