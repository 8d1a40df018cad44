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
};

// Eq. 24 prints min(a*t, v_max*sqrt(2*a*d)), which mixes m/s with m^(3/2)/s^(3/2). Our
// reading is the trapezoid it describes in words: accelerate at a from t_i, cruise at
// v_max, and brake at a to stop at the goal: min(a*(t - t_i), v_max, sqrt(2*a*d)).
inline double velocity_reference(const VelocityProfileParams& p, double time_since_start, double goal_distance) {
  const double ramp = p.accel * std::max(0.0, time_since_start);
  const double brake = std::sqrt(2.0 * p.accel * std::max(0.0, goal_distance));
  return std::min({ramp, p.v_max, brake});
}

}  // namespace smbc::control
