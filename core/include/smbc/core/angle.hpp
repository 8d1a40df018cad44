// The one angle wrap of the project.
#pragma once

#include <cmath>
#include <numbers>

namespace smbc::core {

// Wraps into (-pi, pi].
inline double wrap_angle(double a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double r = std::remainder(a, two_pi);  // [-pi, pi]
  if (r <= -std::numbers::pi) r += two_pi;
  return r;
}

// Wraps into (-pi/2, pi/2] (period pi): the range of the plain atan of eq. 16 and 21.
inline double wrap_half(double a) {
  constexpr double pi = std::numbers::pi;
  double r = std::remainder(a, pi);  // [-pi/2, pi/2]
  if (r <= -pi / 2.0) r += pi;
  return r;
}

inline double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
inline double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace smbc::core
