#include "smbc/control/escape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "smbc/core/angle.hpp"

namespace smbc::control {

namespace {

// Bearing (world frame) from the robot to the goal.
double goal_bearing(const Perception& in) {
  const Vec2 g = in.goal - in.pose.position();
  return std::atan2(g.y(), g.x());
}

}  // namespace

FollowHeading follow_heading(const Perception& in, int side, double radius, double look_ahead, double sense_range) {
  // Nothing on the followed side within sense_range: the boundary is lost.
  bool seen = false;
  for (const RangeReading& r : in.ranges)
    if (valid_hit(r) && r.range <= sense_range && side * std::sin(r.bearing) <= 0.0) seen = true;
  if (!seen) return {};
  // The hand rule: from 45 degrees toward the followed side, turning away from it, the first free
  // heading. Not from square to it: a robot so far from the boundary would turn in place, and keep
  // turning, its candidates turning with it.
  constexpr double kStep = std::numbers::pi / 36.0;  // 5 degrees
  constexpr int kSteps = 45;                         // to 180 degrees on the other side
  for (int k = 0; k <= kSteps; ++k) {
    const double heading = core::wrap_angle(in.pose.yaw + side * (-std::numbers::pi / 4.0 + k * kStep));
    if (path_free(in, heading, radius, look_ahead)) return {true, heading};
  }
  return {};
}

bool goal_path_free(const Perception& in, double radius, double clear) {
  const double goal_distance = (in.goal - in.pose.position()).norm();
  return path_free(in, goal_bearing(in), radius, std::min(goal_distance, clear));
}

bool Escape::came_back(const Perception& in) {
  const Vec2 p = in.pose.position();
  if (n_ == 0 || in.t - trail_t_[(head_ + n_ - 1) % kTrail] >= kTrailPeriod) {
    if (n_ < kTrail) {
      ++n_;
    } else {
      head_ = (head_ + 1) % kTrail;
    }
    trail_[(head_ + n_ - 1) % kTrail] = in.pose;
    trail_t_[(head_ + n_ - 1) % kTrail] = in.t;
  }
  // Newest first. Stayed: every pose since has been within the radius (pinned: its heading may
  // chatter either way). Otherwise the robot went away and came back: on a loop if it heads the
  // same way as then, retracing its path if not.
  bool stayed = true;
  for (std::size_t k = n_; k-- > 0;) {
    const std::size_t i = (head_ + k) % kTrail;
    const bool near = (trail_[i].position() - p).norm() <= params_.return_radius;
    stayed = stayed && near;
    if (in.t - trail_t_[i] < params_.stall_time) continue;
    if (stayed || (near && std::abs(core::wrap_angle(trail_[i].yaw - in.pose.yaw)) < std::numbers::pi / 2.0))
      return true;
  }
  return false;
}

BehaviourOutput Escape::step(const Perception& in) {
  const double d = (in.goal - in.pose.position()).norm();
  if (!started_ || d < best_ - params_.progress) {  // step 1
    started_ = true;
    best_ = d;
    t_best_ = in.t;
  }
  if (following_) {
    if (d < d_enter_ - params_.leave_progress && goal_path_free(in, stop_range_, params_.leave_clear)) {  // step 4
      following_ = false;
      best_ = std::min(best_, d);
      t_best_ = in.t;
      return {};
    }
    if (in.t - t_flip_ >= sweep_) {  // step 2
      side_ = -side_;
      t_flip_ = in.t;
      sweep_ *= 2.0;
    }
  } else {
    const bool back = params_.return_radius <= 0.0 || came_back(in);
    if (in.t - t_best_ < params_.stall_time || !back) return {};
    // Step 2, from the nearest hit, whatever its side.
    const RangeReading* nearest = nullptr;
    for (const RangeReading& r : in.ranges)
      if (valid_hit(r) && (!nearest || r.range < nearest->range)) nearest = &r;
    if (!nearest) return {};
    side_ = core::wrap_angle(goal_bearing(in) - (in.pose.yaw + nearest->bearing)) >= 0.0 ? 1 : -1;
    following_ = true;
    d_enter_ = d;
    t_flip_ = in.t;
    sweep_ = params_.sweep_time;
  }
  // Step 3. Pinned within the stop margin (discs on both sides), no path the margin's width is free
  // however it heads: then a path the body's own width (BARN world 282).
  FollowHeading f = follow_heading(in, side_, stop_range_, follow_range_, 2.0 * follow_range_);
  if (!f.found) f = follow_heading(in, side_, body_radius_, follow_range_, 2.0 * follow_range_);
  if (!f.found) {  // the boundary is out of sight (a robot that went away): OA and DTG again
    following_ = false;
    t_best_ = in.t;
    return {};
  }
  return {core::wrap_angle(f.heading - in.pose.yaw), 1.0};
}

}  // namespace smbc::control
