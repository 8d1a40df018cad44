#include "smbc/control/drive_to_goal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "smbc/control/controller.hpp"
#include "smbc/control/plant.hpp"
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

// With D = 0 eq. 20 telescopes to u_k dt_k = sigma_k, so every step, not only the first, asks for half
// of the heading error, whatever the periods were (a live camera's frames come 18-45 ms apart).
// With smc_step's unscaled history the same walk asks for anything from the wrong way to 4x the
// error (measured 2026-12-22).
TEST(DriveToGoal, EveryStepHalvesTheHeadingErrorUnderAJitteryPeriod) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0), yaw(-M_PI, M_PI), period(0.018, 0.045);
  DriveToGoal dtg({});
  const Vec2 goal(0.5, -0.25);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    Perception p = at(u(rng), u(rng), yaw(rng), goal);
    p.dt = period(rng);
    const GoalErrors g = goal_errors(p.pose, p.goal, 1.0);
    const BehaviourOutput out = dtg.step(p);
    if (std::abs(std::abs(g.theta) - M_PI) < 1e-3) continue;
    EXPECT_NEAR(out.dphi, -g.theta / 2.0, 1e-6) << "step " << i;
    ++checked;
  }
  EXPECT_GT(checked, 1900);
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

// The goal exactly behind (at yaw + pi). Goal (-2, 0) from the origin heading 0: F_atr = 1 * 2 * (-2, 0)
// = (-4, 0), theta_atr = pi, theta' = wrap(0 - pi) = pi (wrap_angle's range is (-pi, pi]).
// G_r = 4 cos(pi) = -4, G_phi = 4 sin(pi) = 4.9e-16 (sin of the double nearest pi), so
// e_r = 4 - (-4) = 8 and e_phi = -4.9e-16. First step, zero history: u = (1 + dt D) e / dt for both,
// theta_DTG = atan(-u_r/u_phi) = atan(8 / 4.9e-16) = atan(1.6e16) = pi/2 (to the last bit), and
// Delta_phi = wrap_half(pi/2 - pi) = wrap_half(-pi/2) = +pi/2: the "half of the heading error"
// of SPEC-control.md, -theta'/2 = -pi/2, which is +pi/2 in wrap_half's (-pi/2, pi/2]. Finite, no NaN.
TEST(DriveToGoal, GoalExactlyBehindAsksForAQuarterTurn) {
  for (double D : {0.0, 2.0}) {
    DriveToGoal dtg({1.0, D, D});
    const Perception p = at(0, 0, 0.0, {-2.0, 0.0});
    const GoalErrors g = goal_errors(p.pose, p.goal, 1.0);
    EXPECT_EQ(g.theta, M_PI);
    EXPECT_DOUBLE_EQ(g.e_r, 8.0);
    EXPECT_NEAR(g.e_phi, 0.0, 1e-15);
    const BehaviourOutput out = dtg.step(p);
    EXPECT_EQ(out.dphi, std::numbers::pi / 2.0) << "D=" << D;
  }
  // Any heading and position: theta' rounds to pi or to -pi + 4e-16, and Delta_phi to within a few
  // ulps of pi/2 in magnitude, never beyond it (wrap_half), never NaN.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0), yaw(-M_PI, M_PI), dist(0.1, 4.0);
  for (int i = 0; i < 500; ++i) {
    DriveToGoal dtg({1.0, 0.0, 0.0});
    const double h = yaw(rng), d = dist(rng);
    Perception p = at(u(rng), u(rng), h, {0.0, 0.0});
    p.goal = p.pose.position() + d * Vec2(std::cos(h + M_PI), std::sin(h + M_PI));
    const double dphi = dtg.step(p).dphi;
    ASSERT_TRUE(std::isfinite(dphi));
    EXPECT_LE(std::abs(dphi), M_PI / 2.0);
    EXPECT_NEAR(std::abs(dphi), M_PI / 2.0, 1e-9) << "i=" << i;
  }
}

TEST(DriveToGoal, GoalExactlyBehindTurnsAroundAndArrives) {
  // The whole controller (no obstacles: A = 0, B = 1) on the ideal plant (plant.hpp). First tick:
  // phi_ref = 0 + B^2 * pi/2 = pi/2 (eq. 23), a left turn. Measured: heading about pi - 0.3 after
  // 1 s, y at most 0.1 m, arrival after about 7 s, heading about -pi + 0.08.
  const RobotConfig robot;
  Controller c({}, robot);
  const Vec2 goal{-2.0, 0.0};
  Pose2 q{0.0, 0.0, 0.0};
  bool reached = false;
  double max_abs_y = 0.0, t = 0.0, yaw_at_1s = 0.0;
  for (int k = 0; k < 1000 && !reached; ++k) {
    t = k * 0.02;
    const ControlOutput out = c.step({t, 0.02, q, true, goal, {}});
    ASSERT_TRUE(std::isfinite(out.trace.phi_ref) && std::isfinite(out.wheels.right) && std::isfinite(out.wheels.left))
        << "t=" << t;
    if (k == 0) {
      EXPECT_EQ(out.trace.dphi_dtg, std::numbers::pi / 2.0);
      EXPECT_EQ(out.trace.b, 1.0);
      EXPECT_EQ(out.trace.phi_ref, std::numbers::pi / 2.0);
    }
    reached = out.trace.goal_reached;
    q = integrate_pose(q, body_velocity(out.wheels, robot.axle_length), 0.02);
    if (k == 49) yaw_at_1s = q.yaw;
    max_abs_y = std::max(max_abs_y, std::abs(q.y));
  }
  ASSERT_TRUE(reached);
  EXPECT_LT(t, 10.0);                                        // 2 m at 0.3 m/s is 6.7 s, plus the turn
  EXPECT_GT(yaw_at_1s, 2.0);                                 // turned counter-clockwise, most of the way round
  EXPECT_LT(max_abs_y, 0.2);                                 // turned on the spot, not a wide loop
  EXPECT_LT(std::abs(core::wrap_angle(q.yaw - M_PI)), 0.3);  // facing -x, the goal's way
}
