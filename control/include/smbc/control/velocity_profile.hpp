// Velocity reference (eq. 24).
#pragma once

#include <algorithm>
#include <cmath>

namespace smbc::control {

struct VelocityProfileParams {
  double v_max = 0.3;   // m/s, cruise speed
  double accel = 0.5;   // m/s^2, the profile's acceleration and deceleration a
  // Not in the paper (its section III.C suggests it): scale v_ref down to this fraction as
  // the closest obstacle approaches the stop distance. 1 = off, as in the paper.
  double obstacle_min_scale = 1.0;
  // Not in the paper (after nav2's regulated pure pursuit): scale v_ref down to this fraction as the
  // heading error |phi_ref - phi| grows to turn_full, so that a hard turn is made on a tight arc,
  // not a wide one that sweeps the body's side into what it turns away from. 1 = off.
  double turn_min_scale = 1.0;
  double turn_full = 1.5707963267948966;  // rad, heading error of the full slowdown (pi/2)
  // Not in the paper (smc only, off by default): the motion controller's forward speed saturated at
  // v_max, so that the body never runs faster (MotionControllerParams::v_cap). Off because it cost
  // runs on every benchmark measured (README, "Results").
  bool cap = false;
};

// The turn slowdown: 1 at no heading error, linear down to turn_min_scale at turn_full and beyond.
inline double turn_scale(const VelocityProfileParams& p, double heading_error) {
  const double f = std::clamp(std::abs(heading_error) / p.turn_full, 0.0, 1.0);
  return 1.0 - (1.0 - p.turn_min_scale) * f;
}

// Eq. 24 prints min(a*t, v_max*sqrt(2*a*d)), which mixes m/s with m^(3/2)/s^(3/2). Our
// reading is the trapezoid it describes in words: accelerate at a from t_i, cruise at
// v_max, and brake at a to stop at the goal: min(a*(t - t_i), v_max, sqrt(2*a*d)).
inline double velocity_reference(const VelocityProfileParams& p, double time_since_start, double goal_distance) {
  const double ramp = p.accel * std::max(0.0, time_since_start);
  const double brake = std::sqrt(2.0 * p.accel * std::max(0.0, goal_distance));
  return std::min({ramp, p.v_max, brake});
}

}  // namespace smbc::control
