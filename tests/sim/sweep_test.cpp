// The perturbation sweep: its counts add up, a start moved into an obstacle is skipped, noise
// doubles the seeds, and the variants are the base scenario moved and turned as asked.
#include "smbc/sim/sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

using namespace smbc::sim;

namespace {

// Free space: a 4 x 4 m walled arena, the robot 3 m from its goal on a straight line.
Scenario free_run() {
  Scenario s;
  s.name = "free";
  s.world.arena = {0, 0, 4, 4, true};
  s.duration = 30;
  RobotSpec r;
  r.name = "a";
  r.start = {0.5, 2.0, 0.0};
  r.goal = {3.5, 2.0};
  s.robots.push_back(r);
  return s;
}

double deg(double d) { return d * std::numbers::pi / 180.0; }

}  // namespace

TEST(Sweep, DefaultsAreTheComparedSweep) {
  // README.md: -0.15/0/+0.15 m in y, -40/0/+40 deg; one seed, or two with noise.
  SweepParams p;
  EXPECT_EQ(p.dy_m, (std::vector<double>{-0.15, 0.0, 0.15}));
  EXPECT_EQ(p.dyaw_deg, (std::vector<double>{-40.0, 0.0, 40.0}));
  EXPECT_FALSE(p.noise);
  EXPECT_EQ(sweep_size(p), 9u);  // 3 x 3 x 1
  p.noise = true;
  EXPECT_EQ(sweep_size(p), 18u);  // 3 x 3 x 2: noise doubles the seeds
}

TEST(Sweep, CountsAddUpInFreeSpace) {
  int calls = 0;
  const SweepCounts c = sweep(free_run(), {}, [&](const SweepCounts& so_far) {
    ++calls;
    EXPECT_EQ(so_far.runs + so_far.skipped, calls);  // once per variant, counts so far
  });
  EXPECT_EQ(calls, 9);
  EXPECT_EQ(c.runs + c.skipped, 9);
  EXPECT_EQ(c.skipped, 0);  // every start is free
  EXPECT_EQ(c.runs, 9);
  EXPECT_EQ(c.arrived_clean, 9);  // nothing in the way: every variant arrives
  EXPECT_EQ(c.collided, 0);
}

TEST(Sweep, CountsTheRunsThatCollide) {
  // A wall across the way, x = 1.95 .. 2.05 over the arena's height: paper-literal drives into it
  // (README: it collides everywhere), and no robot could pass.
  Scenario s = free_run();
  s.controller.kind = smbc::control::ControllerKind::PaperLiteral;
  s.world.obstacles.push_back(Box{{2.0, 2.0}, {0.1, 4.0}, 0.0});
  ASSERT_NO_THROW(validate_scenario(s));
  const SweepCounts c = sweep(s);
  EXPECT_EQ(c.runs, 9);
  EXPECT_GT(c.collided, 0);
  EXPECT_EQ(c.arrived_clean, 0);
}

TEST(Sweep, StartMovedIntoAnObstacleIsSkipped) {
  // A disc of radius 0.25 m centred 0.45 m above the start: at the start its surface is 0.2 m away
  // (the body's radius is 0.1 m), but moved up by 0.15 m the body's centre is 0.3 m from the disc's
  // centre, under 0.25 + 0.1 = 0.35 m: the three variants with dy = +0.15 are skipped.
  Scenario s = free_run();
  s.world.obstacles.push_back(Circle{{0.5, 2.45}, 0.25});
  ASSERT_NO_THROW(validate_scenario(s));
  const SweepCounts c = sweep(s);
  EXPECT_EQ(c.skipped, 3);
  EXPECT_EQ(c.runs, 6);
  EXPECT_LE(c.arrived_clean, c.runs);
}

TEST(Sweep, NoiseDoublesTheSeeds) {
  SweepParams p;
  p.dy_m = {0.0};
  p.dyaw_deg = {0.0};
  const SweepCounts quiet = sweep(free_run(), p);
  EXPECT_EQ(quiet.runs, 1);
  p.noise = true;
  const SweepCounts noisy = sweep(free_run(), p);
  EXPECT_EQ(noisy.runs, 2);  // seeds 1 and 2
  EXPECT_EQ(noisy.skipped, 0);
  EXPECT_EQ(noisy.arrived_clean, 2);  // 1 cm of range noise does not stop a free run
}

TEST(Sweep, VariantMovesTurnsAndSeeds) {
  Scenario base = free_run();
  base.robots[0].start.yaw = deg(170.0);
  base.seed = 9;
  SweepParams p;
  const Scenario v = sweep_variant(base, p, 0.15, 40.0, 2);
  EXPECT_DOUBLE_EQ(v.robots[0].start.x, 0.5);
  EXPECT_DOUBLE_EQ(v.robots[0].start.y, 2.15);
  EXPECT_NEAR(v.robots[0].start.yaw, deg(-150.0), 1e-12);  // 170 + 40 = 210 deg, wrapped
  EXPECT_EQ(v.seed, 2u);
  EXPECT_EQ(v.robots[0].goal, base.robots[0].goal);
  // Without noise the sensor and plants are the base's.
  EXPECT_EQ(v.sensor.noise_std, base.sensor.noise_std);
  EXPECT_EQ(v.robots[0].noise.wheel_speed_std, base.robots[0].noise.wheel_speed_std);

  p.noise = true;
  const Scenario n = sweep_variant(base, p, 0.0, 0.0, 1);
  EXPECT_EQ(n.sensor.noise_std, 0.01);
  EXPECT_EQ(n.sensor.dropout, 0.05);
  EXPECT_EQ(n.robots[0].noise.wheel_speed_std, 0.05);
  EXPECT_EQ(n.robots[0].noise.pose_std, 0.005);
}

TEST(Sweep, OnlyTheFirstRobotIsPerturbed) {
  Scenario base = free_run();
  RobotSpec b = base.robots[0];
  b.start = {0.5, 1.0, 0.0};
  b.goal = {3.5, 1.0};
  base.robots.push_back(b);
  const Scenario v = sweep_variant(base, {}, -0.15, -40.0, 1);
  EXPECT_DOUBLE_EQ(v.robots[0].start.y, 1.85);
  EXPECT_DOUBLE_EQ(v.robots[1].start.y, 1.0);
  EXPECT_DOUBLE_EQ(v.robots[1].start.yaw, 0.0);
}

TEST(Sweep, NoRobotIsAnError) {
  Scenario s = free_run();
  s.robots.clear();
  EXPECT_THROW(sweep(s), std::invalid_argument);
}
