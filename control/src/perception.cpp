#include "smbc/control/perception.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "smbc/control/speed_governor.hpp"
#include "smbc/core/angle.hpp"

namespace smbc::control {

namespace {

bool counts(const RangeReading& r, double ignore_beyond) {
  return valid_hit(r) && r.range <= ignore_beyond;
}

}  // namespace

bool scan_is_ring(std::span<const RangeReading> ranges) {
  const std::size_t n = ranges.size();
  if (n < 3) return false;
  const double spacing = std::abs(core::wrap_angle(ranges[1].bearing - ranges[0].bearing));
  return std::abs(std::abs(core::wrap_angle(ranges[0].bearing - ranges[n - 1].bearing)) - spacing) < 0.5 * spacing;
}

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
  // gap, fading beyond it, 0 where either ray sees nothing and across a partial fan's blind sector.
  // A weight is the best product of links on a path from a seed, so a run of linked hits (one
  // obstacle) weighs what its nearest hit does; one sweep each way of two turns finds every path.
  // Both steps are continuous in the ranges.
  const std::span<double> weight = scratch.first(n), link = scratch.subspan(n, n);
  const bool ring = scan_is_ring(ranges);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n;
    weight[i] = kept(i) ? falloff(ranges[i].range - nearest) : 0.0;
    link[i] = (i > 0 || ring) && kept(prev) && kept(i)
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

namespace {

// A hit that lies on the line through two others within a centimetre (and a tenth of their
// distance): the three are on one straight wall.
bool on_line(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len = d.norm();
  const double off = std::abs(d.x() * (p.y() - a.y()) - d.y() * (p.x() - a.x())) / len;
  return off <= 0.01 + 0.1 * len;
}

// Whether a disc of `radius` driven `length` along +x meets a corner that could stand unseen between
// the neighbouring hits p1, p2 (closer together than the body, not in line with p0 or p3), p0 and p3
// the hits before and after them, if those rays hit.
bool corner_blocks(const Vec2* p0, const Vec2& p1, const Vec2& p2, const Vec2* p3, double radius, double length) {
  if ((p0 && on_line(*p0, p1, p2)) || (p3 && on_line(*p3, p1, p2))) return false;
  const Vec2 m = 0.5 * (p1 + p2), half = 0.5 * (p2 - p1);
  Vec2 out(-half.y(), half.x());  // toward the robot
  if (out.dot(m) > 0.0) out = -out;
  // With a further hit on each face the corner is where the faces' lines meet: in front of the
  // chord a corner that sticks out; behind it an inside corner, which the two hits already bound;
  // farther than a chord off, faces too nearly in line (a wall, read with noise) to hide anything.
  if (p0 && p3) {
    const Vec2 d1 = p1 - *p0, d2 = *p3 - p2;
    const double cross = d1.x() * d2.y() - d1.y() * d2.x();
    if (std::abs(cross) <= 1e-12) return false;
    const Vec2 apex = p1 + ((p2 - p1).x() * d2.y() - (p2 - p1).y() * d2.x()) / cross * d1;
    return (apex - m).norm() <= 2.0 * half.norm() && (apex - m).dot(out) > 0.0 &&
           arc_free_distance(apex, 0.0, radius) < length;
  }
  // A face seen by one ray only: the apex of a right angle is anywhere on the half circle on p1 p2
  // facing the robot (Thales); three points of it, at 45, 90 and 135 degrees from p1, stand for it
  // (between them it lies within 8 % of the half chord of one).
  constexpr double kC = 0.70710678118654752;
  for (const Vec2& apex : {Vec2(m + out), Vec2(m + kC * (out - half)), Vec2(m + kC * (out + half))})
    if (arc_free_distance(apex, 0.0, radius) < length) return true;
  return false;
}

}  // namespace

bool path_free(const Perception& in, double direction, double radius, double length) {
  // The hits in a frame whose +x points along `direction`: a straight line of curvature 0 there.
  const double rot = in.pose.yaw - direction;
  const auto point = [&](const RangeReading& r) { return hit_point(RangeReading{r.bearing + rot, r.range, true}); };
  for (const RangeReading& r : in.ranges) {
    // A hit further than length + radius cannot touch the path: skipped before its trigonometry.
    if (!valid_hit(r) || r.range > length + radius) continue;
    if (arc_free_distance(point(r), 0.0, radius) < length) return false;
  }
  // Corners between rays (corner_blocks), for neighbours closer together than the body: a wider gap
  // is a way through, which the rays themselves bound. Only for rays more than kDenseRays apart:
  // nearer, a corner lies within 4.4 % of its range of the rays' readings, which the margins cover
  // (BARN's 360-ray ring and 720-beam lidar are left as they were).
  constexpr double kDenseRays = 5.0 * std::numbers::pi / 180.0;
  const std::size_t n = in.ranges.size();
  if (n < 3) return true;
  const double spacing = std::abs(core::wrap_angle(in.ranges[1].bearing - in.ranges[0].bearing));
  if (spacing <= kDenseRays) return true;
  const bool ring = scan_is_ring(in.ranges);
  // The hit `step` rays from ray i (round the ring if it is one), or none.
  const auto hit_at = [&](std::size_t i, long step) -> const RangeReading* {
    long j = static_cast<long>(i) + step;
    if (ring) j = (j + static_cast<long>(n)) % static_cast<long>(n);
    if (j < 0 || j >= static_cast<long>(n)) return nullptr;
    const RangeReading& r = in.ranges[static_cast<std::size_t>(j)];
    return valid_hit(r) ? &r : nullptr;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const RangeReading* a = hit_at(i, 0);
    const RangeReading* b = hit_at(i, 1);
    if (!a || !b || std::min(a->range, b->range) > length + 2.0 * radius) continue;
    const Vec2 p1 = point(*a), p2 = point(*b);
    if ((p2 - p1).norm() > 2.0 * radius) continue;
    const RangeReading* before = hit_at(i, -1);
    const RangeReading* after = hit_at(i, 2);
    const Vec2 p0 = before ? point(*before) : p1, p3 = after ? point(*after) : p2;
    if (corner_blocks(before ? &p0 : nullptr, p1, p2, after ? &p3 : nullptr, radius, length)) return false;
  }
  return true;
}

}  // namespace smbc::control
