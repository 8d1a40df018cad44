#include "smbc/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace smbc::sim;

namespace {

Scenario base() {
  Scenario s;
  s.world.arena = {0, 0, 4, 4, true};
  s.duration = 40;
  RobotSpec r;
  r.start = {0.5, 2.0, 0.0};
  r.goal = {3.5, 2.0};
  s.robots.push_back(r);
  return s;
}

// base() and a second robot swapping places with the first along the same line.
Scenario head_on_pair() {
  Scenario s = base();
  RobotSpec b = s.robots[0];
  b.start = {3.5, 2.0, M_PI};
  b.goal = {0.5, 2.0};
  s.robots.push_back(b);
  return s;
}

}  // namespace

TEST(Simulation, FreeRunArrivesAlongTheStraightLine) {
  const SimResult r = Simulation(base()).run();
  ASSERT_EQ(r.robots.size(), 1u);
  EXPECT_TRUE(r.all_reached());
  EXPECT_FALSE(r.any_collision());
  // 3 m in a straight line, minus the 0.05 m goal tolerance; a little more for the start ramp's wobble.
  EXPECT_NEAR(r.robots[0].path_length_m, 2.95, 0.05);
  // At v_max 0.3 m/s: at least 2.95 / 0.3 = 9.8 s.
  EXPECT_GT(r.robots[0].time_s, 9.8);
  EXPECT_LT(r.robots[0].time_s, 14.0);
}

TEST(Simulation, WallAheadWithoutAvoidanceIsACollision) {
  // A wall across the way, and a sensor that sees nothing (range 1 mm): the robot must hit it,
  // and the run must say so and stop the robot.
  Scenario s = base();
  s.world.obstacles.push_back(Box{{2.0, 2.0}, {0.1, 3.0}, 0.0});
  s.sensor.max_range = 1e-3;
  Simulation sim(s);
  const SimResult r = sim.run();
  EXPECT_TRUE(r.any_collision());
  EXPECT_FALSE(r.all_reached());
  EXPECT_LT(r.robots[0].min_clearance_m, 0.0);
  EXPECT_LT(sim.robots()[0].pose().x, 2.0);
  EXPECT_LT(r.end_time, s.duration);  // the run ends when no robot is left moving
}

TEST(Simulation, ACollidedRobotStopsDeadWhereItTouched) {
  // At full speed into the wall (no sensing): the body does not brake on into the wall at its
  // acceleration limit; it stays where the overlap was found.
  Scenario s = base();
  s.world.obstacles.push_back(Box{{2.0, 2.0}, {0.1, 3.0}, 0.0});
  s.sensor.max_range = 1e-3;
  Simulation sim(s);
  double x_at_contact = 0.0;
  bool touched = false;
  sim.run([&](const TickRecord& rec) {
    if (!touched && rec.clearance < 0.0) {
      touched = true;
      x_at_contact = rec.pose.x;
    }
  });
  ASSERT_TRUE(touched);
  EXPECT_EQ(sim.robots()[0].pose().x, x_at_contact);
  EXPECT_EQ(sim.robots()[0].wheels().right, 0.0);
  // Overlap at most one tick's travel at 0.4 m/s: 8 mm.
  EXPECT_GT(sim.result().robots[0].min_clearance_m, -0.0081);
}

TEST(Simulation, ARobotHitWhereItParkedAtItsGoalHasCollided) {
  // Robot a parks at (2, 2); robot b, blind, drives through that point.
  Scenario s = base();
  s.sensor.max_range = 1e-3;
  s.controller.ttc.enabled = false;  // blind also to the other robot's velocity
  s.robots[0].start = {1.9, 2.0, 0.0};
  s.robots[0].goal = {2.0, 2.0};
  RobotSpec b = s.robots[0];
  b.start = {0.4, 2.0, 0.0};
  b.goal = {3.5, 2.0};
  s.robots.push_back(b);
  const SimResult r = Simulation(s).run();
  EXPECT_TRUE(r.robots[0].reached);
  EXPECT_TRUE(r.robots[0].collided);
  EXPECT_LT(r.robots[0].time_s, 3.0);  // the time it arrived, not the time it was hit
  EXPECT_TRUE(r.robots[1].collided);
}

