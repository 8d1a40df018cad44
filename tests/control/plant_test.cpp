#include "smbc/control/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "smbc/core/angle.hpp"

using namespace smbc::control;
namespace core = smbc::core;

TEST(Plant, Eq8InvertsEq5) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const WheelSpeeds w{u(rng), u(rng)};
    const WheelSpeeds back = wheels_from_controls(controls_from_wheels(w));
    EXPECT_NEAR(back.right, w.right, 1e-12);
    EXPECT_NEAR(back.left, w.left, 1e-12);
  }
}

TEST(Plant, PrintedEq8WouldReverseTheLeftWheel) {
  // Driving straight at 0.2 m/s: u1 = 0.4, u2 = 0. The print's v_L = (u2 - u1)/2 = -0.2 would spin in place.
  const WheelSpeeds w = wheels_from_controls({0.4, 0.0});
  EXPECT_DOUBLE_EQ(w.right, 0.2);
  EXPECT_DOUBLE_EQ(w.left, 0.2);
}

TEST(Plant, Eq1BodyVelocity) {
  // v = (0.3 + 0.1)/2 = 0.2, omega = (0.3 - 0.1)/0.2 = 1.0
  const BodyVelocity b = body_velocity({0.3, 0.1}, 0.2);
  EXPECT_DOUBLE_EQ(b.v, 0.2);
  EXPECT_DOUBLE_EQ(b.omega, 1.0);
}

TEST(Plant, ExactArcIntegrationClosesACircle) {
  // omega = 1 rad/s, v = 0.5 m/s: a circle of radius 0.5 m, closed after 2 pi seconds.
  Pose2 q{1.0, 2.0, 0.3};
  const int n = 100;
  for (int i = 0; i < n; ++i) q = integrate_pose(q, {0.5, 1.0}, 2.0 * M_PI / n);
  EXPECT_NEAR(q.x, 1.0, 1e-9);
  EXPECT_NEAR(q.y, 2.0, 1e-9);
  EXPECT_NEAR(core::wrap_angle(q.yaw - 0.3), 0.0, 1e-9);
}

TEST(Plant, CounterClockwiseTurnIsPositiveYaw) {
  // Right wheel faster: turn left (counter-clockwise), y grows when heading +x.
  const Pose2 q = integrate_pose({0, 0, 0}, body_velocity({0.3, 0.1}, 0.2), 0.1);
  EXPECT_GT(q.yaw, 0.0);
  EXPECT_GT(q.y, 0.0);
}

TEST(Angle, WrapRanges) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = u(rng);
    const double w = core::wrap_angle(a), h = core::wrap_half(a);
    EXPECT_GT(w, -M_PI);
    EXPECT_LE(w, M_PI);
    EXPECT_GT(h, -M_PI / 2);
    EXPECT_LE(h, M_PI / 2);
    EXPECT_NEAR(std::remainder(w - a, 2 * M_PI), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(h - a, M_PI), 0.0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(core::wrap_angle(-M_PI), M_PI);
  EXPECT_DOUBLE_EQ(core::wrap_half(-M_PI / 2), M_PI / 2);
}
