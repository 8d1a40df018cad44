// The speed governor (ours): the free distance along the command's arc, the speed that can still
// stop within it, and the capped command.
#include "smbc/control/speed_governor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "smbc/control/plant.hpp"

namespace smbc::control {
namespace {

// The disc's centre after arc length s from the origin heading +x, curvature kappa.
Vec2 on_arc(double s, double kappa) {
  if (std::abs(kappa) < 1e-12) return {s, 0.0};
  return {std::sin(kappa * s) / kappa, (1.0 - std::cos(kappa * s)) / kappa};
}

// The closed form against walking the arc in 0.1 mm steps, for random points, curvatures and radii.
TEST(ArcFreeDistance, MatchesWalkingTheArc) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int touched = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec2 p(0.75 * (u(rng) + 1.2), 1.5 * u(rng));  // mostly ahead, where contacts are
    const double kappa = trial % 5 == 0 ? 0.0 : 4.0 * u(rng);
    const double rho = 0.1 + 0.15 * (u(rng) + 1.0);
    if (p.norm() <= rho) continue;
    const double limit = kappa == 0.0 ? 5.0 : 2.0 * M_PI / std::abs(kappa);
    double walked = std::numeric_limits<double>::infinity();
    for (double s = 0.0; s < limit; s += 1e-4)
      if ((on_arc(s, kappa) - p).norm() <= rho) {
        walked = s;
        break;
      }
    const double got = arc_free_distance(p, kappa, rho);
    if (std::isinf(walked)) {
      EXPECT_TRUE(std::isinf(got) || got > limit - 1e-3) << trial;
    } else {
      ++touched;
      EXPECT_NEAR(got, walked, 2e-4) << "trial " << trial << " p " << p.transpose() << " kappa " << kappa;
    }
  }
  EXPECT_GT(touched, 30);  // the trials do test contacts
}

TEST(ArcFreeDistance, InsideTheDiscBlocksOnlyWhatIsAhead) {
  EXPECT_EQ(arc_free_distance({0.05, 0.0}, 0.0, 0.1), 0.0);
  EXPECT_TRUE(std::isinf(arc_free_distance({-0.05, 0.0}, 0.0, 0.1)));
  EXPECT_TRUE(std::isinf(arc_free_distance({-1.0, 0.0}, 0.0, 0.1)));  // behind, on a line
}

// v t + v^2 / (2 a) = s, and more room never means less speed.
TEST(StoppingSpeed, StopsWithinTheDistance) {
  double last = 0.0;
  for (double s = 0.0; s < 2.0; s += 0.05) {
    const double v = stopping_speed(s, 0.02, 2.0);
    EXPECT_NEAR(v * 0.02 + v * v / 4.0, s, 1e-12);
    EXPECT_GE(v, last);
    last = v;
  }
  EXPECT_TRUE(std::isinf(stopping_speed(std::numeric_limits<double>::infinity(), 0.02, 2.0)));
}

std::vector<RangeReading> wall_ahead(double distance, int rays = 64) {
  std::vector<RangeReading> r;
  for (int i = 0; i < rays; ++i) {
    const double b = -M_PI + 2.0 * M_PI * i / rays;
    const bool hit = std::cos(b) > 0.05;
    r.push_back({b, hit ? distance / std::cos(b) : 0.0, hit});
  }
  return r;
}

