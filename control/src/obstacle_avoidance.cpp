#include "smbc/control/obstacle_avoidance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "smbc/core/angle.hpp"

namespace smbc::control {

double proximity(double min_range, double d_safe, double d_stop) {
  if (!(d_safe > d_stop)) return min_range <= d_stop ? 1.0 : 0.0;
  return std::clamp((d_safe - min_range) / (d_safe - d_stop), 0.0, 1.0);
}

double nearness(double min_range, double d_safe, double d_far) {
  if (!(d_far > d_safe)) return 1.0;
  return std::clamp((d_far - min_range) / (d_far - d_safe), 0.0, 1.0);
}

BehaviourOutput ObstacleAvoidance::step(const Perception& in) {
  const ObstacleForce& obs = in.obstacles;
  const double mag = obs.force.norm();
  if (obs.hits == 0 || mag == 0.0) {
    reset();  // the encounter is over: the next one starts with zero history
    return {0.0, 0.0};
  }
  const double phi = in.pose.yaw;
  const double theta_obs = std::atan2(-obs.force.y(), -obs.force.x());
  const double theta = core::wrap_angle(phi - theta_obs);  // eq. 12

  const double sin_theta = std::sin(theta);
  if (std::abs(sin_theta) > params_.side_hysteresis || side_ == 0) {
    if (std::abs(sin_theta) > params_.side_hysteresis) {
      side_ = sin_theta > 0.0 ? 1 : -1;
    } else {
      // Dead ahead: keep the obstacle on the side that leaves the robot turned toward the goal.
      // s = +1 puts the obstacle on the right, i.e. turns the robot left of theta_obs.
      const Vec2 g = in.aim() - in.pose.position();
      side_ = core::wrap_angle(std::atan2(g.y(), g.x()) - theta_obs) >= 0.0 ? 1 : -1;
    }
  }

  double p = 0.0;
  double target = side_ * std::numbers::pi / 2.0;
  if (params_.distance_addition) {
    p = proximity(obs.min_range, params_.d_safe, stop_distance(params_, in.robot));
    target = side_ * (std::numbers::pi / 2.0 + params_.gamma_max * p);
  }
  // Eq. 14 with the references of step 4.
  const double e_r = mag * std::cos(target) - mag * std::cos(theta);
  const double e_phi = mag * std::sin(target) - mag * sin_theta;
  // Eq. 15, b = 1 (eq. 13).
  const double u_r = behaviour_smc_step(r_, e_r, params_.d_r, in.dt);
  const double u_phi = behaviour_smc_step(phi_, e_phi, params_.d_phi, in.dt);
  r_ = {u_r, e_r, in.dt};
  phi_ = {u_phi, e_phi, in.dt};
  const double theta_oa = heading_from_force_rates(u_r, u_phi, theta);  // eq. 16

  const double a = avoidance_weight(velocity_force_angle(phi, obs.force), params_.weight) *  // eq. 22
                   nearness(obs.min_range, params_.d_safe, params_.d_far);
  if (params_.release_behind && std::abs(theta) > std::abs(target))
    p *= (std::numbers::pi - std::abs(theta)) / (std::numbers::pi - std::abs(target));
  return {core::wrap_half(theta_oa - theta), std::max(a, p)};
}

}  // namespace smbc::control
