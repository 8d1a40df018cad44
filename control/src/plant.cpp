// The arc's Jacobians (arc_jacobians):
//   1. With d = omega dt, s1 = sin(d)/d and c1 = (1 - cos d)/d, the exact arc of integrate_pose is
//        x' = x + v dt (cos(yaw) s1 - sin(yaw) c1),  y' = y + v dt (sin(yaw) s1 + cos(yaw) c1),
//        yaw' = yaw + d,
//      i.e. the displacement is v dt R(yaw) [s1, c1]^T: (v/omega)(sin(yaw + d) - sin(yaw)) expanded.
//   2. d/d(yaw) turns R(yaw) by 90 degrees: dx'/dyaw = -(y' - y), dy'/dyaw = x' - x.
//   3. d/dv = dt R(yaw) [s1, c1]^T; d/d(omega) = v dt^2 R(yaw) [s1', c1']^T with
//      s1' = (cos d - s1)/d and c1' = (sin d - c1)/d; d(yaw')/d(omega) = dt.
//   4. s1, c1 and their derivatives are regular at d = 0; below |d| = 1e-3 their Taylor series
//      replace the quotients, whose cancellation (s1': error ~ eps/d) would cost digits.
#include "smbc/control/plant.hpp"

#include <algorithm>
#include <cmath>

#include "smbc/core/angle.hpp"

namespace smbc::control {

namespace {

// Step 4 of the comment above.
struct ArcFactors {
  double s1, c1, ds1, dc1;
};
ArcFactors arc_factors(double d) {
  if (std::abs(d) < 1e-3) {
    // The first terms left out are below d^5/840 ~ 1e-18.
    const double d2 = d * d;
    return {1.0 - d2 / 6.0 + d2 * d2 / 120.0, d / 2.0 - d * d2 / 24.0 + d * d2 * d2 / 720.0, -d / 3.0 + d * d2 / 30.0,
            0.5 - d2 / 8.0 + d2 * d2 / 144.0};
  }
  const double s1 = std::sin(d) / d;
  const double half = std::sin(d / 2.0);
  const double c1 = 2.0 * half * half / d;  // 1 - cos d = 2 sin^2(d/2), without the cancellation
  return {s1, c1, (std::cos(d) - s1) / d, (std::sin(d) - c1) / d};
}

}  // namespace

BodyVelocity body_velocity(const WheelSpeeds& w, double axle_length) {
  return {(w.right + w.left) / 2.0, (w.right - w.left) / axle_length};
}

WheelControls controls_from_wheels(const WheelSpeeds& w) { return {w.right + w.left, w.right - w.left}; }

WheelSpeeds wheels_from_controls(const WheelControls& u) { return {(u.u1 + u.u2) / 2.0, (u.u1 - u.u2) / 2.0}; }

WheelSpeeds limit_wheels(const WheelSpeeds& command, const WheelSpeeds& now, const RobotConfig& robot, double dt) {
  const double dv = robot.max_wheel_accel * dt, vmax = robot.max_wheel_speed;
  auto limit = [&](double cmd, double was) { return std::clamp(std::clamp(cmd, was - dv, was + dv), -vmax, vmax); };
  return {limit(command.right, now.right), limit(command.left, now.left)};
}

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

WheelSpeeds wheel_speeds_between(const Pose2& a, const Pose2& b, double dt, const RobotConfig& robot) {
  const double dyaw = core::wrap_angle(b.yaw - a.yaw);
  const double mid = a.yaw + 0.5 * dyaw;
  const double along = (b.x - a.x) * std::cos(mid) + (b.y - a.y) * std::sin(mid);
  // chord = arc * sin(dyaw/2) / (dyaw/2)
  const double half = 0.5 * dyaw;
  const double arc = std::abs(half) < 1e-9 ? along : along * half / std::sin(half);
  const double v = arc / dt, omega = dyaw / dt;
  return {v + 0.5 * omega * robot.axle_length, v - 0.5 * omega * robot.axle_length};
}

ArcJacobians arc_jacobians(const Pose2& q, const BodyVelocity& vel, double dt) {
  const ArcFactors f = arc_factors(vel.omega * dt);
  const double c = std::cos(q.yaw), s = std::sin(q.yaw);
  // Steps 1 and 3: R(yaw) [s1, c1]^T and R(yaw) [s1', c1']^T.
  const double ax = c * f.s1 - s * f.c1, ay = s * f.s1 + c * f.c1;
  const double bx = c * f.ds1 - s * f.dc1, by = s * f.ds1 + c * f.dc1;
  const double dist = vel.v * dt;
  ArcJacobians j;
  j.state << 1.0, 0.0, -dist * ay,  //
      0.0, 1.0, dist * ax,          //
      0.0, 0.0, 1.0;
  j.velocity << dt * ax, dist * dt * bx,  //
      dt * ay, dist * dt * by,            //
      0.0, dt;
  return j;
}

}  // namespace smbc::control