// The bound: hold the capped command for one period, then brake at the brake share of the wheels'
// limit along the same arc, and the disc stops short of every hit point. For random scans, commands
// forwards and backwards; and the command is never raised, and stays within the wheel limits.
TEST(GovernSpeed, TheRobotCanAlwaysStopBeforeContact) {
  RobotConfig robot;
  SpeedGovernorParams g;
  g.margin = 0.0;
  const double dt = 0.02;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int capped = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<RangeReading> scan;
    for (int i = 0; i < 32; ++i) {
      const bool hit = u(rng) < 0.4;
      scan.push_back({2.0 * M_PI * i / 32, robot.body_radius + 0.01 + 0.15 * u(rng), hit});
    }
    const WheelSpeeds cmd{robot.max_wheel_speed * (2.0 * u(rng) - 1.0), robot.max_wheel_speed * (2.0 * u(rng) - 1.0)};
    const WheelSpeeds out = govern_speed(cmd, std::nullopt, scan, robot, g, dt);
    const double v0 = 0.5 * (cmd.right + cmd.left), v = 0.5 * (out.right + out.left);
    EXPECT_NEAR(out.right - out.left, cmd.right - cmd.left, 1e-12);  // the turn is kept
    EXPECT_LE(std::abs(v), std::abs(v0) + 1e-12);
    EXPECT_GE(v * v0, 0.0);
    EXPECT_LE(std::max(std::abs(out.right), std::abs(out.left)), robot.max_wheel_speed + 1e-12);
    if (std::abs(v) < std::abs(v0) - 1e-9) ++capped;
    if (v == 0.0) continue;
    // The path to a stop, along the arc of this command (backwards: mirrored).
    const double kappa = (out.right - out.left) / robot.axle_length / v;
    const double travel = std::abs(v) * dt + v * v / (2.0 * g.brake_share * robot.max_wheel_accel);
    for (const RangeReading& r : scan) {
      if (!r.hit) continue;
      Vec2 p = r.range * Vec2(std::cos(r.bearing), std::sin(r.bearing));
      if (v < 0.0) p.x() = -p.x();
      for (double s = 0.0; s <= travel; s += 1e-3)
        ASSERT_GT((on_arc(s, kappa) - p).norm(), robot.body_radius - 1e-6) << "trial " << trial << " s " << s;
    }
  }
  EXPECT_GT(capped, 20);  // the trials do test capped commands
}

// In the loop: a robot whose wheels follow their commands at the acceleration limit (the
// simulator's plant), driven by random full-speed commands among random points that it senses
// exactly, never touches one while the governor knows the applied wheel speeds, with no margin at
// all. (Before the braking rule was kept to braking the way the robot travels, the disc went 0.3 mm
// into a point in one of these episodes, and a 5 mm margin here hid it.)
TEST(GovernSpeed, InTheLoopTheRobotNeverTouches) {
  RobotConfig robot;
  SpeedGovernorParams g;
  g.margin = 0.0;
  const double dt = 0.02;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int slowed = 0;
  for (int episode = 0; episode < 100; ++episode) {
    std::vector<Vec2> points;
    for (int i = 0; i < 40; ++i) {
      const Vec2 p(4.0 * u(rng) - 2.0, 4.0 * u(rng) - 2.0);
      if (p.norm() > robot.body_radius + 0.05) points.push_back(p);
    }
    Pose2 pose;
    WheelSpeeds wheels, cmd;
    std::vector<RangeReading> scan(points.size());
    for (int tick = 0; tick < 300; ++tick) {
      if (tick % 25 == 0)  // a new whim now and then, at full speed
        cmd = {robot.max_wheel_speed * (2.0 * u(rng) - 1.0), robot.max_wheel_speed * (2.0 * u(rng) - 1.0)};
      for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec2 d = points[i] - pose.position();
        scan[i] = {std::atan2(d.y(), d.x()) - pose.yaw, d.norm(), true};
      }
      const WheelSpeeds out = govern_speed(cmd, wheels, scan, robot, g, dt);
      if (0.5 * std::abs(out.right + out.left) < 0.5 * std::abs(cmd.right + cmd.left) - 1e-9) ++slowed;
      wheels = limit_wheels(out, wheels, robot, dt);
      pose = integrate_pose(pose, body_velocity(wheels, robot.axle_length), dt);
      for (const Vec2& p : points)
        ASSERT_GT((p - pose.position()).norm(), robot.body_radius) << "episode " << episode << " tick " << tick;
    }
  }
  EXPECT_GT(slowed, 1000);  // it did have to act
}

