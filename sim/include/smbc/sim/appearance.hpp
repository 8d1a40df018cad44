// How things look to the synthetic camera: heights and colours of obstacles and robots, and the
// AprilTag each robot carries. Geometry stays in world.hpp; these only feed the renderer.
#pragma once

#include <array>
#include <string>

#include "smbc/control/types.hpp"

namespace smbc::sim {

using Bgr = std::array<double, 3>;  // 0..255, OpenCV's channel order

struct ObstacleLook {
  double height = 0.15;     // m, the obstacle is a prism of its shape and this height
  Bgr colour{40, 40, 200};  // red, as in the paper's figures
};

struct TagSpec {
  std::string family = "tag36h11";  // any libapriltag family
  int id = 0;
  double size = 0.08;  // m, edge of the square at the family's width_at_border (tag36h11: the black border)
  control::Vec2 offset = control::Vec2::Zero();  // m, tag centre in the robot frame
  double yaw = 0.0;    // rad, tag "up" (its top row) relative to the robot's heading
};

struct RobotLook {
  double height = 0.08;     // m, top of the body, where the tag lies
  Bgr colour{70, 70, 70};   // body
  TagSpec tag;
};

}  // namespace smbc::sim
