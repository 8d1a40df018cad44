// The commands `smbc run` sends for one frame, one per robot, from the pipeline's output: zero,
// with the reason as its status, for a robot that is lost, at its goal, stopped (the window's
// space) or stale (its frame too old, live); otherwise the controller's wheel speeds, with the
// body velocity and the wheels' shaft speeds they mean. Header-only so that the latency benchmark
// (bench/run_latency_bench.cpp) times this code, not a copy.
#pragma once

#include <string>
#include <vector>

#include "smbc/io/command.hpp"
#include "smbc/vision/pipeline.hpp"

namespace smbc::apps {

inline std::vector<io::RobotCommand> robot_commands(const vision::FrameOutput& out,
                                                    const std::vector<vision::PipelineRobot>& robots, double t,
                                                    bool stopped, bool stale) {
  std::vector<io::RobotCommand> cmds;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& r = out.robots[i];
    const auto& cfg = robots[i].config;
    io::RobotCommand c{robots[i].name, robots[i].tag.id, t, 0, 0, 0, 0, 0, 0, std::string(vision::to_string(r.status))};
    if (r.status == vision::TrackStatus::Lost) {
      // zero, status lost
    } else if (r.control.trace.goal_reached) {
      c.status = "at_goal";
    } else if (stopped) {
      c.status = "stopped";
    } else if (stale) {
      c.status = "stale";
    } else {
      c.v_R = r.control.wheels.right;
      c.v_L = r.control.wheels.left;
      c.v = 0.5 * (c.v_R + c.v_L);
      c.omega = (c.v_R - c.v_L) / cfg.axle_length;
      c.wheel_R = c.v_R / cfg.wheel_radius;
      c.wheel_L = c.v_L / cfg.wheel_radius;
    }
    cmds.push_back(c);
  }
  return cmds;
}

}  // namespace smbc::apps
