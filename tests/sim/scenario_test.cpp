// Tests of load_scenario / validate_scenario: the shipped scenarios load; every key of a
// scenario file lands in its struct field (with the unit conversions, degrees to radians);
// and bad input throws core::InputError with one message that names the file, the key and the
// problem (DESIGN.md, "Configuration").
#include "smbc/sim/scenario.hpp"

#include <gtest/gtest.h>

#include "smbc/calibration/tag_family.hpp"
#include "smbc/core/angle.hpp"
#include "smbc/core/input_error.hpp"

#include "test_support.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <random>
#include <string>
#include <unistd.h>
#include <variant>
#include <vector>

namespace smbc::sim {
namespace {

using namespace smbc::test;

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// A valid, small world for the error cases to break one thing at a time.
constexpr const char* kArena = "arena: {xmin: 0, ymin: 0, xmax: 4, ymax: 3}\n";
constexpr const char* kOneRobot =
    "robots:\n"
    "  - name: a\n"
    "    start: {x: 0.5, y: 1.5, yaw_deg: 0}\n"
    "    goal: {x: 3.5, y: 1.5}\n";

// Loads `file` expecting a core::InputError whose message contains the file name and every one of
// `parts` (the key and the problem). Returns the message for further checks.
std::string expect_config_error(const fs::path& file, std::initializer_list<std::string> parts) {
  try {
    (void)load_scenario(file);
  } catch (const core::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << "message does not name the file: " << msg;
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "' in: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "message is not one line: " << msg;
    return msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected smbc::core::InputError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected smbc::core::InputError for " << file << ", but it loaded";
  return {};
}

// ---------------------------------------------------------------------------------------------
// The shipped scenarios.

// The .yaml files of datasets/FOLDER.
std::vector<fs::path> shipped_yaml(const char* folder) {
  const fs::path dir = fs::path(SMBC_SOURCE_DIR) / "datasets" / folder;
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  return files;
}

TEST(Scenario, EveryShippedScenarioLoads) {
  const std::vector<fs::path> files = shipped_yaml("scenarios");
  EXPECT_GE(files.size(), 7u);  // stationary, doors, cluster, passage, moving, spiral, trap
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    Scenario s;
    ASSERT_NO_THROW(s = load_scenario(file)) << file;
    EXPECT_EQ(s.source, file.string());
    EXPECT_FALSE(s.name.empty());
    EXPECT_FALSE(s.robots.empty());
    EXPECT_GT(s.dt, 0.0);
    EXPECT_GT(s.duration, s.dt);
    EXPECT_NO_THROW(validate_scenario(s));
  }
}

// The benchmark rows' tuning files (datasets/barn, scripts/bench-*) read over the defaults, and
// each changes something: a file that the defaults have caught up with measures nothing.
TEST(Scenario, EveryShippedTuningFileReadsAndChangesTheDefaults) {
  const std::vector<fs::path> files = shipped_yaml("barn");
  EXPECT_GE(files.size(), 10u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    Scenario s;
    s.robots.emplace_back();
    const std::string defaults = robots_yaml(s);
    ASSERT_NO_THROW(read_tuning_file(file, s.controller, s.robots.front().config));
    EXPECT_NE(robots_yaml(s), defaults);
  }
}

TEST(Scenario, PaperScenariosHaveTheirObstacles) {
  const fs::path dir = fs::path(SMBC_SOURCE_DIR) / "datasets" / "scenarios";
  for (const char* name : {"stationary", "doors", "cluster", "passage", "spiral", "trap"}) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(dir / (std::string(name) + ".yaml"));
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.world.obstacles.empty());
    EXPECT_EQ(s.robots.size(), 1u);
  }
  const Scenario moving = load_scenario(dir / "moving.yaml");
  EXPECT_EQ(moving.world.moving.size(), 4u);  // MO1..MO4
}

// ---------------------------------------------------------------------------------------------
// Field values.

