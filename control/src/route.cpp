#include "smbc/control/route.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smbc::control {

Route::Route(const RouteParams& params, double body_radius, double stop_range)
    : params_(params), body_radius_(body_radius), stop_range_(stop_range) {
  n_ = std::max(1, static_cast<int>(std::ceil(params_.extent / params_.cell)));
  const std::size_t cells = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  marked_.assign(cells, 0);
  cost_.assign(cells, 1.0f);
  search_.resize(n_, n_);
  // Step 2's costs around a mark depend on the offset alone: worked out once.
  const double reach = body_radius_ + params_.clearance;
  const int k = static_cast<int>(std::ceil(reach / params_.cell));
  for (int dr = -k; dr <= k; ++dr)
    for (int dc = -k; dc <= k; ++dc) {
      const double d = params_.cell * std::hypot(dc, dr);
      if (d >= reach) continue;
      const double cost = d < body_radius_ ? kBodyCost
                                           : 1.0 + params_.clearance_cost * (1.0 - (d - body_radius_) / params_.clearance);
      stamp_.push_back({dc, dr, static_cast<float>(cost)});
    }
}

int Route::index_of(Vec2 p) const {
  const double c = std::floor((p.x() - origin_.x()) / params_.cell);
  const double r = std::floor((p.y() - origin_.y()) / params_.cell);
  if (!(c >= 0.0 && r >= 0.0 && c < n_ && r < n_)) return -1;  // also NaN
  return static_cast<int>(r) * n_ + static_cast<int>(c);
}

Vec2 Route::centre_of(int index) const {
  return origin_ + params_.cell * Vec2(index % n_ + 0.5, index / n_ + 0.5);
}

bool Route::marked(Vec2 p) const {
  const int id = index_of(p);
  return id >= 0 && marked_[static_cast<std::size_t>(id)] != 0;
}

double Route::route_distance(Vec2 p) const {
  const int id = index_of(p);
  if (id < 0 || !planned_ || !window_.contains(id % n_, id / n_)) return std::numeric_limits<double>::infinity();
  return search_.distance(id);
}

void Route::centre(Vec2 robot, Vec2 goal) {
  origin_ = 0.5 * (robot + goal) - Vec2::Constant(0.5 * n_ * params_.cell);
  std::fill(marked_.begin(), marked_.end(), std::uint8_t{0});
  std::fill(cost_.begin(), cost_.end(), 1.0f);
  placed_ = true;
  planned_ = false;
}

// Step 2 around a newly marked cell: the costs only rise, so one stamp per mark keeps them.
void Route::stamp(int col, int row) {
  for (const Stamp& k : stamp_) {
    const int c = col + k.dc, r = row + k.dr;
    if (c < 0 || r < 0 || c >= n_ || r >= n_) continue;
    float& slot = cost_[static_cast<std::size_t>(r) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(c)];
    slot = std::max(slot, k.cost);
  }
  cost_[static_cast<std::size_t>(row) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(col)] =
      std::numeric_limits<float>::infinity();
}

void Route::mark(Vec2 p) {
  const int id = index_of(p);
  if (id < 0 || marked_[static_cast<std::size_t>(id)] != 0) return;
  marked_[static_cast<std::size_t>(id)] = 1;
  stamp(id % n_, id / n_);
  changed_ = true;
}

void Route::mark_segment(Vec2 a, Vec2 b) {
  // Half-cell steps visit every cell the segment crosses but a corner's diagonal neighbour, which
  // the body's stamp covers anyway.
  const int steps = static_cast<int>(std::ceil((b - a).norm() / (0.5 * params_.cell)));
  for (int s = 1; s < steps; ++s) mark(a + (b - a) * (static_cast<double>(s) / steps));
}

void Route::plan(Vec2 robot, Vec2 goal) {
  const double m = params_.margin;
  const Vec2 lo = robot.cwiseMin(goal) - Vec2::Constant(m), hi = robot.cwiseMax(goal) + Vec2::Constant(m);
  window_ = {static_cast<int>(std::floor((lo.x() - origin_.x()) / params_.cell)),
             static_cast<int>(std::floor((lo.y() - origin_.y()) / params_.cell)),
             static_cast<int>(std::ceil((hi.x() - origin_.x()) / params_.cell)),
             static_cast<int>(std::ceil((hi.y() - origin_.y()) / params_.cell))};
  window_ = {std::max(window_.col0, 0), std::max(window_.row0, 0), std::min(window_.col1, n_),
             std::min(window_.row1, n_)};
  search_.run(goal_cell_, params_.cell, [this](int id) { return static_cast<double>(cost_[static_cast<std::size_t>(id)]); },
              window_);
  planned_ = true;
  changed_ = false;
}

