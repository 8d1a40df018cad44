// Not in the paper (smc only, on by default): time-to-collision avoidance of moving obstacles, after the
// velocity-obstacle family (Fiorini and Shiller 1998). OA reads only ranges, so it steers away
// from where a moving disc is, often along the disc's own path, and is caught from behind. This
// layer uses the movers' velocities (Perception::movers: the simulator's moving obstacles and other
// robots; the camera pipeline's other tracked robots).
//   1. Time to collision of two discs, relative position p and velocity v, radii summing to R:
//      the least t >= 0 with |p + v t| <= R; +inf when never. When they already overlap: 0 while
//      they close, +inf while they part, so that a robot within the margin can still back out.
//      Here R is the mover's radius plus d_stop plus `margin`: the prediction is straight, and
//      neither the robot nor the mover keeps its velocity.
//   2. Risk: the least of two times to collision with every mover, one for the robot's present
//      velocity and one for driving toward the goal at cruise speed (what DTG would do). The claim
//      is 1 up to horizon / 2 and falls linearly to 0 at the horizon.
//   3. Heading: of 72 headings 5 degrees apart, each driven at cruise speed, only those whose
//      straight, body-wide path is free on the scan for `look_ahead` (the static obstacles) count.
//      One with no collision within the horizon costs its angle from the goal direction, plus
//      step 4's bias, plus `hysteresis` when it lies on the other side of the goal direction than
//      last tick's choice; one that collides costs more than any safe one, the sooner the more.
//      The cheapest wins; with none free, the layer leaves the robot to OA.
//   4. Passing rule: a heading anticlockwise of the goal direction costs pass_bias more, so two robots
//      that meet head-on both turn to their right and pass each other left side to left side, as
//      traffic that keeps right, instead of dodging to the same side again and again.
// Above OA and the escape: it claims only when a mover is due within the horizon.
#pragma once

#include <limits>

#include "smbc/control/behaviour.hpp"

namespace smbc::control {

struct TimeToCollisionParams {
  bool enabled = true;
  double horizon = 4.0;      // s, collisions further in the future are ignored (3-6 s measured alike, README)
  double pass_bias = 0.17;   // rad (9.74 degrees), step 4's cost of a heading left of the goal
  double hysteresis = 0.35;  // rad (20.05 degrees), step 3's cost of changing side
  double margin = 0.0;       // m, clearance kept from a mover beyond the stop distance (d_stop; README)
};

// Step 1. `radius` is the sum of the two radii (m).
double time_to_collision(const Vec2& relative_position, const Vec2& relative_velocity, double radius);

// Step 1 against every mover of `in`, for the robot moving at `velocity` (world frame, m/s);
// `radius` is the robot's own (m). +inf with no mover.
double min_time_to_collision(const Perception& in, const Vec2& velocity, double radius);

class TimeToCollision final : public Behaviour {
 public:
  // cruise (m/s): the speed headings are tried at, velocity.v_max; look_ahead (m): the static
  // clearance a heading needs on the scan, OA's d_safe; stop_range (m): body radius plus stop
  // margin, the radius of collision and of the scan paths.
  TimeToCollision(const TimeToCollisionParams& params, double cruise, double look_ahead, double stop_range)
      : params_(params), cruise_(cruise), look_ahead_(look_ahead), stop_range_(stop_range),
        reach_(stop_range + params.margin) {}
  std::string_view name() const override { return "ttc"; }
  BehaviourOutput step(const Perception& in) override;
  void reset() override { side_ = 0; }

 private:
  TimeToCollisionParams params_;
  double cruise_, look_ahead_, stop_range_;
  double reach_;  // m, the robot's radius in step 1
  int side_ = 0;  // side of the goal direction chosen last tick: -1 right, +1 left, 0 none
};

}  // namespace smbc::control