TEST(Scenario, EveryFieldLandsInItsStruct) {
  TempDir tmp;
  const fs::path file = tmp.write("full.yaml", R"(
name: full
description: "every key"
dt: 0.05
duration: 12.5
seed: 42
arena: {xmin: -1, ymin: -2, xmax: 5, ymax: 4, walls: false}
obstacles:
  - {type: circle, x: 2.0, y: 1.0, radius: 0.3}
  - {type: box, x: 3.0, y: -1.0, size_x: 0.4, size_y: 0.6, yaw_deg: 30}
  - {type: polygon, points: [[0, 2], [1, 2], [0.5, 3]]}
moving_obstacles:
  - {type: circle, radius: 0.15, path: [[4, 3], [4, -1]], speed: 0.25, mode: loop, start_time: 2}
  - {type: box, size_x: 0.2, size_y: 0.3, path: [[-0.5, 3.5], [1.5, 3.5]]}
sensor: {rays: 8, fov_deg: 180, max_range: 1.2, noise_std: 0.01, dropout: 0.05}
controller:
  type: potential-field
  k_rep: 0.07
  k_att: 1.5
  goal_tolerance: 0.08
  dtg_d_r: 0.1
  dtg_d_phi: 0.2
  oa_d_r: 2.5
  oa_d_phi: 3.5
  weight: linear
  side_hysteresis: 0.3
  d_safe: 0.5
  stop_margin: 0.04
  gamma_max_deg: 45
  v_max: 0.25
  accel: 0.4
  obstacle_min_scale: 0.5
  motion_d_r: 7
  motion_d_phi: 3
  lookahead: 0.25
  max_ref_error: 0.12
robot: {axle_length: 0.25, wheel_radius: 0.04, body_radius: 0.12, max_wheel_speed: 0.5, max_wheel_accel: 3.0}
robots:
  - name: first
    start: {x: 0.0, y: 0.0, yaw_deg: 90}
    goal: {x: 4.5, y: 1.0}
    noise: {wheel_speed_std: 0.02, pose_std: 0.005}
  - start: {x: 1.0, y: -1.5, yaw_deg: 270}
    goal: {x: -0.5, y: -1.5}
    robot: {body_radius: 0.11}
)");
  Scenario s;
  ASSERT_NO_THROW(s = load_scenario(file));
  EXPECT_EQ(s.source, file.string());
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.description, "every key");
  EXPECT_DOUBLE_EQ(s.dt, 0.05);
  EXPECT_DOUBLE_EQ(s.duration, 12.5);
  EXPECT_EQ(s.seed, 42u);

  const Arena& a = s.world.arena;
  EXPECT_DOUBLE_EQ(a.xmin, -1.0);
  EXPECT_DOUBLE_EQ(a.ymin, -2.0);
  EXPECT_DOUBLE_EQ(a.xmax, 5.0);
  EXPECT_DOUBLE_EQ(a.ymax, 4.0);
  EXPECT_FALSE(a.walls);

  ASSERT_EQ(s.world.obstacles.size(), 3u);
  ASSERT_TRUE(std::holds_alternative<Circle>(s.world.obstacles[0]));
  const auto& c = std::get<Circle>(s.world.obstacles[0]);
  EXPECT_DOUBLE_EQ(c.center.x(), 2.0);
  EXPECT_DOUBLE_EQ(c.center.y(), 1.0);
  EXPECT_DOUBLE_EQ(c.radius, 0.3);
  ASSERT_TRUE(std::holds_alternative<Box>(s.world.obstacles[1]));
  const auto& b = std::get<Box>(s.world.obstacles[1]);
  EXPECT_DOUBLE_EQ(b.center.x(), 3.0);
  EXPECT_DOUBLE_EQ(b.center.y(), -1.0);
  EXPECT_DOUBLE_EQ(b.size.x(), 0.4);
  EXPECT_DOUBLE_EQ(b.size.y(), 0.6);
  EXPECT_NEAR(b.yaw, 30.0 * kDeg, 1e-12);  // pi / 6
  ASSERT_TRUE(std::holds_alternative<Polygon>(s.world.obstacles[2]));
  const auto& poly = std::get<Polygon>(s.world.obstacles[2]);
  ASSERT_EQ(poly.points.size(), 3u);
  EXPECT_DOUBLE_EQ(poly.points[0].x(), 0.0);
  EXPECT_DOUBLE_EQ(poly.points[0].y(), 2.0);
  EXPECT_DOUBLE_EQ(poly.points[1].x(), 1.0);
  EXPECT_DOUBLE_EQ(poly.points[2].x(), 0.5);
  EXPECT_DOUBLE_EQ(poly.points[2].y(), 3.0);

  ASSERT_EQ(s.world.moving.size(), 2u);
  const MovingObstacle& m = s.world.moving[0];
  ASSERT_TRUE(std::holds_alternative<Circle>(m.shape));
  EXPECT_DOUBLE_EQ(std::get<Circle>(m.shape).radius, 0.15);
  EXPECT_DOUBLE_EQ(std::get<Circle>(m.shape).center.norm(), 0.0);  // placed by the path
  ASSERT_EQ(m.path.size(), 2u);
  EXPECT_DOUBLE_EQ(m.path[0].x(), 4.0);
  EXPECT_DOUBLE_EQ(m.path[0].y(), 3.0);
  EXPECT_DOUBLE_EQ(m.path[1].y(), -1.0);
  EXPECT_DOUBLE_EQ(m.speed, 0.25);
  EXPECT_EQ(m.mode, MovingObstacle::Mode::Loop);
  EXPECT_DOUBLE_EQ(m.start_time, 2.0);
  const MovingObstacle& m2 = s.world.moving[1];  // defaults
  ASSERT_TRUE(std::holds_alternative<Box>(m2.shape));
  EXPECT_DOUBLE_EQ(std::get<Box>(m2.shape).size.y(), 0.3);
  EXPECT_EQ(m2.mode, MovingObstacle::Mode::BackAndForth);
  EXPECT_DOUBLE_EQ(m2.speed, MovingObstacle{}.speed);
  EXPECT_DOUBLE_EQ(m2.start_time, 0.0);

  EXPECT_EQ(s.sensor.rays, 8);
  EXPECT_NEAR(s.sensor.fov, kPi, 1e-12);  // 180 deg
  EXPECT_TRUE(s.sensor.bearings.empty());
  EXPECT_DOUBLE_EQ(s.sensor.max_range, 1.2);
  EXPECT_DOUBLE_EQ(s.sensor.noise_std, 0.01);
  EXPECT_DOUBLE_EQ(s.sensor.dropout, 0.05);

  const control::ControllerParams& p = s.controller;
  EXPECT_EQ(p.kind, control::ControllerKind::PotentialField);
  EXPECT_DOUBLE_EQ(p.k_rep, 0.07);
  EXPECT_DOUBLE_EQ(p.dtg.k_att, 1.5);
  EXPECT_DOUBLE_EQ(p.goal_tolerance, 0.08);
  EXPECT_DOUBLE_EQ(p.dtg.d_r, 0.1);
  EXPECT_DOUBLE_EQ(p.dtg.d_phi, 0.2);
  EXPECT_DOUBLE_EQ(p.oa.d_r, 2.5);
  EXPECT_DOUBLE_EQ(p.oa.d_phi, 3.5);
  EXPECT_EQ(p.oa.weight, control::WeightShape::Linear);
  EXPECT_DOUBLE_EQ(p.oa.side_hysteresis, 0.3);
  EXPECT_DOUBLE_EQ(p.oa.d_safe, 0.5);
  EXPECT_DOUBLE_EQ(p.oa.stop_margin, 0.04);
  EXPECT_NEAR(p.oa.gamma_max, kPi / 4.0, 1e-12);  // 45 deg
  EXPECT_DOUBLE_EQ(p.velocity.v_max, 0.25);
  EXPECT_DOUBLE_EQ(p.velocity.accel, 0.4);
  EXPECT_DOUBLE_EQ(p.velocity.obstacle_min_scale, 0.5);
  EXPECT_DOUBLE_EQ(p.motion.d_r, 7.0);
  EXPECT_DOUBLE_EQ(p.motion.d_phi, 3.0);
  EXPECT_DOUBLE_EQ(p.motion.lookahead, 0.25);
  EXPECT_DOUBLE_EQ(p.motion.max_ref_error, 0.12);

  ASSERT_EQ(s.robots.size(), 2u);
  const RobotSpec& r0 = s.robots[0];
  EXPECT_EQ(r0.name, "first");
  EXPECT_DOUBLE_EQ(r0.start.x, 0.0);
  EXPECT_DOUBLE_EQ(r0.start.y, 0.0);
  EXPECT_NEAR(r0.start.yaw, kPi / 2.0, 1e-12);  // 90 deg
  EXPECT_DOUBLE_EQ(r0.goal.x(), 4.5);
  EXPECT_DOUBLE_EQ(r0.goal.y(), 1.0);
  EXPECT_DOUBLE_EQ(r0.config.axle_length, 0.25);
  EXPECT_DOUBLE_EQ(r0.config.wheel_radius, 0.04);
  EXPECT_DOUBLE_EQ(r0.config.body_radius, 0.12);
  EXPECT_DOUBLE_EQ(r0.config.max_wheel_speed, 0.5);
  EXPECT_DOUBLE_EQ(r0.config.max_wheel_accel, 3.0);
  EXPECT_DOUBLE_EQ(r0.noise.wheel_speed_std, 0.02);
  EXPECT_DOUBLE_EQ(r0.noise.pose_std, 0.005);
  EXPECT_EQ(r0.start_from.key, "robots[0].start");
  EXPECT_EQ(r0.goal_from.key, "robots[0].goal");

  const RobotSpec& r1 = s.robots[1];
  EXPECT_EQ(r1.name, "robot1");                  // default name: "robot" + index
  EXPECT_NEAR(r1.start.yaw, -kPi / 2.0, 1e-12);  // 270 deg wraps to -90 deg
  EXPECT_DOUBLE_EQ(r1.config.body_radius, 0.11);  // its own override
  EXPECT_DOUBLE_EQ(r1.config.axle_length, 0.25);  // the rest from the top-level robot map
  EXPECT_DOUBLE_EQ(r1.config.max_wheel_speed, 0.5);
  EXPECT_DOUBLE_EQ(r1.noise.wheel_speed_std, 0.0);  // no noise unless asked for
  EXPECT_DOUBLE_EQ(r1.noise.pose_std, 0.0);
  EXPECT_EQ(r1.start_from.key, "robots[1].start");
  EXPECT_EQ(r1.goal_from.key, "robots[1].goal");
}