Vec2 Route::update(const Perception& in) {
  const Vec2 robot = in.pose.position();
  // Step 1: a grid that holds both, with a cell to spare.
  const auto inside = [&](Vec2 p) {
    const Vec2 q = p - origin_;
    const double lo = params_.cell, hi = (n_ - 1) * params_.cell;
    return q.x() >= lo && q.y() >= lo && q.x() < hi && q.y() < hi;
  };
  if (!placed_ || !inside(robot) || !inside(in.goal)) {
    centre(robot, in.goal);
    if (!inside(robot) || !inside(in.goal)) return in.goal;  // further apart than the memory reaches
  }

  const double c = std::cos(in.pose.yaw), s = std::sin(in.pose.yaw);
  const auto world = [&](const RangeReading& r) {
    const Vec2 h = hit_point(r);
    return Vec2(robot.x() + c * h.x() - s * h.y(), robot.y() + s * h.x() + c * h.y());
  };
  const auto on_mover = [&](Vec2 p) {
    for (const MovingDisc& m : in.movers)
      if ((p - m.position).norm() < m.radius + params_.cell) return true;
    return false;
  };
  const std::size_t n = in.ranges.size();
  bool have_last = false;
  Vec2 last = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const RangeReading& r = in.ranges[i];
    if (!valid_hit(r)) {
      have_last = false;
      continue;
    }
    const Vec2 p = world(r);
    if (on_mover(p)) {
      have_last = false;
      continue;
    }
    mark(p);
    if (have_last && (p - last).norm() < 2.0 * stop_range_) mark_segment(last, p);
    have_last = true;
    last = p;
  }
  // A ring closes: its last ray's neighbour is its first (not so a partial fan's two ends).
  if (have_last && scan_is_ring(in.ranges) && valid_hit(in.ranges[0])) {
    const Vec2 p = world(in.ranges[0]);
    if (!on_mover(p) && (p - last).norm() < 2.0 * stop_range_) mark_segment(last, p);
  }

  // Step 3.
  const int goal_cell = index_of(in.goal);
  const int robot_cell = index_of(robot);
  const bool due = changed_ && in.t - last_plan_ >= params_.replan_period;
  if (!planned_ || goal_cell != goal_cell_ || due || !window_.contains(robot_cell % n_, robot_cell / n_)) {
    goal_cell_ = goal_cell;
    last_plan_ = in.t;
    plan(robot, in.goal);
  }

  // Step 4.
  int cur = robot_cell;
  double d = search_.distance(cur);
  if (!std::isfinite(d)) return in.goal;
  const float start_cost = cost_[static_cast<std::size_t>(robot_cell)];
  const auto visible = [&](int cell) {
    const Vec2 a = robot, b = centre_of(cell);
    const int steps = static_cast<int>(std::ceil((b - a).norm() / (0.5 * params_.cell)));
    for (int k = 1; k <= steps; ++k) {
      const float c = cost_[static_cast<std::size_t>(index_of(a + (b - a) * (static_cast<double>(k) / steps)))];
      if (c >= static_cast<float>(kBodyCost) && c > start_cost) return false;
    }
    return true;
  };
  const Vec2 line = (in.goal - robot).normalized();
  int seen = -1;
  double travelled = 0.0;
  while (travelled < params_.lookahead && cur != goal_cell_) {
    // Of the neighbours on a shortest path (several, on open floor), the one nearest the line from
    // the robot to the goal: a Bresenham line there, not a diagonal and then a straight.
    const int col = cur % n_, row = cur / n_;
    const double cost_here = cost_[static_cast<std::size_t>(cur)];
    int best = -1;
    double best_off = std::numeric_limits<double>::infinity(), best_step = 0.0;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        if ((dr == 0 && dc == 0) || !window_.contains(col + dc, row + dr)) continue;
        const int next = cur + dr * n_ + dc;
        const double step = params_.cell * std::hypot(dc, dr);
        if (!(search_.distance(next) + step * cost_here <= d + 1e-9 * (1.0 + d))) continue;
        const Vec2 q = centre_of(next) - robot;
        const double off = std::abs(q.x() * line.y() - q.y() * line.x());
        if (off < best_off) {
          best = next;
          best_off = off;
          best_step = step;
        }
      }
    if (best < 0) break;
    cur = best;
    d = search_.distance(cur);
    travelled += best_step;
    if (seen >= 0 && !visible(cur)) break;
    seen = cur;
  }
  if (seen < 0 || seen == goal_cell_) return in.goal;
  return centre_of(seen);
}

}  // namespace smbc::control
