// Obstacle avoidance, OA (paper section III.A, eq. 9, 11-16), and our distance addition.
//   1. F_obs from the ranges (eq. 9); theta_obs = direction of -F_obs, theta = wrap(phi - theta_obs).
//   2. Eq. 11 is lost; from eq. 12: F_r = |F| cos theta, F_phi = |F| sin theta.
//   3. Target theta* = s*pi/2, the obstacle abeam, on the side s = sign(sin theta) it is already
//      on (kept with hysteresis; dead ahead, the side that turns toward the goal).
//      Distance addition (SPEC-control.md, not in the print; off in paper-literal): with
//      p = clamp((d_safe - d_min)/(d_safe - d_stop), 0, 1), theta* = s*(pi/2 + gamma_max*p), and
//      the claim is max(A, p). The print alone makes |F| cancel, so a robot settles at a fixed
//      angle to a long wall and drives into it. With release_behind (ours, opt-in) p falls linearly
//      from |theta| = |theta*| to 0 at |theta| = pi: an obstacle further behind than the target is
//      not in the way.
//   4. References F_r_ref = |F| cos theta*, F_phi_ref = |F| sin theta* (eq. 14), one
//      sliding-mode step per component, b = 1 (eq. 13, 15).
//   5. theta_OA = atan(-u_r/u_phi) (eq. 16); Delta_phi = wrap_half(theta_OA - theta): eq. 16 prints
//      phi - theta_OA, which steers into the obstacle (SPEC-control.md). With zero history and
//      d_r = d_phi the step asks for half of (theta* - theta).
//   6. Claim: A of eq. 22 from the angle between heading and F_obs, faded by the nearest range when
//      d_far is set (ours, not in the print).
#pragma once

#include "smbc/control/arbitration.hpp"
#include "smbc/control/behaviour.hpp"
#include "smbc/control/smc.hpp"

namespace smbc::control {

struct ObstacleAvoidanceParams {
  // Eq. 15's step telescopes to u_k = sigma_k/dt + D*sum_j sigma_j over the whole encounter, so a
  // large D steers by where the obstacles were. 0.5 against 2 (measured 2026-12-22, README): paper
  // sweeps 69/69 clean, 133/138 noisy (67, 123); suites' collisions 0-0.10 (0-0.33).
  double d_r = 0.5;                 // 1/s, D_r^OA of eq. 15
  double d_phi = 0.5;               // 1/s, D_phi^OA of eq. 15
  WeightShape weight = WeightShape::Cosine;  // shape of A between pi/2 and pi (eq. 22)
  double side_hysteresis = 0.26;    // |sin theta| below which the chosen side is kept (about 15 deg)
  bool distance_addition = true;    // false: the paper as printed (errata corrected)
  double d_safe = 0.4;              // m, range (from the robot's centre) where the addition starts
  double stop_margin = 0.05;        // m, d_stop = body radius + stop_margin (rays miss the true
                                    // nearest point between them; 0.02 collided more often)
  double gamma_max = 1.0471975511965976;  // rad, extra turn away at d_stop (pi/3)
  // Not in the paper: the claim A of eq. 22 fades with distance, full up to d_safe and 0 from d_far
  // on, so that a long-range sensor's far hits do not take the robot from DTG with nothing near.
  // 0 = off (A from the angle alone, as printed).
  double d_far = 0.0;  // m
  // Not in the paper: the distance addition's claim p falls as the obstacle lies further behind
  // than theta* (to 0 dead behind), so that a robot already heading away from a wall's end does
  // not keep circling it at full claim. false: p claims whatever the angle.
  bool release_behind = false;
};

// Step 6's fade: 1 up to d_safe, linear to 0 at d_far; 1 everywhere when d_far is 0 (off).
double nearness(double min_range, double d_safe, double d_far);

// d_stop of step 3 (m, from the robot's centre): the body radius plus the stop margin.
inline double stop_distance(const ObstacleAvoidanceParams& p, const RobotConfig& robot) {
  return robot.body_radius + p.stop_margin;
}

// Step 3: how close the closest obstacle is, 0 at d_safe or beyond, 1 at d_stop or closer.
double proximity(double min_range, double d_safe, double d_stop);

class ObstacleAvoidance final : public Behaviour {
 public:
  explicit ObstacleAvoidance(const ObstacleAvoidanceParams& params) : params_(params) {}
  std::string_view name() const override { return "oa"; }
  BehaviourOutput step(const Perception& in) override;
  void reset() override {
    r_ = phi_ = {};
    side_ = 0;
  }
  int side() const { return side_; }

 private:
  ObstacleAvoidanceParams params_;
  BehaviourChannel r_, phi_;
  int side_ = 0;  // s of step 3; 0 = no obstacle in the current encounter
};

}  // namespace smbc::control