TEST(Scenario, DefaultsWhenKeysAreAbsent) {
  TempDir tmp;
  const fs::path file = tmp.write("minimal.yaml",
                                  "robots:\n"
                                  "  - start: {x: 1, y: 1}\n"
                                  "    goal: {x: 4, y: 4}\n");
  Scenario s;
  ASSERT_NO_THROW(s = load_scenario(file));
  const Scenario defaults;
  EXPECT_EQ(s.name, "minimal");  // the file's stem
  EXPECT_EQ(s.description, "");
  EXPECT_DOUBLE_EQ(s.dt, defaults.dt);
  EXPECT_DOUBLE_EQ(s.duration, defaults.duration);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_DOUBLE_EQ(s.world.arena.xmin, Arena{}.xmin);
  EXPECT_DOUBLE_EQ(s.world.arena.xmax, Arena{}.xmax);
  EXPECT_TRUE(s.world.arena.walls);
  EXPECT_TRUE(s.world.obstacles.empty());
  EXPECT_TRUE(s.world.moving.empty());
  EXPECT_TRUE(s.world.grids.empty());
  EXPECT_EQ(s.controller.kind, control::ControllerKind::Smc);
  EXPECT_DOUBLE_EQ(s.controller.velocity.v_max, control::ControllerParams{}.velocity.v_max);
  EXPECT_EQ(s.sensor.rays, RangeSensorParams{}.rays);
  EXPECT_DOUBLE_EQ(s.sensor.max_range, RangeSensorParams{}.max_range);
  ASSERT_EQ(s.robots.size(), 1u);
  EXPECT_EQ(s.robots[0].name, "robot0");
  EXPECT_DOUBLE_EQ(s.robots[0].start.yaw, 0.0);
  EXPECT_DOUBLE_EQ(s.robots[0].config.body_radius, control::RobotConfig{}.body_radius);
}

TEST(Scenario, SensorBearingsInDegrees) {
  TempDir tmp;
  const fs::path file = tmp.write("bearings.yaml", std::string(kArena) +
                                                       "sensor: {bearings_deg: [-90, 0, 45, 90], max_range: 2}\n" +
                                                       kOneRobot);
  const Scenario s = load_scenario(file);
  ASSERT_EQ(s.sensor.bearings.size(), 4u);
  EXPECT_NEAR(s.sensor.bearings[0], -kPi / 2.0, 1e-12);
  EXPECT_NEAR(s.sensor.bearings[1], 0.0, 1e-12);
  EXPECT_NEAR(s.sensor.bearings[2], kPi / 4.0, 1e-12);
  EXPECT_NEAR(s.sensor.bearings[3], kPi / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.sensor.max_range, 2.0);
}

