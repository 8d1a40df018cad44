#include "smbc/control/motion_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "smbc/core/angle.hpp"

using namespace smbc::control;
namespace core = smbc::core;

namespace {

struct TrackResult {
  double max_wheel = 0.0;
  double max_step = 0.0;
  double final_heading_error = 0.0;
  double final_lateral = 0.0;
};

// Closed loop on the ideal plant; phi_ref(t) and v_ref given; returns limits seen and errors.
template <class Ref>
TrackResult track(Ref phi_ref_of_t, double v_ref, double T, Pose2 q0 = {}) {
  const RobotConfig robot;
  MotionController mc({}, robot, robot.max_wheel_speed);
  const double dt = 0.02;
  Pose2 q = q0;
  TrackResult run;
  WheelSpeeds last;
  for (double t = 0.0; t < T; t += dt) {
    const double phi_ref = phi_ref_of_t(t);
    const WheelSpeeds w = mc.step(q, v_ref, phi_ref, dt);
    run.max_wheel = std::max({run.max_wheel, std::abs(w.right), std::abs(w.left)});
    run.max_step = std::max({run.max_step, std::abs(w.right - last.right), std::abs(w.left - last.left)});
    last = w;
    q = integrate_pose(q, body_velocity(w, robot.axle_length), dt);
    run.final_heading_error = core::wrap_angle(phi_ref - q.yaw);
    const Vec2 e = mc.reference_point() - q.position();
    run.final_lateral = -e.x() * std::sin(q.yaw) + e.y() * std::cos(q.yaw);
  }
  return run;
}

}  // namespace

TEST(MotionController, StraightReference) {
  const TrackResult r = track([](double) { return 0.0; }, 0.25, 5.0, {0, 0.0, 0.4});
  EXPECT_NEAR(r.final_heading_error, 0.0, 0.01);
  EXPECT_NEAR(r.final_lateral, 0.0, 0.01);
}

TEST(MotionController, StepHeadingReference) {
  const TrackResult r = track([](double t) { return t < 1.0 ? 0.0 : 2.0; }, 0.2, 6.0);
  EXPECT_NEAR(r.final_heading_error, 0.0, 0.01);
  EXPECT_NEAR(r.final_lateral, 0.0, 0.01);
}

TEST(MotionController, CircularReference) {
  // phi_ref grows at 0.5 rad/s: a circle of radius 0.2/0.5 = 0.4 m; the heading error settles.
  const TrackResult r = track([](double t) { return core::wrap_angle(0.5 * t); }, 0.2, 10.0);
  EXPECT_NEAR(r.final_heading_error, 0.0, 0.05);
  EXPECT_NEAR(r.final_lateral, 0.0, 0.02);
}

TEST(MotionController, NeverExceedsWheelLimits) {
  const RobotConfig robot;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI), v(0.0, 0.5);
  const TrackResult r = track([&](double) { return ang(rng); }, 0.3, 20.0);
  EXPECT_LE(r.max_wheel, robot.max_wheel_speed + 1e-12);
  EXPECT_LE(r.max_step, robot.max_wheel_accel * 0.02 + 1e-12);
}

TEST(MotionController, SaturationKeepsTurningFirst) {
  RobotConfig robot;
  robot.max_wheel_accel = 1e9;
  // Asked for u1 = 0.8, u2 = 0.6 with |v| <= 0.4: u2 stays 0.6, u1 gets the room left, 0.2.
  const WheelSpeeds w = saturate_wheels({0.8, 0.6}, {}, robot, 0.02, robot.max_wheel_speed);
  const WheelControls u = controls_from_wheels(w);
  EXPECT_NEAR(u.u2, 0.6, 1e-12);
  EXPECT_NEAR(u.u1, 0.2, 1e-12);
}

TEST(MotionController, SaturationLimitsTheBodySpeed) {
  RobotConfig robot;
  robot.max_wheel_speed = 1.0;
  robot.max_wheel_accel = 1e9;
  // u1 = 2 asks for 1 m/s; the limit 0.3 m/s leaves u1 = 0.6, the turn untouched.
  const WheelControls u = controls_from_wheels(saturate_wheels({2.0, 0.2}, {}, robot, 0.02, 0.3));
  EXPECT_NEAR(u.u1, 0.6, 1e-12);
  EXPECT_NEAR(u.u2, 0.2, 1e-12);
  const WheelControls back = controls_from_wheels(saturate_wheels({-2.0, 0.0}, {}, robot, 0.02, 0.3));
  EXPECT_NEAR(back.u1, -0.6, 1e-12);  // backwards too
}

// Issue 10: a Jackal-sized robot (wheels up to 1 m/s) at v_max 0.5 reached 0.67-0.90 m/s, because the
// distance loop adds the reference point's lag to v_ref. Over random states and references the body's
// speed stays within v_max, and the wheels within their limits.
TEST(MotionController, BodySpeedNeverExceedsTheLimitOverRandomStates) {
  RobotConfig robot;
  robot.axle_length = 0.43;
  robot.max_wheel_speed = 1.0;
  const double v_max = 0.5, dt = 0.02;
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI), unit(0.0, 1.0), pos(-2.0, 2.0);
  double fastest = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    MotionController mc({}, robot, v_max);
    Pose2 q{pos(rng), pos(rng), ang(rng)};
    WheelSpeeds last;
    double phi_ref = ang(rng), v_ref = v_max;
    for (int k = 0; k < 300; ++k) {
      // A new reference now and then: a turn, a new speed (most often the cruise speed).
      if (unit(rng) < 0.03) phi_ref = ang(rng);
      if (unit(rng) < 0.03) v_ref = unit(rng) < 0.5 ? v_max : v_max * unit(rng);
      const WheelSpeeds w = mc.step(q, v_ref, phi_ref, dt);
      const BodyVelocity v = body_velocity(w, robot.axle_length);
      fastest = std::max(fastest, std::abs(v.v));
      ASSERT_LE(std::abs(v.v), v_max + 1e-12) << "trial " << trial << ", tick " << k;
      ASSERT_LE(std::max(std::abs(w.right), std::abs(w.left)), robot.max_wheel_speed + 1e-12);
      ASSERT_LE(std::max(std::abs(w.right - last.right), std::abs(w.left - last.left)),
                robot.max_wheel_accel * dt + 1e-12);
      last = w;
      q = integrate_pose(q, v, dt);
    }
  }
  EXPECT_GT(fastest, 0.9 * v_max);  // the limit is reached, not avoided by never driving
}