TEST(Simulation, TheRunNeverEndsAfterItsDuration) {
  // 0.05 s is not a multiple of dt (0.02 s): ticks at 0 and 0.02 s, the run ends at 0.04 s.
  Scenario s = base();
  s.duration = 0.05;
  Simulation sim(s);
  int ticks = 0;
  const SimResult r = sim.run([&](const TickRecord&) { ++ticks; });
  EXPECT_EQ(ticks, 2);
  EXPECT_LE(r.end_time, s.duration);
  EXPECT_NEAR(r.end_time, 0.04, 1e-12);
}

TEST(Simulation, RobotsAreObstaclesToEachOther) {
  // Two robots swap places along one line: each must see the other and pass it.
  const Scenario s = head_on_pair();
  double closest = 1e9;
  Simulation sim(s);
  const SimResult r = sim.run([&](const TickRecord& rec) { closest = std::min(closest, rec.clearance); });
  EXPECT_TRUE(r.all_reached());
  EXPECT_FALSE(r.any_collision());
  EXPECT_GT(closest, 0.0);
  EXPECT_LT(closest, 0.5);  // they did meet
}

// The time-to-collision layer's passing rule (control/time_to_collision.hpp, step 4), end to end: a
// head-on pair each keeps right, so robot a (heading +x) passes below the line and b above, and the
// layer acts while they are still far apart (OA alone dodges within its 0.4 m d_safe).
TEST(Simulation, AHeadOnPairKeepsRightFromAfar) {
  const Scenario s = head_on_pair();
  double a_low = 0.0, b_high = 0.0, gap_at_first_turn = -1.0;
  Simulation sim(s);
  const SimResult r = sim.run([&](const TickRecord& rec) {
    const double off = rec.pose.y - 2.0;
    if (rec.robot == 0) a_low = std::min(a_low, off);
    if (rec.robot == 1) b_high = std::max(b_high, off);
    if (rec.robot == 0 && gap_at_first_turn < 0.0 && std::abs(off) > 0.01)
      gap_at_first_turn = sim.robots()[1].pose().x - rec.pose.x;
  });
  EXPECT_TRUE(r.all_reached());
  EXPECT_FALSE(r.any_collision());
  EXPECT_LT(a_low, -0.1);
  EXPECT_GT(b_high, 0.1);
  EXPECT_GT(gap_at_first_turn, 1.0);
}

TEST(Simulation, SameSeedSameRunOtherSeedOtherRun) {
  Scenario s = base();
  s.sensor.noise_std = 0.02;
  s.robots[0].noise.wheel_speed_std = 0.05;
  s.world.obstacles.push_back(Circle{{2.0, 2.05}, 0.2});
  auto final_pose = [&](std::uint64_t seed) {
    Scenario c = s;
    c.seed = seed;
    Simulation sim(c);
    sim.run();
    return sim.robots()[0].pose();
  };
  const auto a = final_pose(3), b = final_pose(3), c = final_pose(4);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_NE(a.x, c.x);
}

TEST(Simulation, MovingObstacleIsSensedWhereItIsNow) {
  // A disc that crosses the robot's path in an arena without walls, so that nothing else is ever
  // in range: every finite reading must come from the disc where it is at that tick, never
  // nearer than its true surface distance, and it must be seen while it is close.
  Scenario s = base();
  s.world.arena.walls = false;
  MovingObstacle m;
  m.shape = Circle{{0, 0}, 0.15};
  m.path = {{2.0, 3.8}, {2.0, 0.2}};
  m.speed = 0.2;
  s.world.moving.push_back(m);
  const double max_range = s.sensor.max_range;
  int seen = 0, seen_while_far = 0, nearer_than_true = 0, missed_while_close = 0;
  const SimResult r = Simulation(s).run([&](const TickRecord& rec) {
    const double d = (rec.pose.position() - position_at(m, rec.t)).norm() - 0.15;  // true surface distance
    const double range = rec.trace.min_range;
    if (std::isfinite(range)) {
      ++seen;
      seen_while_far += d > max_range;
      nearer_than_true += range < d - 1e-9;
    } else {
      // Within 0.3 m the disc (0.3 m wide) spans more than the 22.5 degrees between two of the 16 rays.
      missed_while_close += d < 0.3;
    }
  });
  EXPECT_GT(seen, 0);
  EXPECT_EQ(seen_while_far, 0);
  EXPECT_EQ(nearer_than_true, 0);
  EXPECT_EQ(missed_while_close, 0);
  EXPECT_FALSE(r.any_collision());
}