TEST(Scenario, RosMapRelativeToTheScenarioFile) {
  TempDir tmp;
  // A 20 x 10 free map (254 = free) with one occupied pixel (0) at the image's top-left.
  {
    std::ofstream pgm(tmp.path() / "room.pgm", std::ios::binary);
    pgm << "P5\n20 10\n255\n";
    std::string px(200, static_cast<char>(254));
    px[0] = 0;
    pgm.write(px.data(), static_cast<std::streamsize>(px.size()));
  }
  tmp.write("room.yaml", "image: room.pgm\nresolution: 0.1\norigin: [1.0, 0.5, 0.0]\nnegate: 0\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const fs::path file = tmp.write("with_map.yaml", std::string(kArena) + "maps: [room.yaml]\n" + kOneRobot);
  Scenario s;
  ASSERT_NO_THROW(s = load_scenario(file));
  ASSERT_EQ(s.world.grids.size(), 1u);
  const core::OccupancyGrid& g = s.world.grids[0];
  EXPECT_EQ(g.width, 20);
  EXPECT_EQ(g.height, 10);
  EXPECT_DOUBLE_EQ(g.resolution, 0.1);
  EXPECT_DOUBLE_EQ(g.origin_x, 1.0);
  EXPECT_DOUBLE_EQ(g.origin_y, 0.5);
  EXPECT_TRUE(g.occupied(0, 9));  // the image's top row is the grid's highest row
  EXPECT_FALSE(g.occupied(1, 9));
}

TEST(Scenario, ValidateScenarioNamesCommandLineArguments) {
  TempDir tmp;
  const fs::path file = tmp.write("ok.yaml", std::string(kArena) + kOneRobot);
  Scenario s = load_scenario(file);
  ASSERT_NO_THROW(validate_scenario(s));
  s.robots[0].goal = {9.0, 1.0};
  s.robots[0].goal_from.argument = "--goal";
  try {
    validate_scenario(s);
    ADD_FAILURE() << "a goal outside the arena validated";
  } catch (const core::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("--goal"), std::string::npos) << msg;
    EXPECT_NE(msg.find("outside the arena"), std::string::npos) << msg;
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input: core::InputError naming the file, the key and the problem.

TEST(ScenarioErrors, UnknownKeyAtTopLevel) {
  TempDir tmp;
  const fs::path f = tmp.write("s.yaml", std::string(kArena) + "colour: red\n" + kOneRobot);
  expect_config_error(f, {"'colour'", "unknown key"});
}

TEST(ScenarioErrors, UnknownNestedKey) {
  TempDir tmp;
  const fs::path f = tmp.write("s.yaml", std::string(kArena) +
                                             "robots:\n"
                                             "  - start: {x: 0.5, y: 1.5, z: 0.1}\n"
                                             "    goal: {x: 3.5, y: 1.5}\n");
  expect_config_error(f, {"'robots[0].start.z'", "unknown key"});
}

TEST(ScenarioErrors, UnknownKeyInEveryMap) {
  TempDir tmp;
  struct Case {
    std::string yaml, key;
  };
  const std::vector<Case> cases = {
      {"arena: {xmin: 0, ymin: 0, xmax: 4, ymax: 3, zmax: 1}\n" + std::string(kOneRobot), "'arena.zmax'"},
      {std::string(kArena) + "obstacles: [{type: circle, x: 2, y: 2.5, radius: 0.1, colour: red}]\n" + kOneRobot,
       "'obstacles[0].colour'"},
      // A moving obstacle is placed by its path: x is not one of its keys.
      {std::string(kArena) + "moving_obstacles: [{type: circle, x: 1, path: [[2, 0.5], [2, 2.5]]}]\n" + kOneRobot,
       "'moving_obstacles[0].x'"},
      {std::string(kArena) + "sensor: {rays: 8, range: 1}\n" + kOneRobot, "'sensor.range'"},
      {std::string(kArena) + "controller: {type: smc, vmax: 0.2}\n" + kOneRobot, "'controller.vmax'"},
      {std::string(kArena) + "robot: {radius: 0.1}\n" + kOneRobot, "'robot.radius'"},
      {std::string(kArena) + kOneRobot + "    speed: 1\n", "'robots[0].speed'"},
      {std::string(kArena) + kOneRobot + "    noise: {slip: 0.1}\n", "'robots[0].noise.slip'"},
      {std::string(kArena) + kOneRobot + "    robot: {wheels: 2}\n", "'robots[0].robot.wheels'"},
      {std::string(kArena) +
           "robots:\n  - start: {x: 0.5, y: 1.5}\n    goal: {x: 3.5, y: 1.5, yaw_deg: 0}\n",
       "'robots[0].goal.yaw_deg'"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].key);
    std::string name = std::to_string(i);
    name += ".yaml";
    const fs::path f = tmp.write(name, cases[i].yaml);
    expect_config_error(f, {cases[i].key, "unknown key"});
  }
}

TEST(ScenarioErrors, StringForANumber) {
  TempDir tmp;
  const fs::path f1 = tmp.write("s1.yaml", std::string(kArena) + "dt: fast\n" + kOneRobot);
  expect_config_error(f1, {"'dt'", "must be a number", "fast"});
  const fs::path f2 = tmp.write("s2.yaml", std::string(kArena) +
                                               "robots:\n"
                                               "  - start: {x: a, y: 1.5}\n"
                                               "    goal: {x: 3.5, y: 1.5}\n");
  expect_config_error(f2, {"'robots[0].start.x'", "must be a number", "'a'"});
  // A list where a number belongs.
  const fs::path f3 = tmp.write("s3.yaml", std::string(kArena) + "duration: [1, 2]\n" + kOneRobot);
  expect_config_error(f3, {"'duration'", "must be a number"});
}

TEST(ScenarioErrors, NegativeSize) {
  TempDir tmp;
  const fs::path f = tmp.write("s.yaml", std::string(kArena) +
                                             "obstacles:\n"
                                             "  - {type: circle, x: 2, y: 2.5, radius: -1}\n" +
                                             kOneRobot);
  expect_config_error(f, {"'obstacles[0].radius'", "must be positive"});
  const fs::path f2 = tmp.write("s2.yaml", std::string(kArena) +
                                               "obstacles:\n"
                                               "  - {type: box, x: 2, y: 2.5, size_x: 0.2, size_y: 0}\n" +
                                               kOneRobot);
  expect_config_error(f2, {"'obstacles[0].size_y'", "must be positive"});
  const fs::path f3 = tmp.write("s3.yaml", std::string(kArena) + "robot: {body_radius: -0.1}\n" + kOneRobot);
  expect_config_error(f3, {"'robot.body_radius'", "must be positive"});
}

TEST(ScenarioErrors, NotANumber) {
  TempDir tmp;
  const fs::path f = tmp.write("s.yaml", std::string(kArena) +
                                             "obstacles:\n"
                                             "  - {type: circle, x: 2, y: 2.5, radius: .nan}\n" +
                                             kOneRobot);
  expect_config_error(f, {"'obstacles[0].radius'", "finite", ".nan"});
  const fs::path f2 = tmp.write("s2.yaml", std::string(kArena) +
                                               "robots:\n"
                                               "  - start: {x: 0.5, y: 1.5}\n"
                                               "    goal: {x: .nan, y: 1.5}\n");
  expect_config_error(f2, {"'robots[0].goal.x'", "finite"});
  const fs::path f3 = tmp.write("s3.yaml", std::string(kArena) + "dt: .inf\n" + kOneRobot);
  expect_config_error(f3, {"'dt'", "finite"});
}

// Limits that control::validate checks (across fields, or beyond what the reader checks) come back
// under the file's key, not the struct's field name.
TEST(ScenarioErrors, ControllerLimitsAreReportedUnderTheFileKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{v_max: 0.5}", "'controller.v_max'"},              // above the robot's max_wheel_speed 0.4
      {"{d_safe: 0.12}", "'controller.d_safe'"},           // not beyond body radius 0.1 + stop margin 0.05
      {"{side_hysteresis: 1}", "'controller.side_hysteresis'"},
      {"{gamma_max_deg: 95}", "'controller.gamma_max_deg'"},
      {"{obstacle_min_scale: 2}", "'controller.obstacle_min_scale'"},
      {"{escape_sweep_time: 0}", "'controller.escape_sweep_time'"},
      {"{ttc_horizon: 0}", "'controller.ttc_horizon'"},
      {"{escape_stall_time: 70}", "'controller.escape_stall_time'"},  // beyond the return test's 64 s trail
      {"{ttc_hysteresis_deg: -5}", "'controller.ttc_hysteresis_deg'"},
      {"{route_lookahead: 0}", "'controller.route_lookahead'"},
      {"{route_extent: 0.1}", "'controller.route_extent'"},  // under 4 cells of 0.05 m
      {"{route_cell: 0.001}", "'controller.route_extent'"},  // 16 m of 1 mm cells: over 4096 a side
  };
  TempDir tmp;
  for (const auto& [controller, key] : cases) {
    SCOPED_TRACE(controller);
    expect_config_error(tmp.write("s.yaml", std::string(kArena) + "controller: " + controller + "\n" + kOneRobot),
                        {key});
    const fs::path robots = tmp.write("robots.yaml", "controller: " + controller + "\nrobots:\n  - goal: {x: 1, y: 1}\n");
    try {
      (void)load_robots_yaml(robots);
      ADD_FAILURE() << "robots.yaml loaded";
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.file(), robots.string());
      EXPECT_EQ("'" + e.key() + "'", key);
    }
  }
}

