#include "smbc/control/drive_to_goal.hpp"

#include <cmath>

#include "smbc/core/angle.hpp"

namespace smbc::control {

GoalErrors goal_errors(const Pose2& pose, const Vec2& goal, double k_att) {
  const Vec2 f = attractive_force(pose.position(), goal, k_att);
  const double mag = f.norm();
  const double theta = core::wrap_angle(pose.yaw - std::atan2(f.y(), f.x()));
  // Eq. 17 and 19: G_r_ref = |F|, G_phi_ref = 0.
  return {theta, mag - mag * std::cos(theta), 0.0 - mag * std::sin(theta)};
}

BehaviourOutput DriveToGoal::step(const Perception& in) {
  const GoalErrors g = goal_errors(in.pose, in.aim(), params_.k_att);
  // Eq. 20, b = 1 (eq. 18: G_dot = u).
  const double u_r = behaviour_smc_step(r_, g.e_r, params_.d_r, in.dt);
  const double u_phi = behaviour_smc_step(phi_, g.e_phi, params_.d_phi, in.dt);
  r_ = {u_r, g.e_r, in.dt};
  phi_ = {u_phi, g.e_phi, in.dt};
  const double theta_dtg = heading_from_force_rates(u_r, u_phi, g.theta);  // eq. 21
  return {core::wrap_half(theta_dtg - g.theta), 1.0};
}

}  // namespace smbc::control
