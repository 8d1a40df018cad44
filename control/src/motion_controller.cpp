#include "smbc/control/motion_controller.hpp"

#include <algorithm>
#include <cmath>

#include "smbc/core/angle.hpp"

namespace smbc::control {

MotionController::MotionController(const MotionControllerParams& params, const RobotConfig& robot)
    : params_(params), robot_(robot) {}

void MotionController::reset() {
  started_ = false;
  u1_ = {};
  u2_ = {};
  last_ = {};
}

WheelSpeeds saturate_wheels(const WheelControls& u, const WheelSpeeds& last, const RobotConfig& robot, double dt,
                            double v_cap) {
  // |v_R|, |v_L| <= m  <=>  |u1| + |u2| <= 2m. Turning keeps priority: an obstacle is avoided
  // by turning, so speed gives way first.
  const double m2 = 2.0 * robot.max_wheel_speed;
  const double u2 = std::clamp(u.u2, -m2, m2);
  const double room = std::min(m2 - std::abs(u2), 2.0 * v_cap);
  const double u1 = std::clamp(u.u1, -room, room);
  WheelSpeeds w = wheels_from_controls({u1, u2});
  const double dv = robot.max_wheel_accel * dt;
  w.right = std::clamp(w.right, last.right - dv, last.right + dv);
  w.left = std::clamp(w.left, last.left - dv, last.left + dv);
  return w;
}

WheelSpeeds MotionController::step(const Pose2& pose, double v_ref, double phi_ref, double dt,
                                   const std::optional<WheelSpeeds>& applied) {
  const Vec2 p = pose.position();
  if (!started_) {
    ref_ = p;
    started_ = true;
  }
  if (applied && started_) {
    const WheelControls a = controls_from_wheels(*applied);
    u1_.u = a.u1;
    u2_.u = a.u2;
    last_ = *applied;
  }
  // Eq. 2, one explicit Euler step of the reference point.
  ref_ += v_ref * dt * Vec2(std::cos(phi_ref), std::sin(phi_ref));
  Vec2 e = ref_ - p;
  if (e.norm() > params_.max_ref_error) {
    e *= params_.max_ref_error / e.norm();
    ref_ = p + e;
  }
  // Eq. 3.
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double e_r = e.x() * c + e.y() * s;
  const double e_phi = -e.x() * s + e.y() * c;
  // Eq. 4 (lost; our reading, see the file comment).
  const double sigma_r = e_r;
  const double sigma_phi = core::wrap_angle(phi_ref + std::atan2(e_phi, params_.lookahead) - pose.yaw);

  // Eq. 7 with the b of eq. 5: r_dot = u1/2, phi_dot = u2/L.
  const WheelControls u{smc_step(u1_, sigma_r, 0.5, params_.d_r, dt),
                        smc_step(u2_, sigma_phi, 1.0 / robot_.axle_length, params_.d_phi, dt)};
  const WheelSpeeds w = saturate_wheels(u, last_, robot_, dt, params_.v_cap);
  const WheelControls sent = controls_from_wheels(w);
  u1_ = {sent.u1, sigma_r};
  u2_ = {sent.u2, sigma_phi};
  last_ = w;
  return w;
}

}  // namespace smbc::control