// Robots placed where they cannot be: each case names the key and the problem.
TEST(ScenarioErrors, PlacementsAreRefusedWithTheirKey) {
  struct Case {
    const char* what;
    std::string body;  // after kArena
    const char* key;
    const char* problem;
  };
  const std::string start_goal = "robots:\n  - start: {x: 0.5, y: 1.5}\n    goal: ";
  const std::vector<Case> cases = {
      {"start inside a box",
       "obstacles:\n  - {type: box, x: 0.5, y: 1.5, size_x: 0.4, size_y: 0.4}\n" + std::string(kOneRobot),
       "'robots[0].start'", "overlaps an obstacle"},
      // Free centre, but the body (radius 0.1 m) reaches into a circle 0.05 m away.
      {"body reaches into a circle",
       "obstacles:\n  - {type: circle, x: 0.8, y: 1.5, radius: 0.25}\n" + std::string(kOneRobot), "'robots[0].start'",
       "overlaps"},
      {"goal outside the arena", start_goal + "{x: 4.5, y: 1.5}\n", "'robots[0].goal'", "outside the arena"},
      {"goal inside a circle", "obstacles:\n  - {type: circle, x: 3.5, y: 1.5, radius: 0.2}\n" + std::string(kOneRobot),
       "'robots[0].goal'", "inside an obstacle"},
      {"start outside the arena", "robots:\n  - start: {x: -0.5, y: 1.5}\n    goal: {x: 3.5, y: 1.5}\n",
       "'robots[0].start'", "outside the arena"},
      {"two robots on one start",
       "robots:\n  - {name: a, start: {x: 1, y: 1.5}, goal: {x: 3.5, y: 1.5}}\n"
       "  - {name: b, start: {x: 1.1, y: 1.5}, goal: {x: 3.5, y: 2.5}}\n",
       "'robots[1].start'", "overlaps the start of a"},
  };
  TempDir tmp;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    expect_config_error(tmp.write("s.yaml", std::string(kArena) + c.body), {c.key, c.problem});
  }
}

