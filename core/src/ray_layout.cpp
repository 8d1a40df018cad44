#include "smbc/core/ray_layout.hpp"

#include <algorithm>
#include <cmath>

#include "smbc/core/angle.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::core {

void validate(const RayLayout& p) {
  if (p.bearings.empty()) {
    if (p.rays < 1) throw InputError::quantity("rays", "must be at least 1, got " + std::to_string(p.rays));
    if (p.rays > kMaxRays)
      throw InputError::quantity("rays", "must be at most " + std::to_string(kMaxRays) + ", got " + std::to_string(p.rays));
    if (!std::isfinite(p.fov) || p.fov <= 0.0)
      throw InputError::quantity("fov", "must be a positive number, got " + format_number(p.fov));
  }
  for (double b : p.bearings)
    if (!std::isfinite(b)) throw InputError::quantity("bearings", "must be finite, got " + format_number(b));
  if (!std::isfinite(p.max_range) || p.max_range <= 0.0)
    throw InputError::quantity("max_range", "must be positive, got " + format_number(p.max_range));
}

std::vector<double> ray_bearings(const RayLayout& p) {
  if (!p.bearings.empty()) return p.bearings;
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(std::max(p.rays, 0)));
  constexpr double two_pi = 2.0 * std::numbers::pi;
  if (p.fov >= two_pi) {
    for (int i = 0; i < p.rays; ++i) out.push_back(wrap_angle(two_pi * i / p.rays));
  } else if (p.rays == 1) {
    out.push_back(0.0);
  } else {
    for (int i = 0; i < p.rays; ++i) out.push_back(-0.5 * p.fov + p.fov * i / (p.rays - 1));
  }
  return out;
}

}  // namespace smbc::core