// The pattern of BARN world 222's contact (with a 0.02 m inner margin): spinning on the spot with a
// point within the inner disc, the sliding mode's forward speed flipping sign every tick. Each
// command that reverses the travel was capped on its own arc, and the braking rule (no wheel speeds
// up the way the robot travels) then pushed it on past that cap, 0.35 mm a tick towards the point.
// Within the inner disc a robot may come no closer (1 um a tick of rounding allowance).
TEST(GovernSpeed, ChatteringOnTheSpotDoesNotCreepIntoAPoint) {
  RobotConfig robot;
  SpeedGovernorParams g;
  g.inner_margin = 0.02;
  const double dt = 0.02;
  for (double bearing = -M_PI; bearing < M_PI; bearing += M_PI / 12) {
    for (const double turn : {0.3, 0.56, -0.56}) {
      const double start = robot.body_radius + 0.007;
      const Vec2 point = start * Vec2(std::cos(bearing), std::sin(bearing));
      Pose2 pose;
      WheelSpeeds wheels{turn + 0.1, -turn - 0.1016};  // slowing its spin, drifting back 0.8 mm/s
      double closest = start;
      for (int tick = 0; tick < 200; ++tick) {
        const Vec2 d = point - pose.position();
        const std::vector<RangeReading> scan{{std::atan2(d.y(), d.x()) - pose.yaw, d.norm(), true}};
        const double v = tick % 2 == 0 ? 0.08 : -0.08;
        const WheelSpeeds out = govern_speed({v + turn, v - turn}, wheels, scan, robot, g, dt);
        wheels = limit_wheels(out, wheels, robot, dt);
        pose = integrate_pose(pose, body_velocity(wheels, robot.axle_length), dt);
        closest = std::min(closest, (point - pose.position()).norm());
      }
      EXPECT_GT(closest, start - 200 * 1e-6 - 1e-9) << "bearing " << bearing << " turn " << turn;
    }
  }
}

// Braking ends at a stop: with a wall ahead, a command the way the robot travels is braked, and the
// rule that no wheel speeds up may not turn that into travel the other way, which no arc was checked
// for (applied (0.4, 0), command (0.1, 0.5): the rule alone gives (-0.2, 0), backwards).
TEST(GovernSpeed, BrakingNeverReversesTheTravel) {
  RobotConfig robot;
  robot.max_wheel_speed = 1.0;
  SpeedGovernorParams g;
  const auto near = wall_ahead(0.12);
  const WheelSpeeds out = govern_speed({0.1, 0.5}, WheelSpeeds{0.4, 0.0}, near, robot, g, 0.02);
  EXPECT_GE(out.right + out.left, 0.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const WheelSpeeds applied{u(rng), u(rng)}, cmd{u(rng), u(rng)};
    const double va = applied.right + applied.left, vc = cmd.right + cmd.left;
    if (va * vc <= 0.0) continue;
    const WheelSpeeds w = govern_speed(cmd, applied, near, robot, g, 0.02);
    EXPECT_GE((w.right + w.left) * va, -1e-12) << "trial " << trial;
  }
}

TEST(GovernSpeed, LeavesAFreeOrTurningCommandAlone) {
  RobotConfig robot;
  SpeedGovernorParams g;
  const WheelSpeeds fast{0.4, 0.4};
  const auto far = wall_ahead(3.0), near = wall_ahead(0.15);
  EXPECT_EQ(govern_speed(fast, std::nullopt, far, robot, g, 0.02).right, 0.4);
  const WheelSpeeds slow = govern_speed(fast, std::nullopt, near, robot, g, 0.02);
  EXPECT_LT(slow.right, 0.4);
  EXPECT_EQ(slow.right, slow.left);
  // Turning in place moves the disc nowhere; backing away from the wall is free.
  EXPECT_EQ(govern_speed({0.3, -0.3}, std::nullopt, near, robot, g, 0.02).right, 0.3);
  EXPECT_EQ(govern_speed({-0.4, -0.4}, std::nullopt, near, robot, g, 0.02).right, -0.4);
  g.enabled = false;
  EXPECT_EQ(govern_speed(fast, std::nullopt, near, robot, g, 0.02).right, 0.4);
}

}  // namespace
}  // namespace smbc::control
