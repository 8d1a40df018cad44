// What a behaviour sees in one tick, and the two forces of the paper built from it.
//   Eq. 9:  F_obs = -k_rep * sum_i r_hat_i / d_i^2 over the rays that hit (r_hat_i: robot to hit).
//   Eq. 10: F_atr = k_att * d^2 * r_hat (robot to goal).
// The paper names both gains A and B, which clash with the arbitration weights; here they
// are k_rep and k_att.
#pragma once

#include <limits>
#include <optional>
#include <span>

#include "smbc/control/types.hpp"

namespace smbc::control {

struct ObstacleForce {
  Vec2 force = Vec2::Zero();  // N (arbitrary force units), world frame
  double min_range = 0.0;     // m, shortest range that hit; +inf when nothing hit
  int hits = 0;               // hits summed (weight above 0)
};

// Which hits eq. 9 sums.
struct ObstacleFilter {
  // m; hits further are left out (see ControllerParams::goal_mask).
  double ignore_beyond = std::numeric_limits<double>::infinity();
  double min_distance = 1e-3;  // m; shorter ranges count as this, so a touching ray stays finite
  // m; finite: only the nearest obstacle counts, the rays next to the nearest hit (in the layout's
  // order, round the seam only if scan_is_ring) whose hit points lie closer together than this
  // (ours, not in the print), plus any hit within keep_within.
  double cluster_gap = std::numeric_limits<double>::infinity();
  double keep_within = 0.0;  // m
  // m; 0: the cuts above are hard. Positive: each is a linear fade over this width instead: another
  // obstacle's hits weigh 1 - x/fade (clamped to [0, 1]), x being how much further its nearest hit
  // is than the nearest obstacle's; hit points a little more than cluster_gap apart still link, as
  // weakly; a hit within keep_within + fade weighs at least 1 - (d - keep_within)/fade. So F_obs is
  // continuous in the ranges, where the nearest obstacle changes (a door's two posts) and where
  // the rays' spacing on a wall is about the gap.
  double fade = 0.0;
};

// Whether the scan's last ray and its first are neighbours, one ray spacing apart (a full ring), so
// that hits either side of the seam may belong to one obstacle. A partial fan's two ends face its
// blind sector: what lies between them was never seen. Fewer than three rays: never.
bool scan_is_ring(std::span<const RangeReading> ranges);

// Eq. 9: F_obs = -k_rep * sum_i w_i r_hat_i / d_i^2, w_i the filter's weight of hit i (1 without one).
// With a finite cluster_gap it needs 2 * ranges.size() doubles of scratch; given less, it allocates.
ObstacleForce obstacle_force(std::span<const RangeReading> ranges, double heading, double k_rep,
                             const ObstacleFilter& filter = {}, std::span<double> scratch = {});

// Eq. 10.
Vec2 attractive_force(const Vec2& position, const Vec2& goal, double k_att);

// A moving obstacle, or another robot, as the time-to-collision layer sees it (world frame).
struct MovingDisc {
  Vec2 position = Vec2::Zero();  // m
  Vec2 velocity = Vec2::Zero();  // m/s
  double radius = 0.0;           // m, of a disc that contains it
};

struct Perception {
  double t = 0.0;   // s, time of the observation
  double dt = 0.0;  // s, control period
  Pose2 pose;
  Vec2 goal = Vec2::Zero();
  RobotConfig robot;
  ObstacleForce obstacles;
  std::span<const RangeReading> ranges;  // the scan eq. 9 was built from, for layers that need the rays
  Vec2 velocity = Vec2::Zero();          // m/s, world frame, of the wheel speeds run over the last period
  std::span<const MovingDisc> movers;    // moving obstacles and other robots with their velocities
  std::optional<Vec2> waypoint = std::nullopt;  // the route's (route.hpp), when it has one

  // Where drive-to-goal, the time-to-collision layer and OA's dead-ahead side steer: the route's
  // waypoint, else the goal.
  Vec2 aim() const { return waypoint.value_or(goal); }
};

// A disc of radius `radius` driven straight along `direction` (world frame, rad) meets no hit of the
// scan within `length`, nor a corner that could stand unseen between two neighbouring hits of a
// sparse scan (rays more than 5 degrees apart): where the faces' lines through a further hit on
// each side meet in front of the two, or, with a face seen by one ray only, anywhere on the half
// circle on the two facing the robot (a right angle's apex, Thales). The scan query of the layers
// that pick a heading (escape.hpp, time_to_collision.hpp).
bool path_free(const Perception& in, double direction, double radius, double length);

}  // namespace smbc::control
