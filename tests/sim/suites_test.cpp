// The generated suites: reproducible episode by episode, valid, solvable where static, and as their
// file comment describes them; and the grid shortest path they are scored against.
#include "smbc/sim/suites.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <variant>

using namespace smbc::sim;

TEST(Suites, AnEpisodeDependsOnTheSeedAndItsIndexOnly) {
  for (Suite suite : {Suite::Random, Suite::Rooms, Suite::Moving, Suite::Swaps}) {
    const auto five = make_suite(suite, 5, 7), ten = make_suite(suite, 10, 7), other = make_suite(suite, 5, 8);
    ASSERT_EQ(five.size(), 5u);
    ASSERT_EQ(ten.size(), 10u);
    for (std::size_t k = 0; k < 5; ++k) {
      const Scenario &a = five[k].scenario, &b = ten[k].scenario;
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.world.obstacles.size(), b.world.obstacles.size());
      EXPECT_EQ(a.robots.front().start.y, b.robots.front().start.y);
      EXPECT_EQ(five[k].shortest_m, ten[k].shortest_m);
    }
    if (suite != Suite::Moving && suite != Suite::Swaps) {  // those draw phases, not starts
      EXPECT_NE(five[0].scenario.robots.front().start.y, other[0].scenario.robots.front().start.y);
    }
  }
}

TEST(Suites, EpisodesAreValidAndSolvable) {
  for (Suite suite : {Suite::Random, Suite::Rooms, Suite::Moving, Suite::Swaps}) {
    for (const SuiteEpisode& e : make_suite(suite, 16, 3)) {
      SCOPED_TRACE(e.scenario.name);
      EXPECT_NO_THROW(validate_scenario(e.scenario));
      double straight = 0.0;
      for (const RobotSpec& r : e.scenario.robots) straight += (r.goal - r.start.position()).norm();
      straight /= static_cast<double>(e.scenario.robots.size());
      EXPECT_GE(e.shortest_m, straight - 1e-9);  // never shorter than the straight line
    }
  }
}

TEST(Suites, SwapsAndMovingAreAsDescribed) {
  const auto swaps = make_suite(Suite::Swaps, 16, 1);
  for (int k = 0; k < 16; ++k) {
    const Scenario& s = swaps[static_cast<std::size_t>(k)].scenario;
    ASSERT_EQ(s.robots.size(), static_cast<std::size_t>(2 + 2 * (k % 8))) << k;
    for (const RobotSpec& r : s.robots) {
      if (k % 2 == 0) {
        EXPECT_LT((r.goal + r.start.position() - Vec2(6.0, 6.0)).norm(), 1e-9);  // the antipode
      }
      // Every goal is another robot's start: a swap.
      bool taken = false;
      for (const RobotSpec& o : s.robots) taken |= (o.start.position() - r.goal).norm() < 1e-9;
      EXPECT_TRUE(taken) << s.name << " " << r.name;
    }
  }
  const double v_max = smbc::control::ControllerParams{}.velocity.v_max;
  for (const SuiteEpisode& e : make_suite(Suite::Moving, 10, 1)) {
    ASSERT_GE(e.scenario.world.moving.size(), 2u);
    for (const MovingObstacle& m : e.scenario.world.moving) {
      EXPECT_LE(m.speed, v_max);
      EXPECT_GT(m.speed, 0.0);
      EXPECT_DOUBLE_EQ(m.path[0].x(), m.path[1].x());  // across the straight line y = 2
    }
  }
}

TEST(Suites, ShortestPathOnTheGrid) {
  World w;
  w.arena = {0, 0, 6, 4, true};
  const Vec2 start(0.5, 2.0), goal(5.5, 2.0);
  const auto free_run = shortest_path_length(w, start, goal, 0.1);
  ASSERT_TRUE(free_run);
  EXPECT_NEAR(*free_run, 5.0, 0.08);  // along a grid row, and start and goal snapped to their cells
  // A wall across, with a door high up: the way goes through the door, longer than straight.
  w.obstacles = {Box{Vec2(3.0, 1.5), Vec2(0.1, 3.0), 0.0}, Box{Vec2(3.0, 3.9), Vec2(0.1, 0.2), 0.0}};
  const auto through = shortest_path_length(w, start, goal, 0.1);
  ASSERT_TRUE(through);
  const double via_door = 2 * std::hypot(2.5, 1.4);  // by the door's centre, (3, 3.4)
  EXPECT_GT(*through, 5.5);
  EXPECT_LT(*through, via_door * 1.08 + 0.1);
  // Closed: no way.
  w.obstacles = {Box{Vec2(3.0, 2.0), Vec2(0.1, 4.0), 0.0}};
  EXPECT_FALSE(shortest_path_length(w, start, goal, 0.1));
  // A door narrower than the body: no way for it, a way for a thinner one.
  w.obstacles = {Box{Vec2(3.0, 1.4), Vec2(0.1, 2.8), 0.0}, Box{Vec2(3.0, 3.55), Vec2(0.1, 0.9), 0.0}};
  EXPECT_FALSE(shortest_path_length(w, start, goal, 0.2));  // 0.3 m door, 0.4 m body
  EXPECT_TRUE(shortest_path_length(w, start, goal, 0.1));
}
