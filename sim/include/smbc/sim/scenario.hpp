// A scenario: the world, the robots with their starts and goals, the controller, the sensor,
// the time step, the duration and the seed. Read from YAML (datasets/README.md gives the
// format); this file is the only place that maps scenario files onto the parameter structs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/control/controller.hpp"
#include "smbc/sim/diff_drive.hpp"
#include "smbc/sim/range_sensor.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/sim/world.hpp"
#include "smbc/core/yaml_reader.hpp"

namespace smbc::sim {

// Limits checked before any work: the ticks of one run (duration / dt), and a scenario camera's
// image (each side, and in all).
inline constexpr double kMaxTicks = 1e6;
inline constexpr int kMaxImageSide = 16384;
inline constexpr double kMaxImagePixels = 40e6;

struct RobotSpec {
  std::string name;
  control::Pose2 start;
  control::Vec2 goal = control::Vec2::Zero();
  control::RobotConfig config;
  DiffDriveNoise noise;
  RobotLook look;  // for the synthetic camera; the tag id defaults to the robot's index
  // Where start and goal came from, for error messages: a key path of the scenario file such as
  // "robots[0].start", or a command-line argument such as "--start" that replaced it.
  struct Origin {
    std::string key;
    std::string argument;
  };
  Origin start_from;
  Origin goal_from;
};

struct Scenario {
  std::string name;
  std::string description;
  double dt = 0.02;        // s, control and simulation period
  double duration = 60.0;  // s, the run stops here if a robot is still on its way
  std::uint64_t seed = 1;  // seeds sensor and plant noise
  World world;
  control::ControllerParams controller;
  RangeSensorParams sensor;
  std::vector<RobotSpec> robots;
  // The synthetic overhead camera (smbc synth): a calibration file, or a rig; without either, a
  // straight-down rig over the arena's centre, high enough to see all of it with a 70 degree lens.
  std::string camera_file;
  std::optional<calibration::OverheadRig> camera_rig;
  RenderParams render;
  // The vision: map as written, for the camera in the loop: vision::read_pipeline_params reads it
  // (sim does not link vision). Null when the file has none.
  YAML::Node vision;
  std::string source;  // the file it was read from, for error messages
};

// The camera of a scenario (see Scenario::camera_file); `size`, when given, replaces the image size
// of a rig (not of a calibration file: its intrinsics belong to its size). Throws core::InputError.
calibration::CameraModel scenario_camera(const Scenario& s, std::optional<cv::Size> size = std::nullopt);

// Reads and validates a scenario file; throws core::InputError with file, key and problem.
Scenario load_scenario(const std::filesystem::path& file);

// The parts of a scenario file's maps reusable by other configs: "controller", "robot", "arena"
// (over `a`) and "sensor" (over `s`; its noise keys only when `noise`).
Arena read_arena(const YAML::Node& node, const std::string& file, Arena a = {});
RangeSensorParams read_sensor(const YAML::Node& node, const std::string& file, bool noise, RangeSensorParams s = {});
control::ControllerParams read_controller_params(core::MapReader& r, control::ControllerParams base = {});
control::RobotConfig read_robot_config(core::MapReader& r, control::RobotConfig base = {});

// The robots, controller, sensor layout and arena of a scenario without its obstacles, in the
// scenario file's keys (what a run on recorded or live frames needs): every key
// read_controller_params and read_robot_config read, written back, so that the two stay one
// mapping. `vision`, when given, is written as the file's vision: map.
std::string robots_yaml(const Scenario& s, const YAML::Node& vision = {});

// What robots.yaml holds: the controller, the range sensor's layout, the table (the obstacle
// grid's extent; unset: what the camera sees), and per robot name, goal, robot config and look (the
// start and noise of RobotSpec are the simulator's and stay at their defaults). The maps read by
// other modules are kept as written: `vision:` (vision::read_pipeline_params) and each robot's
// `link:` (its serial line template, io::read_line_template); sim links neither.
struct RobotsFile {
  control::ControllerParams controller;
  core::RayLayout sensor;
  std::optional<Arena> arena;
  std::vector<RobotSpec> robots;
  YAML::Node vision;
  std::vector<YAML::Node> links;  // per robot; null when it has none
};
// Reads robots.yaml as robots_yaml writes it; throws core::InputError with file, key and problem.
RobotsFile load_robots_yaml(const std::filesystem::path& file);

// A file of `controller:` and `robot:` maps (both optional, in the scenario file's keys) read over
// `controller` and `robot`, which are then validated together: a benchmark's tuning. Throws
// core::InputError with file, key and problem.
void read_tuning_file(const std::filesystem::path& file, control::ControllerParams& controller,
                      control::RobotConfig& robot);

// Checks that depend on the whole scenario (starts free, goals inside the arena and free,
// limits consistent). Errors name RobotSpec::start_from / goal_from. Throws core::InputError.
void validate_scenario(const Scenario& s);

}  // namespace smbc::sim
