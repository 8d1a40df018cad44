#include "smbc/control/drive_to_goal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "smbc/core/angle.hpp"

using namespace smbc::control;
namespace core = smbc::core;

namespace {
Perception at(double x, double y, double yaw, Vec2 goal) {
  Perception p;
  p.dt = 0.02;
  p.pose = {x, y, yaw};
  p.goal = goal;
  return p;
}
}  // namespace

// SPEC-control.md: on the first step (zero history) with D_r = D_phi, theta_DTG = theta'/2,
// so Delta_phi = -theta'/2: the step asks for half of the remaining heading error.
TEST(DriveToGoal, FirstStepHalvesTheHeadingError) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0), yaw(-M_PI, M_PI), D(0.0, 10.0);
  for (int i = 0; i < 500; ++i) {
    const double d = D(rng);
    DriveToGoal dtg({1.0, d, d});
    const Perception p = at(u(rng), u(rng), yaw(rng), {u(rng), u(rng)});
    const GoalErrors g = goal_errors(p.pose, p.goal, 1.0);
    if (std::abs(std::abs(g.theta) - M_PI) < 1e-3) continue;  // goal exactly behind: half is +-pi/2, one angle
    const BehaviourOutput out = dtg.step(p);
    EXPECT_NEAR(out.dphi, -g.theta / 2.0, 1e-9);
    EXPECT_DOUBLE_EQ(out.claim, 1.0);
  }
}

TEST(DriveToGoal, FacingTheGoalAsksForNoChange) {
  DriveToGoal dtg({});
  const BehaviourOutput out = dtg.step(at(0, 0, std::atan2(1.0, 2.0), {2.0, 1.0}));
  EXPECT_NEAR(out.dphi, 0.0, 1e-12);
}

TEST(DriveToGoal, Eq17ErrorsVanishOnlyWhenAligned) {
  // Goal at (0, 2) from the origin: |F| = 1 * 2^2 = 4, theta_atr = pi/2. Heading 0: theta' = -pi/2,
  // e_r = 4 - 4 cos(-pi/2) = 4, e_phi = -4 sin(-pi/2) = 4.
  const GoalErrors g = goal_errors({0, 0, 0}, {0, 2}, 1.0);
  EXPECT_NEAR(g.theta, -M_PI / 2, 1e-12);
  EXPECT_NEAR(g.e_r, 4.0, 1e-12);
  EXPECT_NEAR(g.e_phi, 4.0, 1e-12);
}

TEST(DriveToGoal, RepeatedStepsTurnTowardTheGoal) {
  // Applying Delta_phi each step (a perfect heading controller). With D = 0 eq. 20 is proportional
  // and every step halves the error (2.82 rad * 2^-40 ~ 3e-12; the telescoping sum of eq. 20
  // leaves rounding of order 1e-8).
  const double bearing = std::atan2(-1.0, 3.0);
  {
    DriveToGoal dtg({1.0, 0.0, 0.0});
    Perception p = at(0, 0, 2.5, {3.0, -1.0});
    for (int k = 0; k < 40; ++k) p.pose.yaw = core::wrap_angle(p.pose.yaw + dtg.step(p).dphi);
    EXPECT_NEAR(core::wrap_angle(p.pose.yaw - bearing), 0.0, 1e-6);
  }
  // With D > 0 the sum that eq. 20 accumulates keeps the old errors: the heading still closes in,
  // monotonically, but lags (SPEC-control.md: "the integral makes the heading lag").
  DriveToGoal dtg({1.0, 2.0, 2.0});
  Perception p = at(0, 0, 2.5, {3.0, -1.0});
  double last = std::abs(core::wrap_angle(p.pose.yaw - bearing));
  for (int k = 0; k < 200; ++k) {
    p.pose.yaw = core::wrap_angle(p.pose.yaw + dtg.step(p).dphi);
    const double err = std::abs(core::wrap_angle(p.pose.yaw - bearing));
    EXPECT_LE(err, last + 1e-12);
    last = err;
  }
  EXPECT_LT(last, 0.1 * 2.82);
}
