#include "smbc/control/perception.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "smbc/control/speed_governor.hpp"

namespace smbc::control {

namespace {

bool counts(const RangeReading& r, double ignore_beyond) {
  return valid_hit(r) && r.range <= ignore_beyond;
}

}  // namespace

ObstacleForce obstacle_force(std::span<const RangeReading> ranges, double heading, double k_rep,
                             const ObstacleFilter& filter, std::span<double> scratch) {
  ObstacleForce out;
  out.min_range = std::numeric_limits<double>::infinity();
  const std::size_t n = ranges.size();
  auto kept = [&](std::size_t i) { return counts(ranges[i], filter.ignore_beyond); };
  auto add = [&](const RangeReading& r, double weight) {
    if (weight <= 0.0) return;
    const double d = std::max(r.range, filter.min_distance);
    const double a = heading + r.bearing;
    out.force -= weight * k_rep / (d * d) * Vec2(std::cos(a), std::sin(a));
    out.min_range = std::min(out.min_range, r.range);
    ++out.hits;
  };
  if (!std::isfinite(filter.cluster_gap)) {
    for (std::size_t i = 0; i < n; ++i)
      if (kept(i)) add(ranges[i], 1.0);
    return out;
  }
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    if (kept(i)) nearest = std::min(nearest, ranges[i].range);
  if (!std::isfinite(nearest)) return out;
  std::vector<double> own;
  if (scratch.size() < 2 * n) {
    own.resize(2 * n);
    scratch = own;
  }
  auto falloff = [&](double beyond) {  // 1 up to 0, then down to 0 over the fade (a step without one)
    if (filter.fade <= 0.0) return beyond <= 0.0 ? 1.0 : 0.0;
    return 1.0 - std::clamp(beyond / filter.fade, 0.0, 1.0);
  };
  // Each hit's weight, seeded by its range against the nearest's, then carried along the layout's
  // cyclic order through links (ray i - 1 to ray i): 1 while the two hit points lie closer than the
  // gap, fading beyond it, 0 where either ray sees nothing. A weight is the best product of links on
  // a path from a seed, so a run of linked hits (one obstacle) weighs what its nearest hit does;
  // one sweep each way of two turns finds every path. Both steps are continuous in the ranges.
  const std::span<double> weight = scratch.first(n), link = scratch.subspan(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n;
    weight[i] = kept(i) ? falloff(ranges[i].range - nearest) : 0.0;
    link[i] = kept(prev) && kept(i)
                  ? falloff((hit_point(ranges[i]) - hit_point(ranges[prev])).norm() - filter.cluster_gap)
                  : 0.0;
  }
  for (std::size_t k = 0; k < 2 * n; ++k) {
    const std::size_t i = k % n, prev = (i + n - 1) % n;
    weight[i] = std::max(weight[i], weight[prev] * link[i]);
  }
  for (std::size_t k = 2 * n; k-- > 0;) {
    const std::size_t i = k % n, prev = (i + n - 1) % n;
    weight[prev] = std::max(weight[prev], weight[i] * link[i]);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (kept(i)) add(ranges[i], std::max(weight[i], falloff(ranges[i].range - filter.keep_within)));
  return out;
}

Vec2 attractive_force(const Vec2& position, const Vec2& goal, double k_att) {
  const Vec2 to_goal = goal - position;
  return k_att * to_goal.norm() * to_goal;  // k_att * d^2 * r_hat
}

bool path_free(const Perception& in, double direction, double radius, double length) {
  // The hits in a frame whose +x points along `direction`: a straight line of curvature 0 there.
  const double rot = in.pose.yaw - direction;
  for (const RangeReading& r : in.ranges) {
    // A hit further than length + radius cannot touch the path: skipped before its trigonometry.
    if (!valid_hit(r) || r.range > length + radius) continue;
    const RangeReading turned{r.bearing + rot, r.range, true};
    if (arc_free_distance(hit_point(turned), 0.0, radius) < length) return false;
  }
  return true;
}

}  // namespace smbc::control
