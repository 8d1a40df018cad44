// A scenario: the world, the robots with their starts and goals, the controller, the sensor,
// the time step, the duration and the seed. Read from YAML (datasets/README.md gives the
// format); this file is the only place that maps scenario files onto the parameter structs.
#pragma once

#include <cstdint>
#include <filesystem>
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

// The parts of a scenario file's "controller" and "robot" maps, reusable by other configs.
control::ControllerParams read_controller_params(core::MapReader& r, control::ControllerParams base = {});
control::RobotConfig read_robot_config(core::MapReader& r, control::RobotConfig base = {});

// The robots and controller of a scenario without its world, in the scenario file's keys (what a
// run on recorded or live frames needs): every key read_controller_params and read_robot_config
// read, written back, so that the two stay one mapping.
std::string robots_yaml(const Scenario& s);

// What robots.yaml holds: the controller and, per robot, name, goal, robot config and look (the
// start and noise of RobotSpec are the simulator's and stay at their defaults).
struct RobotsFile {
  control::ControllerParams controller;
  std::vector<RobotSpec> robots;
};
// Reads robots.yaml as robots_yaml writes it; throws core::InputError with file, key and problem.
RobotsFile load_robots_yaml(const std::filesystem::path& file);

// Checks that depend on the whole scenario (starts free, goals inside the arena and free,
// limits consistent). Errors name RobotSpec::start_from / goal_from. Throws core::InputError.
void validate_scenario(const Scenario& s);

}  // namespace smbc::sim
