#include "smbc/control/perception.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smbc::control {

ObstacleForce obstacle_force(std::span<const RangeReading> ranges, double heading, double k_rep,
                             double ignore_beyond, double min_distance) {
  ObstacleForce out;
  out.min_range = std::numeric_limits<double>::infinity();
  for (const RangeReading& r : ranges) {
    if (!r.hit || !std::isfinite(r.range) || r.range > ignore_beyond) continue;
    const double d = std::max(r.range, min_distance);
    const double a = heading + r.bearing;
    out.force -= k_rep / (d * d) * Vec2(std::cos(a), std::sin(a));
    out.min_range = std::min(out.min_range, r.range);
    ++out.hits;
  }
  return out;
}

Vec2 attractive_force(const Vec2& position, const Vec2& goal, double k_att) {
  const Vec2 to_goal = goal - position;
  return k_att * to_goal.norm() * to_goal;  // k_att * d^2 * r_hat
}

}  // namespace smbc::control
