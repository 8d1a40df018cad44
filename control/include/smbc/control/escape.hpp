// Not in the paper (smc only, on by default): a local-minimum and loop escape by boundary following, after the
// Bug family of planners. OA over DTG (eq. 22-23) has equilibria: a robot pinned beside a disc
// with its heading chattering, or circling a room's corner because each time OA turns it off a
// wall DTG turns it back. Both show as time without progress toward the goal.
//   1. Progress: the best goal distance so far. Once it has not improved by `progress` for
//      `stall_time`, with an obstacle in sight, the layer starts to follow the boundary. With a
//      positive `return_radius`, only if the robot is also back within that radius of where it was
//      stall_time or more ago (a trail of poses every 0.5 s over the last 64 s): pinned (within it
//      ever since), or on a loop (away and back, heading within 90 degrees of the way it headed
//      then). A robot on a long detour that turns away from the goal (a spiral's corridor) makes no
//      progress either, but does not come back; one that retraces a dead-end corridor comes back
//      the other way.
//   2. Side: first the side that turns toward the goal (OA's dead-ahead rule). A wall's door may
//      lie either way, so the side flips after sweep_time, then after twice as long, and so on: a
//      doubling search, which finds an opening at distance x along the boundary having driven at
//      most about 9x.
//   3. Following, by the hand rule over the scan: of the headings from 45 degrees toward the
//      followed side round to behind, turning away from that side in 5 degree steps, the first
//      whose straight, body-wide (d_stop) path is free for follow_range (d_safe); if none, one the
//      body's own width (pinned between hits within the stop margin). Along a wall that converges
//      on it and then runs parallel; at a wall's end it turns round the end; in clutter it takes
//      the gap nearest the followed side. With no hit on that side within twice follow_range (the
//      boundary was a robot that went away) or no free heading at all, the escape ends.
//   4. Leaving: closer to the goal by `leave_progress` than where the escape began and a straight,
//      body-wide path toward the goal free for min(goal distance, leave_clear).
// The layer sits above OA: it claims 1 while it follows, so OA and DTG get nothing. Below OA it
// never got a share where robots get pinned, within d_stop, where OA's claim is 1 (BARN world 78).
// The speed governor (speed_governor.hpp) still caps the forward speed by the free distance.
#pragma once

#include <array>
#include <cstddef>

#include "smbc/control/behaviour.hpp"

namespace smbc::control {

struct EscapeParams {
  bool enabled = true;
  double stall_time = 15.0;   // s without progress before an escape
  double progress = 0.2;      // m, what counts as progress toward the goal (step 1)
  double sweep_time = 8.0;    // s, the first sweep along the boundary before the side flips (step 2)
  double leave_clear = 1.0;   // m, step 4's free path toward the goal
  // m, step 4's progress; 0: leave wherever closer than where the escape began (the default since
  // 2026-12-24: no suite episode lost on seeds 1-5 against 0.2, README).
  double leave_progress = 0.0;
  // m, step 1's test of having come back; 0: off (no progress alone). With it, stall_time must be
  // shorter than the trail (Escape::kTrailSpan).
  double return_radius = 0.25;
};

// Step 3 as a free function: the heading (world frame, rad) that follows the boundary on side
// `side` (+1: the boundary on the robot's right, -1: on its left) for a disc of `radius` looking
// `look_ahead` along each heading; not found when nothing on that side is within `sense_range`
// or no heading is free.
struct FollowHeading {
  bool found = false;
  double heading = 0.0;
};
FollowHeading follow_heading(const Perception& in, int side, double radius, double look_ahead, double sense_range);

// Step 4's path test: path_free toward the goal for min(goal distance, clear).
bool goal_path_free(const Perception& in, double radius, double clear);

class Escape final : public Behaviour {
 public:
  // follow_range (m): step 3's look-ahead, OA's d_safe; stop_range (m): the radius of its body-wide
  // paths, OA's d_stop (body radius plus stop margin); body_radius (m): their radius where no path
  // that wide is free (step 3).
  Escape(const EscapeParams& params, double follow_range, double stop_range, double body_radius)
      : params_(params), follow_range_(follow_range), stop_range_(stop_range), body_radius_(body_radius) {}
  std::string_view name() const override { return "escape"; }
  BehaviourOutput step(const Perception& in) override;
  void reset() override { *this = Escape(params_, follow_range_, stop_range_, body_radius_); }
  int side() const { return following_ ? side_ : 0; }  // 0: not following

  // Step 1's trail: a pose every kTrailPeriod, kTrail of them.
  static constexpr std::size_t kTrail = 128;
  static constexpr double kTrailPeriod = 0.5;                // s
  static constexpr double kTrailSpan = kTrail * kTrailPeriod;  // s

 private:
  EscapeParams params_;
  double follow_range_, stop_range_, body_radius_;
  bool started_ = false;
  double best_ = 0.0, t_best_ = 0.0;  // step 1
  bool following_ = false;
  int side_ = 0;
  double d_enter_ = 0.0;              // goal distance where the escape began (step 4)
  double t_flip_ = 0.0, sweep_ = 0.0; // when the current sweep began, and its length (step 2)
  // Step 1's trail as a ring of poses and their times, the newest at trail_[(head_ + n_ - 1) % kTrail].
  std::array<Pose2, kTrail> trail_{};
  std::array<double, kTrail> trail_t_{};
  std::size_t head_ = 0, n_ = 0;
  // Step 1: records the pose on the trail every kTrailPeriod; true when the robot has come back
  // (pinned or on a loop) to a pose of the trail at least stall_time old.
  bool came_back(const Perception& in);
};

}  // namespace smbc::control
