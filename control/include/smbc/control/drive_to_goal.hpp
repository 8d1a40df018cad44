// Drive toward goal, DTG (paper section III.B, eq. 10, 17-21).
//   1. F_atr = k_att d^2 r_hat (eq. 10); theta' = wrap(phi - theta_atr) (eq. 17).
//   2. G_r = |F| cos theta', G_phi = |F| sin theta'; references |F| and 0 (eq. 17-19).
//   3. One sliding-mode step per component, b = 1 (eq. 20).
//   4. theta_DTG = atan(-u_r/u_phi) (eq. 21), the commanded value of theta'.
//   5. Delta_phi = wrap_half(theta_DTG - theta'). Eq. 21 prints phi - theta_DTG, which mixes
//      an absolute heading with a relative angle (SPEC-control.md); with zero history and
//      d_r = d_phi this asks for exactly half of the heading error.
#pragma once

#include "smbc/control/behaviour.hpp"
#include "smbc/control/smc.hpp"

namespace smbc::control {

struct DriveToGoalParams {
  double k_att = 1.0;  // force units per m^2, gain of eq. 10 (B in the paper)
  // 1/s, D_r^DTG and D_phi^DTG of eq. 20. Default 0: with D > 0 the sum that eq. 20 accumulates
  // keeps old errors, the heading lags, and the robot orbits its goal (measured: bench/README.md).
  double d_r = 0.0;
  double d_phi = 0.0;
};

// Steps 1-2 and 4-5 as free functions, for tests.
struct GoalErrors {
  double theta = 0.0;  // theta' of eq. 17
  double e_r = 0.0;    // eq. 19
  double e_phi = 0.0;
};
GoalErrors goal_errors(const Pose2& pose, const Vec2& goal, double k_att);

class DriveToGoal final : public Behaviour {
 public:
  explicit DriveToGoal(const DriveToGoalParams& params) : params_(params) {}
  std::string_view name() const override { return "dtg"; }
  BehaviourOutput step(const Perception& in) override;
  void reset() override { r_ = phi_ = {}; }

 private:
  DriveToGoalParams params_;
  BehaviourChannel r_, phi_;
};

}  // namespace smbc::control
