// One robot's command for one tick, as every sink carries it and every receiver gives it back:
// plain values (no controller types), so that io depends on core only.
#pragma once

#include <string>

namespace smbc::io {

struct RobotCommand {
  std::string robot;          // the robot's name (robots.yaml)
  int tag_id = -1;
  double t = 0.0;             // s, the capture time of the frame the command comes from
  double v = 0.0;             // m/s, body
  double omega = 0.0;         // rad/s, body, counter-clockwise
  double v_R = 0.0, v_L = 0.0;  // m/s, wheel rims
  double wheel_R = 0.0, wheel_L = 0.0;  // rad/s, wheel shafts (v / wheel radius)
  std::string status;         // tracked, predicted, lost, at_goal, stopped (a zero command)
};

}  // namespace smbc::io
