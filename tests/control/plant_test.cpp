#include "smbc/control/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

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

TEST(Plant, ArcJacobianStraightPieceByHand) {
  // yaw 0, v 0.2 m/s, omega 0, dt 0.1 s: the robot moves dx = 0.02 m along x.
  const ArcJacobians j = arc_jacobians({1.0, 2.0, 0.0}, {0.2, 0.0}, 0.1);
  EXPECT_NEAR(j.state(0, 2), 0.0, 1e-15);     // dx'/dyaw = -dy = 0
  EXPECT_NEAR(j.state(1, 2), 0.02, 1e-15);    // dy'/dyaw = dx = 0.02
  EXPECT_NEAR(j.velocity(0, 0), 0.1, 1e-15);  // dx'/dv = dt
  // dy'/domega = v dt^2 c1'(0) = 0.2 * 0.01 * 0.5 = 0.001: the lateral drift of a slight turn.
  EXPECT_NEAR(j.velocity(1, 1), 0.001, 1e-15);
  EXPECT_NEAR(j.velocity(2, 1), 0.1, 1e-15);  // dyaw'/domega = dt
}

TEST(Plant, ArcJacobianMatchesFiniteDifferencesOfTheArc) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), yaw(-std::numbers::pi, std::numbers::pi), speed(-0.5, 0.5),
      omega(-3.0, 3.0), duration(0.001, 0.2);
  // omega dt on both sides of the series' switch at 1e-3, down to a straight run.
  const std::vector<double> turns{0.0, 1e-12, -1e-10, -1e-7, 1e-5, 0.999e-3, -1.001e-3, 0.05};
  for (int i = 0; i < 400; ++i) {
    const Pose2 q{pos(rng), pos(rng), yaw(rng)};
    const double dt = duration(rng);
    const double w = i % 2 == 0 ? omega(rng) : turns[(i / 2) % turns.size()] / dt;
    const BodyVelocity vel{speed(rng), w};
    const ArcJacobians j = arc_jacobians(q, vel, dt);
    // The central difference of the arc along a direction of (x, y, yaw, v, omega), the yaw
    // difference wrapped.
    using Direction = Eigen::Matrix<double, 5, 1>;
    auto central = [&](const Direction& dir, double step) -> Eigen::Vector3d {
      auto arc = [&](double s) {
        const Direction u = s * dir;
        return integrate_pose({q.x + u(0), q.y + u(1), q.yaw + u(2)}, {vel.v + u(3), vel.omega + u(4)}, dt);
      };
      const Pose2 a = arc(step), b = arc(-step);
      return Eigen::Vector3d(a.x - b.x, a.y - b.y, core::wrap_angle(a.yaw - b.yaw)) / (2.0 * step);
    };
    // integrate_pose's (v/omega)(sin(yaw + d) - sin(yaw)) rounds to about eps v dt / |d| (1e-10 m at
    // d = 1e-7; its series takes over only below 1e-9), which a difference divides by 2h: yaw's step
    // is 1e-5 (v dt h^2 / 6 = 2e-12 of truncation), and 1e-3 where |d| is small but not below 1e-9,
    // whose truncation, 2e-8, sets a wider tolerance. Omega's step is 1e-3 for the same reason.
    const bool coarse = std::abs(w * dt) > 1e-9 && std::abs(w * dt) < 1e-4;
    const double h = 1e-6, h_yaw = coarse ? 1e-3 : 1e-5, h_omega = 1e-3, tol = coarse ? 1e-6 : 1e-8;
    Eigen::Matrix3d fd_state;
    for (int c = 0; c < 3; ++c) fd_state.col(c) = central(Direction::Unit(c), c == 2 ? h_yaw : h);
    Eigen::Matrix<double, 3, 2> fd_vel;
    fd_vel.col(0) = central(Direction::Unit(3), h);
    fd_vel.col(1) = central(Direction::Unit(4), h_omega);
    EXPECT_LT((j.state - fd_state).cwiseAbs().maxCoeff(), tol) << "omega dt " << w * dt << "\n" << j.state;
    EXPECT_LT((j.velocity - fd_vel).cwiseAbs().maxCoeff(), 1e-8) << "omega dt " << w * dt << "\n" << j.velocity;
  }
}

TEST(Plant, ArcJacobianContinuousWhereTheSeriesTakesOver) {
  // At |omega dt| = 1e-3 the Taylor series meet the exact quotients: the step across the switch,
  // J(d + e) - J(d - e), equals the next step on the exact side, J(d + 3e) - J(d + e), up to rounding.
  // The quotient s1' = (cos d - s1)/d rounds to about 3e-16 / 1e-3 = 3e-13, times v dt^2 = 0.5 * 0.04
  // = 0.02: 6e-15 in d(x, y)/domega. A wrong series term shows: d^3/30 = 3.3e-11 in s1', 6.7e-13 here.
  const double dt = 0.2, e = 1e-12;
  for (double yaw : {0.0, 0.7, -2.5}) {
    for (double d : {1e-3, -1e-3}) {
      auto at = [&](double offset) { return arc_jacobians({0.0, 0.0, yaw}, {0.5, (d + offset) / dt}, dt); };
      const ArcJacobians a = at(-e), b = at(e), c = at(3.0 * e);
      EXPECT_LT(((b.state - a.state) - (c.state - b.state)).cwiseAbs().maxCoeff(), 5e-14) << yaw << " " << d;
      EXPECT_LT(((b.velocity - a.velocity) - (c.velocity - b.velocity)).cwiseAbs().maxCoeff(), 5e-14)
          << yaw << " " << d;
    }
  }
}

// wheel_speeds_between inverts integrate_pose (eq. 1 both ways) for arcs of either sign,
// straight runs and reversing, and ignores a sideways error in the second pose.
TEST(Plant, WheelSpeedsBetweenInvertsTheArc) {
  RobotConfig robot;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> speed(-robot.max_wheel_speed, robot.max_wheel_speed), yaw(-M_PI, M_PI);
  for (int trial = 0; trial < 200; ++trial) {
    const WheelSpeeds w{speed(rng), trial % 10 == 0 ? 0.0 : speed(rng)};
    const WheelSpeeds straight = trial % 10 == 0 ? WheelSpeeds{w.right, w.right} : w;
    const Pose2 a{0.3, -0.2, yaw(rng)};
    const double dt = 1.0 / 30.0;
    const Pose2 b = integrate_pose(a, body_velocity(straight, robot.axle_length), dt);
    const WheelSpeeds back = wheel_speeds_between(a, b, dt, robot);
    EXPECT_NEAR(back.right, straight.right, 1e-9) << trial;
    EXPECT_NEAR(back.left, straight.left, 1e-9) << trial;
  }
  // 1 mm sideways at the end changes the speed by well under 1 mm/s.
  const Pose2 a{0, 0, 0};
  const WheelSpeeds sideways = wheel_speeds_between(a, {0.01, 0.001, 0}, 0.1, robot);
  EXPECT_NEAR(sideways.right, 0.1, 1e-9);
  EXPECT_NEAR(sideways.left, 0.1, 1e-9);
}