TEST(ScenarioErrors, MissingMapImage) {
  TempDir tmp;
  const fs::path map_yaml = tmp.write("room.yaml", "image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const fs::path f = tmp.write("s.yaml", std::string(kArena) + "maps: [room.yaml]\n" + kOneRobot);
  try {
    (void)load_scenario(f);
    ADD_FAILURE() << "a map whose image is missing loaded";
  } catch (const core::InputError& e) {
    const std::string msg = e.what();
    // The file in error is the map's YAML, its key is 'image'.
    EXPECT_NE(msg.find(map_yaml.filename().string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("'image'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("missing.pgm"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cannot read"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected core::InputError, got: " << e.what();
  }
}

TEST(ScenarioErrors, MissingMapYaml) {
  TempDir tmp;
  const fs::path f = tmp.write("s.yaml", std::string(kArena) + "maps: [nowhere.yaml]\n" + kOneRobot);
  expect_config_error(f, {"'maps[0]'", "nowhere.yaml", "does not exist"});
}

TEST(ScenarioErrors, BadMapKey) {
  TempDir tmp;
  tmp.write("room.yaml", "image: room.pgm\nresolution: -0.1\norigin: [0, 0, 0]\n");
  const fs::path f = tmp.write("s.yaml", std::string(kArena) + "maps: [room.yaml]\n" + kOneRobot);
  EXPECT_THROW((void)load_scenario(f), core::InputError);
}

TEST(ScenarioErrors, UnknownControllerType) {
  TempDir tmp;
  const fs::path f = tmp.write("s.yaml", std::string(kArena) + "controller: {type: pid}\n" + kOneRobot);
  expect_config_error(f, {"'controller.type'", "pid", "smc"});
}

TEST(ScenarioErrors, BadEnumerations) {
  TempDir tmp;
  const fs::path f1 = tmp.write("s1.yaml", std::string(kArena) +
                                               "obstacles: [{type: triangle, x: 2, y: 2.5}]\n" + kOneRobot);
  expect_config_error(f1, {"'obstacles[0].type'", "triangle"});
  const fs::path f2 = tmp.write("s2.yaml", std::string(kArena) +
                                               "moving_obstacles: [{type: circle, path: [[2, 0.5], [2, 2.5]], "
                                               "mode: zigzag}]\n" +
                                               kOneRobot);
  expect_config_error(f2, {"'moving_obstacles[0].mode'", "zigzag"});
  const fs::path f3 = tmp.write("s3.yaml", std::string(kArena) +
                                               "moving_obstacles: [{type: polygon, points: [[0, 0], [1, 0], [0, 1]], "
                                               "path: [[2, 0.5], [2, 2.5]]}]\n" +
                                               kOneRobot);
  expect_config_error(f3, {"'moving_obstacles[0].type'", "circle or a box"});
  const fs::path f4 = tmp.write("s4.yaml", std::string(kArena) + "controller: {weight: square}\n" + kOneRobot);
  expect_config_error(f4, {"'controller.weight'", "square"});
  const fs::path f5 = tmp.write("s5.yaml", "arena: {xmin: 0, ymin: 0, xmax: 4, ymax: 3, walls: maybe}\n" +
                                               std::string(kOneRobot));
  expect_config_error(f5, {"'arena.walls'", "true or false"});
}

TEST(ScenarioErrors, OutOfRange) {
  TempDir tmp;
  const fs::path f1 = tmp.write("s1.yaml", "arena: {xmin: 4, ymin: 0, xmax: 0, ymax: 3}\n" + std::string(kOneRobot));
  expect_config_error(f1, {"'arena.xmax'", "greater"});
  const fs::path f2 = tmp.write("s2.yaml", std::string(kArena) + "seed: 1.5\n" + kOneRobot);
  expect_config_error(f2, {"'seed'", "integer"});
  const fs::path f3 = tmp.write("s3.yaml", std::string(kArena) + "dt: 1\n" + kOneRobot);
  expect_config_error(f3, {"'dt'", "at most"});
  const fs::path f4 = tmp.write("s4.yaml", std::string(kArena) + "sensor: {dropout: 1.5}\n" + kOneRobot);
  expect_config_error(f4, {"sensor.dropout", "[0, 1]"});
  const fs::path f5 = tmp.write("s5.yaml", std::string(kArena) + "sensor: {rays: 0}\n" + kOneRobot);
  expect_config_error(f5, {"sensor.rays", "at least 1"});
  // v_max above what the wheels can do.
  const fs::path f6 = tmp.write("s6.yaml", std::string(kArena) + "controller: {v_max: 0.5}\n" +
                                               "robot: {max_wheel_speed: 0.4}\n" + kOneRobot);
  expect_config_error(f6, {"controller.v_max", "max_wheel_speed"});
  const fs::path f7 = tmp.write("s7.yaml", std::string(kArena) +
                                               "moving_obstacles: [{type: circle, path: [[2, 0.5]]}]\n" + kOneRobot);
  expect_config_error(f7, {"'moving_obstacles[0].path'", "at least 2"});
  const fs::path f8 = tmp.write("s8.yaml", std::string(kArena) +
                                               "obstacles: [{type: polygon, points: [[0, 0], [1, 0]]}]\n" + kOneRobot);
  expect_config_error(f8, {"'obstacles[0].points'", "at least 3"});
  const fs::path f9 = tmp.write("s9.yaml", std::string(kArena) +
                                               "obstacles: [{type: polygon, points: [[2, 2], [3, 2], [2.5]]}]\n" +
                                               kOneRobot);
  expect_config_error(f9, {"'obstacles[0].points[2]'", "[x, y]"});
  // As --seed: not negative. A duration shorter than one tick would run nothing.
  const fs::path f10 = tmp.write("s10.yaml", std::string(kArena) + "seed: -1\n" + kOneRobot);
  expect_config_error(f10, {"'seed'", "must not be negative"});
  const fs::path f11 = tmp.write("s11.yaml", std::string(kArena) + "dt: 0.1\nduration: 0.05\n" + kOneRobot);
  expect_config_error(f11, {"'duration'", "at least dt"});
  // yaml-cpp would read the first dt and drop the second.
  const fs::path f12 = tmp.write("s12.yaml", std::string(kArena) + "dt: 0.02\ndt: 0.1\n" + kOneRobot);
  expect_config_error(f12, {"'dt'", "given twice"});
  // Limits, before any work: ticks of a run, rays, a camera's pixels, render grid lines.
  const fs::path f13 = tmp.write("s13.yaml", std::string(kArena) + "dt: 1e-9\n" + kOneRobot);
  expect_config_error(f13, {"'duration'", "at most 1000000 ticks"});
  const fs::path f14 = tmp.write("s14.yaml", std::string(kArena) + "sensor: {rays: 2000000000}\n" + kOneRobot);
  expect_config_error(f14, {"sensor.rays", "at most 100000"});
  const fs::path f15 = tmp.write("s15.yaml", std::string(kArena) + "camera: {width: 100000}\n" + kOneRobot);
  expect_config_error(f15, {"'camera.width'", "16 to 16384 px"});
  const fs::path f16 = tmp.write("s16.yaml", std::string(kArena) + "camera: {width: 16000, height_px: 16000}\n" + kOneRobot);
  expect_config_error(f16, {"'camera.width'", "width x height_px is at most"});
  const fs::path f17 = tmp.write("s17.yaml", std::string(kArena) + "render: {grid_spacing: 1e-7}\n" + kOneRobot);
  expect_config_error(f17, {"render.grid_spacing", "at least 0.01 m"});
  // The format says simple: a bow-tie's edges cross, a flat polygon has no inside.
  const fs::path f18 = tmp.write("s18.yaml", std::string(kArena) +
                                                 "obstacles: [{type: polygon, points: [[2, 2], [3, 3], [3, 2], [2, 3]]}]\n" +
                                                 kOneRobot);
  expect_config_error(f18, {"obstacles[0]", "points", "simple polygon", "edge 0", "edge 2"});
  const fs::path f19 = tmp.write("s19.yaml", std::string(kArena) +
                                                 "obstacles: [{type: polygon, points: [[2, 2], [3, 2], [4, 2]]}]\n" +
                                                 kOneRobot);
  expect_config_error(f19, {"obstacles[0]", "points", "enclose an area"});
  // Coordinates far enough out to lose the precision of contact tests.
  const fs::path f20 = tmp.write("s20.yaml", "arena: {xmin: 0, ymin: 0, xmax: 1e300, ymax: 4}\n" + std::string(kOneRobot));
  expect_config_error(f20, {"'arena.xmax'", "within +-1e+06 m", "1e+300"});
  const fs::path f21 = tmp.write("s21.yaml", std::string(kArena) +
                                                 "obstacles: [{type: circle, x: 2e6, y: 0, radius: 1}]\n" + kOneRobot);
  expect_config_error(f21, {"obstacles[0]", "within +-1e+06 m"});
}

TEST(ScenarioErrors, InvalidYamlSyntax) {
  TempDir tmp;
  const fs::path f = tmp.write("s.yaml", "dt: 0.02\nrobots: [\n  - {start: {x: 1\n");
  expect_config_error(f, {"not valid YAML", "line"});
}

TEST(ScenarioErrors, NotAMap) {
  TempDir tmp;
  const fs::path f = tmp.write("s.yaml", "- 1\n- 2\n");
  expect_config_error(f, {"map"});
}

TEST(ScenarioErrors, MissingFile) {
  TempDir tmp;
  const fs::path f = tmp.path() / "does_not_exist.yaml";
  expect_config_error(f, {"no such file"});
  // A folder is not a scenario file either.
  expect_config_error(tmp.path(), {"cannot read"});
}

TEST(ScenarioErrors, RobotsEmptyOrMissing) {
  TempDir tmp;
  const fs::path f1 = tmp.write("s1.yaml", std::string(kArena) + "robots: []\n");
  expect_config_error(f1, {"'robots'", "non-empty"});
  const fs::path f2 = tmp.write("s2.yaml", std::string(kArena));
  expect_config_error(f2, {"'robots'", "required"});
  const fs::path f3 = tmp.write("s3.yaml", std::string(kArena) + "robots: {name: a}\n");
  expect_config_error(f3, {"'robots'", "list"});
  const fs::path f4 = tmp.write("s4.yaml", std::string(kArena) + "robots:\n  - goal: {x: 3.5, y: 1.5}\n");
  expect_config_error(f4, {"'robots[0].start'", "required"});
}

}  // namespace
}  // namespace smbc::sim

// robots.yaml (written for runs on recorded frames) reads back into the same parameters: the
// writer and the reader are one mapping. Every field, random values, awkward names.
TEST(RobotsYaml, EveryFieldReadsBackWithAwkwardNames) {
  using namespace smbc::sim;
  namespace control = smbc::control;
  const std::vector<std::string> names = {"agent #1: left",
                                          "  leading spaces",
                                          "quote \" and ' here",
                                          "ünïcødé ロボット",
                                          "~",
                                          "true",
                                          "- dash",
                                          "[x]",
                                          "{y}",
                                          "null",
                                          "",
                                          "two\nlines",
                                          "tab\there"};
  std::mt19937_64 rng(7);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  smbc::test::TempDir tmp;
  for (int trial = 0; trial < 20; ++trial) {
    Scenario s;
    s.name = names[static_cast<std::size_t>(trial) % names.size()];
    auto& c = s.controller;
    c.kind = std::array{control::ControllerKind::Smc, control::ControllerKind::PaperLiteral,
                        control::ControllerKind::PotentialField}[static_cast<std::size_t>(trial % 3)];
    c.k_rep = u(0.01, 5);
    c.goal_tolerance = u(0.01, 0.2);
    c.goal_mask = trial % 2 == 0;
    c.nearest_obstacle = trial % 3 == 1;
    c.nearest_fade = u(0, 0.5);
    // Named, so that a field added to a struct cannot shift the values onto its neighbours.
    c.governor = {.enabled = trial % 2 == 1, .margin = u(0, 0.1), .inner_margin = u(0, 0.01),
                  .latency = u(0, 0.2), .brake_share = u(0.1, 1.0)};
    c.escape = {.enabled = trial % 3 == 1, .stall_time = u(1, 30), .progress = u(0, 0.5), .sweep_time = u(1, 20),
                .leave_clear = u(0.1, 3), .leave_progress = u(0, 0.5), .return_radius = u(0, 1)};
    c.ttc = {.enabled = trial % 3 == 2, .horizon = u(0.5, 10), .pass_bias = u(0, 0.5), .hysteresis = u(0, 0.8),
             .margin = u(0, 0.2)};
    c.dtg.k_att = u(0.1, 3);
    c.dtg.d_r = u(0, 5);
    c.dtg.d_phi = u(0, 5);
    c.oa.d_r = u(0, 5);
    c.oa.d_phi = u(0, 5);
    c.oa.weight = trial % 2 ? control::WeightShape::Linear : control::WeightShape::Cosine;
    c.oa.side_hysteresis = u(0, 0.9);
    c.oa.stop_margin = u(0, 0.1);
    c.oa.gamma_max = u(0, 1.5);
    c.velocity.accel = u(0.1, 2);
    c.velocity.obstacle_min_scale = u(0.05, 1);
    c.motion.d_r = u(0, 10);
    c.motion.d_phi = u(0, 10);
    c.motion.lookahead = u(0.01, 0.5);
    c.motion.max_ref_error = u(0.01, 0.5);
    for (int k = 0; k < 1 + trial % 3; ++k) {
      RobotSpec r;
      r.name = names[static_cast<std::size_t>(trial + 3 * k + 1) % names.size()];
      r.goal = {u(-10, 10), u(-10, 10)};
      r.config.axle_length = u(0.05, 0.6);
      r.config.wheel_radius = u(0.01, 0.2);
      r.config.body_radius = u(0.1, 0.4);
      r.config.max_wheel_speed = u(0.5, 2);
      r.config.max_wheel_accel = u(0.5, 5);
      const auto& families = smbc::calibration::tag_families();
      r.look.tag.family = families[static_cast<std::size_t>(trial + k) % families.size()];
      r.look.tag.id = static_cast<int>(rng() % 20);
      r.look.tag.offset = {u(-0.02, 0.02), u(-0.02, 0.02)};
      r.look.tag.size = u(0.2, 0.4) * (r.config.body_radius - 0.03);
      r.look.tag.yaw = u(-3, 3);
      r.look.height = u(0.01, 0.3);
      r.look.colour = {std::floor(u(0, 255)), std::floor(u(0, 255)), std::floor(u(0, 255))};
      s.robots.push_back(r);
    }
    c.velocity.v_max = u(0.1, 0.5);
    c.oa.d_safe = 0.4 + c.oa.stop_margin + 0.01 + u(0, 1);

    s.sensor.rays = 1 + static_cast<int>(rng() % 100);
    s.sensor.fov = u(0.1, 6.28);
    s.sensor.max_range = u(0.1, 5);
    s.world.arena = {u(-3, 0), u(-3, 0), u(1, 4), u(1, 4), trial % 2 == 0};
    const fs::path f = tmp.write("robots" + std::to_string(trial) + ".yaml", robots_yaml(s));
    const RobotsFile back = load_robots_yaml(f);
    EXPECT_EQ(back.sensor.rays, s.sensor.rays);
    EXPECT_NEAR(back.sensor.fov, s.sensor.fov, 1e-14);
    EXPECT_EQ(back.sensor.max_range, s.sensor.max_range);
    ASSERT_TRUE(back.arena);
    EXPECT_EQ(back.arena->xmin, s.world.arena.xmin);
    EXPECT_EQ(back.arena->ymax, s.world.arena.ymax);
    EXPECT_EQ(back.arena->walls, s.world.arena.walls);
    EXPECT_FALSE(back.vision);
    const auto& b = back.controller;
    EXPECT_EQ(b.kind, c.kind);
    EXPECT_EQ(b.k_rep, c.k_rep);
    EXPECT_EQ(b.goal_tolerance, c.goal_tolerance);
    EXPECT_EQ(b.goal_mask, c.goal_mask);
    EXPECT_EQ(b.nearest_obstacle, c.nearest_obstacle);
    EXPECT_EQ(b.nearest_fade, c.nearest_fade);
    EXPECT_EQ(b.governor.enabled, c.governor.enabled);
    EXPECT_EQ(b.governor.margin, c.governor.margin);
    EXPECT_EQ(b.governor.inner_margin, c.governor.inner_margin);
    EXPECT_EQ(b.governor.latency, c.governor.latency);
    EXPECT_EQ(b.governor.brake_share, c.governor.brake_share);
    EXPECT_EQ(b.escape.enabled, c.escape.enabled);
    EXPECT_EQ(b.escape.stall_time, c.escape.stall_time);
    EXPECT_EQ(b.escape.progress, c.escape.progress);
    EXPECT_EQ(b.escape.sweep_time, c.escape.sweep_time);
    EXPECT_EQ(b.escape.leave_clear, c.escape.leave_clear);
    EXPECT_EQ(b.escape.leave_progress, c.escape.leave_progress);
    EXPECT_EQ(b.escape.return_radius, c.escape.return_radius);
    EXPECT_EQ(b.ttc.enabled, c.ttc.enabled);
    EXPECT_EQ(b.ttc.horizon, c.ttc.horizon);
    EXPECT_NEAR(b.ttc.pass_bias, c.ttc.pass_bias, 1e-14);  // written in degrees
    EXPECT_NEAR(b.ttc.hysteresis, c.ttc.hysteresis, 1e-14);
    EXPECT_EQ(b.ttc.margin, c.ttc.margin);
    EXPECT_EQ(b.dtg.k_att, c.dtg.k_att);
    EXPECT_EQ(b.dtg.d_r, c.dtg.d_r);
    EXPECT_EQ(b.dtg.d_phi, c.dtg.d_phi);
    EXPECT_EQ(b.oa.d_r, c.oa.d_r);
    EXPECT_EQ(b.oa.d_phi, c.oa.d_phi);
    EXPECT_EQ(b.oa.weight, c.oa.weight);
    EXPECT_EQ(b.oa.side_hysteresis, c.oa.side_hysteresis);
    EXPECT_EQ(b.oa.d_safe, c.oa.d_safe);
    EXPECT_EQ(b.oa.stop_margin, c.oa.stop_margin);
    EXPECT_NEAR(b.oa.gamma_max, c.oa.gamma_max, 1e-14);  // written in degrees
    EXPECT_EQ(b.velocity.v_max, c.velocity.v_max);
    EXPECT_EQ(b.velocity.accel, c.velocity.accel);
    EXPECT_EQ(b.velocity.obstacle_min_scale, c.velocity.obstacle_min_scale);
    EXPECT_EQ(b.motion.d_r, c.motion.d_r);
    EXPECT_EQ(b.motion.d_phi, c.motion.d_phi);
    EXPECT_EQ(b.motion.lookahead, c.motion.lookahead);
    EXPECT_EQ(b.motion.max_ref_error, c.motion.max_ref_error);
    ASSERT_EQ(back.robots.size(), s.robots.size());
    for (std::size_t k = 0; k < s.robots.size(); ++k) {
      const RobotSpec& w = s.robots[k];
      const RobotSpec& r = back.robots[k];
      EXPECT_EQ(r.name, w.name);
      EXPECT_EQ(r.goal, w.goal);
      EXPECT_EQ(r.config.axle_length, w.config.axle_length);
      EXPECT_EQ(r.config.wheel_radius, w.config.wheel_radius);
      EXPECT_EQ(r.config.body_radius, w.config.body_radius);
      EXPECT_EQ(r.config.max_wheel_speed, w.config.max_wheel_speed);
      EXPECT_EQ(r.config.max_wheel_accel, w.config.max_wheel_accel);
      EXPECT_EQ(r.look.tag.family, w.look.tag.family);
      EXPECT_EQ(r.look.tag.id, w.look.tag.id);
      EXPECT_EQ(r.look.tag.size, w.look.tag.size);
      EXPECT_EQ(r.look.tag.offset, w.look.tag.offset);
      EXPECT_NEAR(r.look.tag.yaw, w.look.tag.yaw, 1e-14);  // written in degrees
      EXPECT_EQ(r.look.height, w.look.height);
      EXPECT_EQ(r.look.colour, w.look.colour);
    }
  }
}

// A robots.yaml with a start (the simulator's) is refused: the file is not a scenario.
TEST(RobotsYaml, RefusesSimulatorKeys) {
  smbc::test::TempDir tmp;
  const std::filesystem::path f = tmp.write("r.yaml", "robots:\n  - goal: {x: 1, y: 1}\n    start: {x: 0, y: 0}\n");
  try {
    smbc::sim::load_robots_yaml(f);
    FAIL() << "accepted";
  } catch (const smbc::core::InputError& e) {
    EXPECT_EQ(e.file(), f.string());
    EXPECT_EQ(e.key(), "robots[0].start");
    EXPECT_EQ(e.problem(), "unknown key");
  }
}
