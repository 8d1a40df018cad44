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
  MotionController mc({}, robot);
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
  const WheelSpeeds w = saturate_wheels({0.8, 0.6}, {}, robot, 0.02);
  const WheelControls u = controls_from_wheels(w);
  EXPECT_NEAR(u.u2, 0.6, 1e-12);
  EXPECT_NEAR(u.u1, 0.2, 1e-12);
}
