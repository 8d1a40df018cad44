#include "smbc/control/speed_governor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace smbc::control {

double arc_free_distance(const Vec2& p, double kappa, double rho) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Inside already (the margin, or tracking error): blocked if ahead, free if the disc leaves it.
  if (p.squaredNorm() <= rho * rho) return p.x() > 0.0 ? 0.0 : kInf;
  if (std::abs(kappa) < 1e-9) {  // a line along +x
    if (std::abs(p.y()) >= rho) return kInf;
    const double s = p.x() - std::sqrt(rho * rho - p.y() * p.y());
    return s >= 0.0 ? s : kInf;  // s < 0 outside the disc: the point is behind
  }
  // Mirror a right turn into a left one. The centre runs on the circle of radius R about c = (0, R):
  // at turned angle theta it is c + R (sin theta, -cos theta).
  const double r = 1.0 / std::abs(kappa);
  const Vec2 q(p.x(), (kappa > 0.0 ? p.y() : -p.y()) - r);
  const double dq = q.norm();
  // |centre - p|^2 = R^2 + dq^2 - 2 R dq cos(theta - theta_p) <= rho^2.
  const double c = (r * r + dq * dq - rho * rho) / (2.0 * r * dq);
  if (c >= 1.0) return kInf;
  const double half = std::acos(std::max(c, -1.0));
  const double theta_p = std::atan2(q.x(), -q.y());
  const double first = std::fmod(theta_p - half + 4.0 * std::numbers::pi, 2.0 * std::numbers::pi);
  return r * first;
}

double stopping_speed(double s, double reaction_time, double decel) {
  if (s <= 0.0) return 0.0;
  if (!std::isfinite(s)) return std::numeric_limits<double>::infinity();
  const double t = reaction_time;
  return decel * (std::sqrt(t * t + 2.0 * s / decel) - t);
}

namespace {

// The free distance along the arc of wheel speeds w (driving backwards: the mirrored arc).
// A point already within the margin counts against the inner disc: otherwise a robot that has come
// closer than the margin to a wall beside it may not drive along the wall, only turn.
double free_distance(const WheelSpeeds& w, std::span<const RangeReading> ranges, double axle, double inner,
                     double rho) {
  const double v = 0.5 * (w.right + w.left);
  if (v == 0.0) return std::numeric_limits<double>::infinity();  // turning in place
  const double kappa = (w.right - w.left) / axle / v;               // omega / v
  double free = std::numeric_limits<double>::infinity();
  for (const RangeReading& r : ranges) {
    if (!valid_hit(r)) continue;
    // Backwards: the point mirrored (x -> -x) and the robot facing the other way; omega / v, with v
    // negative, is already the curvature in that mirrored frame.
    const Vec2 p = hit_point(r);
    // Within the inner disc already (the body touching, or nearly): it may not come any closer.
    const double contact = r.range > rho ? rho : r.range > inner ? inner : r.range - 1e-6;
    free = std::min(free, arc_free_distance(v > 0.0 ? p : Vec2(-p.x(), p.y()), kappa, contact));
  }
  return free;
}

}  // namespace

WheelSpeeds govern_speed(const WheelSpeeds& command, const std::optional<WheelSpeeds>& applied,
                         std::span<const RangeReading> ranges, const RobotConfig& robot,
                         const SpeedGovernorParams& params, double dt) {
  if (!params.enabled) return command;
  const double rho = robot.body_radius + params.margin;
  const double inner = robot.body_radius + std::min(params.inner_margin, params.margin);
  const double reaction = dt + params.latency, decel = params.brake_share * robot.max_wheel_accel;
  auto stoppable = [&](const WheelSpeeds& w, double free) {
    return std::abs(0.5 * (w.right + w.left)) <= stopping_speed(free, reaction, decel);
  };
  const double v = 0.5 * (command.right + command.left);
  const double v_applied = applied ? 0.5 * (applied->right + applied->left) : 0.0;
  // The robot runs on in the applied arc while its wheels change over, whatever the command.
  const double applied_free = v_applied != 0.0 ? free_distance(*applied, ranges, robot.axle_length, inner, rho)
                                               : std::numeric_limits<double>::infinity();
  const double half_turn = 0.5 * (command.right - command.left);  // omega * axle / 2
  auto at = [&](double speed) { return WheelSpeeds{speed + half_turn, speed - half_turn}; };
  auto safe = [&](double speed) {  // lowering the speed tightens the arc, so each speed has its own
    const WheelSpeeds w = at(speed);
    return stoppable(w, std::min(speed * v_applied > 0.0 ? applied_free : std::numeric_limits<double>::infinity(),
                                 free_distance(w, ranges, robot.axle_length, inner, rho)));
  };
  const bool applied_safe = v_applied == 0.0 || stoppable(*applied, applied_free);
  if (applied_safe && (v == 0.0 || safe(v))) return command;
  WheelSpeeds out = at(0.0);
  if (applied_safe) {
    // Bisection between 0 (turning in place: always safe) and v: a safe speed within 1/2^16 of v.
    double lo = 0.0, hi = std::abs(v);
    for (int k = 0; k < 16; ++k) {
      const double mid = 0.5 * (lo + hi);
      (safe(std::copysign(mid, v)) ? lo : hi) = mid;
    }
    out = at(std::copysign(lo, v));
  }
  // Braking, no wheel speeds up in the direction of travel: otherwise the wheels' acceleration goes
  // into the turn, one wheel gaining what the other loses, and the robot keeps its speed. So the
  // speed falls by at least half the wheels' limit (the brake share's default). Only while braking
  // the way it travels: a command that reverses the travel was capped on its own arc, and the rule
  // would push it on past that cap.
  if (v_applied != 0.0 && (!applied_safe || v * v_applied > 0.0)) {
    const double s = v_applied > 0.0 ? 1.0 : -1.0;
    out.right = s * std::min(s * out.right, s * applied->right);
    out.left = s * std::min(s * out.left, s * applied->left);
    // The rule bounds the speed one way only: braking ends at a stop, and a reversal, unchecked, is
    // left to the next command. Towards the applied speeds, which the rule allows, to v = 0.
    const double v_out = 0.5 * (out.right + out.left);
    if (s * v_out < 0.0) {
      const double k = v_out / (v_out - v_applied);
      out = {out.right + k * (applied->right - out.right), out.left + k * (applied->left - out.left)};
    }
  }
  return out;
}

}  // namespace smbc::control
