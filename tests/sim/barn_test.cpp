// The BARN reader and task: a MovingAI map read as the dataset's README lays it out (row j counted
// from the bottom, '@' a disc on the 0.15 m lattice), its errors located by line, the challenge's
// metric, and the reference path lengths.
#include "smbc/sim/barn.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <variant>

#include "smbc/core/input_error.hpp"
#include "test_support.hpp"

using namespace smbc::sim;
using smbc::test::TempDir;

namespace {

// 3 wide, 2 high: the top row has '@' at its left, the bottom row at its right.
const char* kSmall = "type octile\nheight 2\nwidth 3\nmap\n@..\n..@\n";

std::string error_of(const std::filesystem::path& p) {
  try {
    read_moving_ai_map(p);
  } catch (const smbc::core::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Barn, RowsCountFromTheBottom) {
  TempDir dir;
  const MovingAiMap m = read_moving_ai_map(dir.write("m.map", kSmall));
  EXPECT_EQ(m.width, 3);
  EXPECT_EQ(m.height, 2);
  EXPECT_TRUE(m.blocked(0, 1));  // the first text row is j = height - 1
  EXPECT_TRUE(m.blocked(2, 0));
  EXPECT_FALSE(m.blocked(0, 0));
  EXPECT_FALSE(m.blocked(2, 1));
}

TEST(Barn, EveryObstacleIsADiscAtItsCellCentre) {
  TempDir dir;
  const BarnTask task;
  const World w = barn_world(read_moving_ai_map(dir.write("m.map", kSmall)), task);
  ASSERT_EQ(w.obstacles.size(), 2u);
  const auto& top_left = std::get<Circle>(w.obstacles[0]);  // j = 0 first: (2, 0), then (0, 1)
  const auto& bottom_right = std::get<Circle>(w.obstacles[1]);
  EXPECT_NEAR(top_left.center.x(), -4.425 + 0.15 * 2, 1e-12);
  EXPECT_NEAR(top_left.center.y(), 0.075, 1e-12);
  EXPECT_NEAR(bottom_right.center.x(), -4.425, 1e-12);
  EXPECT_NEAR(bottom_right.center.y(), 0.075 + 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(top_left.radius, 0.075);
  // No walls; the arena holds the start and the goal.
  EXPECT_FALSE(w.arena.walls);
  EXPECT_LT(w.arena.ymin, task.start.y());
  EXPECT_GT(w.arena.ymax, task.goal.y());
}

TEST(Barn, TheScenarioIsTheChallengesTask) {
  TempDir dir;
  Scenario base;
  base.robots.push_back({});
  base.robots[0].config.body_radius = 0.25;
  const Scenario s = barn_scenario(base, read_moving_ai_map(dir.write("m.map", kSmall)), "7");
  ASSERT_EQ(s.robots.size(), 1u);
  EXPECT_DOUBLE_EQ(s.robots[0].start.x, -2.25);
  EXPECT_DOUBLE_EQ(s.robots[0].start.y, 3.0);
  EXPECT_DOUBLE_EQ(s.robots[0].start.yaw, std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(s.robots[0].goal.y(), 13.0);
  EXPECT_DOUBLE_EQ(s.robots[0].config.body_radius, 0.25);  // the base's robot
  EXPECT_DOUBLE_EQ(s.duration, 100.0);
  EXPECT_DOUBLE_EQ(s.controller.goal_tolerance, 1.0);
  EXPECT_NO_THROW(validate_scenario(s));
}

TEST(Barn, BadMapsNameTheLine) {
  TempDir dir;
  const auto cases = std::vector<std::pair<std::string, std::string>>{
      {"type octile\nheight 2\nwidth 3\nmap\n@..\n", "has 1 map rows, its header says 2"},
      {"type octile\nheight 2\nwidth 3\nmap\n@..\n.@\n", "line 6: a map row of 2 characters"},
      {"type octile\nheight 2\nwidth 3\nmap\n@..\n.T.\n", "line 6: character 2 is 'T'"},
      {"type octile\nheight 0\nwidth 3\nmap\n", "line 2: height must be in 1..4096, got 0"},
      {"type octile\nheight two\nwidth 3\nmap\n@..\n", "line 2: expected 'height N'"},
      {"type octile\nheight 1\nwidth 3\nmaps\n@..\n", "line 4: expected 'map'"},
      {"type octile\nheight 1\nwidth 3\nmap\n@..\nxyz\n", "line 6: text after the map's last row"},
      {"P2 3 2 255\n", "not a MovingAI map"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string e = error_of(dir.write("bad.map", text));
    EXPECT_NE(e.find("bad.map"), std::string::npos) << e;
    EXPECT_NE(e.find(expected), std::string::npos) << "got: " << e << "\nexpected: " << expected;
  }
  EXPECT_NE(error_of(dir.path() / "absent.map").find("absent.map"), std::string::npos);
}

TEST(Barn, MetricIsClippedBetweenTwoAndEightOptimalTimes) {
  const double t_opt = 6.0;
  EXPECT_DOUBLE_EQ(barn_metric(false, 20.0, t_opt), 0.0);
  EXPECT_DOUBLE_EQ(barn_metric(true, 5.0, t_opt), 0.5);  // faster than 2 t_opt scores as 2 t_opt
  EXPECT_DOUBLE_EQ(barn_metric(true, 24.0, t_opt), 0.25);
  EXPECT_DOUBLE_EQ(barn_metric(true, 90.0, t_opt), 0.125);  // slower than 8 t_opt as 8 t_opt
  // Never increasing in the time.
  for (double t = 1.0; t < 100.0; t += 0.5) EXPECT_GE(barn_metric(true, t, t_opt), barn_metric(true, t + 0.5, t_opt));
}

TEST(Barn, PathLengths) {
  TempDir dir;
  const auto lengths = read_barn_path_lengths(
      dir.write("p.csv", "world,n_points,path_length_m_runpy_convention,optimal_time_s_at_2mps\n0,43,13.5923,6.79\n"
                         "6,40,12.5007,6.25\n"));
  ASSERT_EQ(lengths.size(), 2u);
  EXPECT_DOUBLE_EQ(lengths.at(6), 12.5007);
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {"world,n\n0,43,-1,2\n", "line 2: expected 'WORLD,N,LENGTH_M,...' with a positive length"},
           {"world,n\n0,43,1,2\n0,4,2,1\n", "line 3: world 0 is listed twice"},
           {"w,n\n", "line 1: expected the header"}}) {
    try {
      read_barn_path_lengths(dir.write("bad.csv", text));
      ADD_FAILURE() << "accepted " << text;
    } catch (const smbc::core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

// The shipped test worlds, when ../shared/data is present: 30 x 64 cells, the start and goal free.
TEST(Barn, DatasetWorldsAreReadAndTheirStartsFree) {
  const std::filesystem::path dir = std::filesystem::path(SMBC_SOURCE_DIR) / "../shared/data/barn/maps_filled";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "external data not present: " << dir;
  Scenario base;
  base.robots.push_back({});
  base.robots[0].config.body_radius = 0.25;
  for (int w = 0; w < 300; w += 6) {
    const MovingAiMap m = read_moving_ai_map(dir / ("barn_" + std::string(w < 10 ? "00" : w < 100 ? "0" : "") +
                                                    std::to_string(w) + ".map"));
    EXPECT_EQ(m.width, 30);
    EXPECT_EQ(m.height, 64);
    EXPECT_NO_THROW(validate_scenario(barn_scenario(base, m, std::to_string(w)))) << "world " << w;
  }
}
