#include "smbc/control/time_to_collision.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "smbc/core/angle.hpp"

namespace smbc::control {

double time_to_collision(const Vec2& p, const Vec2& v, double radius) {
  const double c = p.squaredNorm() - radius * radius;
  const double b = p.dot(v);  // half the rate of |p|^2: negative while they close
  // Already within the radius (inflated by the stop margin): due now while closing, and never
  // while parting, so that parting headings stay open.
  if (c <= 0.0) return b < 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  // |p + v t|^2 = R^2: a t^2 + 2 b t + c = 0; the first root, when they close and meet at all.
  const double a = v.squaredNorm();
  const double disc = b * b - a * c;
  if (b >= 0.0 || a == 0.0 || disc < 0.0) return std::numeric_limits<double>::infinity();
  return c / (-b + std::sqrt(disc));  // = (-b - sqrt(disc)) / a, without the cancellation
}

double min_time_to_collision(const Perception& in, const Vec2& velocity, double radius) {
  double t = std::numeric_limits<double>::infinity();
  for (const MovingDisc& m : in.movers)
    t = std::min(t, time_to_collision(m.position - in.pose.position(), m.velocity - velocity, radius + m.radius));
  return t;
}

BehaviourOutput TimeToCollision::step(const Perception& in) {
  if (in.movers.empty()) {
    side_ = 0;
    return {};
  }
  const Vec2 to_goal = in.aim() - in.pose.position();
  const double goal_bearing = std::atan2(to_goal.y(), to_goal.x());
  const auto at = [&](double heading) -> Vec2 { return cruise_ * Vec2(std::cos(heading), std::sin(heading)); };
  // Step 2.
  const double risk = std::min(min_time_to_collision(in, in.velocity, reach_),
                               min_time_to_collision(in, at(goal_bearing), reach_));
  const double claim = std::clamp(2.0 * (1.0 - risk / params_.horizon), 0.0, 1.0);
  if (claim == 0.0) {
    side_ = 0;
    return {};
  }
  // Step 3.
  constexpr int kHeadings = 72;
  double best_cost = std::numeric_limits<double>::infinity();
  double best = 0.0;
  int best_side = 0;
  for (int k = 0; k < kHeadings; ++k) {
    const double off = core::wrap_angle(k * (2.0 * std::numbers::pi / kHeadings) - std::numbers::pi);
    const double heading = goal_bearing + off;
    const int side = off < 0.0 ? -1 : off > 0.0 ? 1 : 0;
    const double ttc = min_time_to_collision(in, at(heading), reach_);
    double cost = std::abs(off) + (side > 0 ? params_.pass_bias : 0.0);  // step 4
    if (side_ != 0 && side != 0 && side != side_) cost += params_.hysteresis;
    if (ttc < params_.horizon) cost += 2.0 * std::numbers::pi * (1.0 + (params_.horizon - ttc) / params_.horizon);
    // The scan test last, and only for a heading that would win: it costs a pass over the rays.
    if (cost < best_cost && path_free(in, heading, stop_range_, look_ahead_)) {
      best_cost = cost;
      best = heading;
      best_side = side;
    }
  }
  if (!std::isfinite(best_cost)) {
    side_ = 0;
    return {};
  }
  side_ = best_side;
  return {core::wrap_angle(best - in.pose.yaw), claim};
}

}  // namespace smbc::control
