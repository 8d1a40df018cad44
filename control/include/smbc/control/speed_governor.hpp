// Not in the paper: a speed governor on the wheel command, from the body's free distance along
// the arc that the command drives.
//   1. The robot is a disc of the body radius plus a margin; a hit already within the margin counts
//      against the body plus the inner margin, and one within that may come no closer.
//   2. The free distance s is the arc length along the command's arc (curvature omega / v) before
//      the disc first touches a hit point of the scan; while the wheels change over, the robot still
//      runs on the applied arc, so s is the shorter of the two.
//   3. The forward speed is lowered, the turn rate kept (a disc that turns in place touches nothing
//      new), until the robot can still stop within s after one more reaction time t (the control
//      period plus latency), braking at a share of the wheels' acceleration limit a:
//      v t + v^2 / (2 a) <= s.
//   4. Braking the way it travels, no wheel speeds up in that direction, so that the wheels'
//      acceleration goes into the stop rather than into the turn; and the braking ends at a stop.
//      A command that reverses the travel is left as capped on its own arc: the rule bounds the
//      speed one way only, and pushed such a command on past its cap (0.35 mm a tick into a disc
//      in BARN world 222, tests/control/speed_governor_test.cpp).
// A cap, not a behaviour: it acts only when the arc is blocked, and the paper's stack above it is
// unchanged. The sensed hit points are all it knows, so an edge between two rays is met by the margin.
#pragma once

#include <optional>
#include <span>

#include "smbc/control/types.hpp"

namespace smbc::control {

struct SpeedGovernorParams {
  bool enabled = true;
  double margin = 0.03;    // m, added to the body radius (edges between rays, tracking error)
  // m, for a hit already within the margin: so that a robot closer than the margin to a wall beside
  // it may still drive along the wall; what covers the robot's path while its wheels change over
  // (tests/control/speed_governor_test.cpp), not the gaps between rays
  double inner_margin = 0.005;
  double latency = 0.0;    // s, added to the control period as the reaction time
  // of the wheels' acceleration limit that the stop may use; a turn the command keeps needs the rest
  double brake_share = 0.5;
};

// Arc length the centre of a disc of radius rho travels, starting at the origin heading +x on a
// path of curvature kappa (1/m, positive to the left), before the disc touches p; +inf if it never
// does (on a line, or within the first turn of a circle). A p inside the disc already: 0 if it lies
// ahead (x > 0), else +inf (the disc moves away from it).
double arc_free_distance(const Vec2& p, double kappa, double rho);

// The largest speed v >= 0 with v t + v^2 / (2 a) <= s.
double stopping_speed(double s, double reaction_time, double decel);

// The command with its forward speed lowered, its turn rate kept, until v t + v^2 / (2 a) <= s holds
// on the arc it then drives and on the applied one's, if that drives the same way (backwards, the
// reversed arcs). Within the robot's wheel limits if the command is.
WheelSpeeds govern_speed(const WheelSpeeds& command, const std::optional<WheelSpeeds>& applied,
                         std::span<const RangeReading> ranges, const RobotConfig& robot,
                         const SpeedGovernorParams& params, double dt);

}  // namespace smbc::control
