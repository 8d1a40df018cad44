#include "smbc/control/plant.hpp"

#include <cmath>

#include "smbc/core/angle.hpp"

namespace smbc::control {

BodyVelocity body_velocity(const WheelSpeeds& w, double axle_length) {
  return {(w.right + w.left) / 2.0, (w.right - w.left) / axle_length};
}

WheelControls controls_from_wheels(const WheelSpeeds& w) { return {w.right + w.left, w.right - w.left}; }

WheelSpeeds wheels_from_controls(const WheelControls& u) { return {(u.u1 + u.u2) / 2.0, (u.u1 - u.u2) / 2.0}; }

Pose2 integrate_pose(const Pose2& q, const BodyVelocity& vel, double dt) {
  const double dyaw = vel.omega * dt;
  double dx, dy;
  if (std::abs(dyaw) < 1e-9) {
    // Second-order expansion of the arc: exact to rounding for |dyaw| this small.
    dx = vel.v * dt * (std::cos(q.yaw) - 0.5 * dyaw * std::sin(q.yaw));
    dy = vel.v * dt * (std::sin(q.yaw) + 0.5 * dyaw * std::cos(q.yaw));
  } else {
    const double r = vel.v / vel.omega;
    dx = r * (std::sin(q.yaw + dyaw) - std::sin(q.yaw));
    dy = -r * (std::cos(q.yaw + dyaw) - std::cos(q.yaw));
  }
  return {q.x + dx, q.y + dy, core::wrap_angle(q.yaw + dyaw)};
}

}  // namespace smbc::control
