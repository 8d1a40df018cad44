#include "smbc/control/perception.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smbc::control {

namespace {

bool counts(const RangeReading& r, double ignore_beyond) {
  return r.hit && std::isfinite(r.range) && r.range <= ignore_beyond;
}

Vec2 endpoint(const RangeReading& r) { return r.range * Vec2(std::cos(r.bearing), std::sin(r.bearing)); }

}  // namespace

ObstacleForce obstacle_force(std::span<const RangeReading> ranges, double heading, double k_rep,
                             const ObstacleFilter& filter) {
  const double ignore_beyond = filter.ignore_beyond;
  ObstacleForce out;
  out.min_range = std::numeric_limits<double>::infinity();
  const std::size_t n = ranges.size();
  // The nearest hit's cluster, as the cyclic run of rays [nearest - left, nearest + right] (in the
  // layout's order): neighbours whose hit points are closer than the gap; a ray that sees nothing
  // ends it. Kept as counts, so that a controller step does not allocate.
  std::size_t nearest = n, left = 0, right = 0;
  if (std::isfinite(filter.cluster_gap)) {
    for (std::size_t i = 0; i < n; ++i)
      if (counts(ranges[i], ignore_beyond) && (nearest == n || ranges[i].range < ranges[nearest].range)) nearest = i;
    if (nearest == n) return out;
    auto joins = [&](std::size_t from, std::size_t to) {
      return counts(ranges[to], ignore_beyond) &&
             (endpoint(ranges[to]) - endpoint(ranges[from])).norm() <= filter.cluster_gap;
    };
    while (left + right + 1 < n && joins((nearest + right) % n, (nearest + right + 1) % n)) ++right;
    while (left + right + 1 < n && joins((nearest + n - left) % n, (nearest + 2 * n - left - 1) % n)) ++left;
  }
  auto in_cluster = [&](std::size_t i) {
    if (nearest == n) return true;  // no filter
    const std::size_t off = (i + n - nearest) % n;
    return off <= right || off >= n - left;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const RangeReading& r = ranges[i];
    if (!counts(r, ignore_beyond) || (!in_cluster(i) && r.range > filter.keep_within)) continue;
    const double d = std::max(r.range, filter.min_distance);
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
