// The closed loop in the simulator, one tick for every robot:
//   1. Sense: the range sensor reads the world at time t; the other robots are obstacles.
//   2. Control: the controller turns pose, goal and ranges into wheel speeds and a trace.
//      With a command source (set_command_source), steps 1-2 are the source's: the app plugs in
//      the vision pipeline on rendered frames (camera in the loop) without sim linking vision.
//   3. Act: every plant integrates its command over dt (all robots move together).
//   4. Judge: a robot whose body touches an obstacle has collided and stops dead (a robot that has
//      arrived too, when it is hit where it stands); one whose controller says it has reached its
//      goal has arrived and stops; the run ends when all have stopped, or at the last whole tick
//      within the duration.
#pragma once

#include <functional>
#include <random>
#include <vector>

#include "smbc/control/controller.hpp"
#include "smbc/sim/diff_drive.hpp"
#include "smbc/sim/scenario.hpp"

namespace smbc::sim {

struct TickRecord {
  double t = 0.0;  // s, time of the observation the command was computed from
  std::size_t robot = 0;
  control::Pose2 pose;
  control::BodyVelocity velocity;  // applied during the previous period
  control::WheelSpeeds command;
  control::ControlTrace trace;
  double clearance = 0.0;  // m, body surface to the nearest obstacle
};

// What a command source gives each robot at a tick: the wheel speeds in force and the trace of
// the controller step that produced them (its goal_reached ends the robot's run).
struct SourcedCommand {
  control::WheelSpeeds wheels;
  control::ControlTrace trace;
};

class Simulation;
// Called once per tick, before any robot acts, with one entry per robot to fill.
using CommandSource = std::function<void(const Simulation&, std::vector<SourcedCommand>&)>;

struct RobotResult {
  bool reached = false;
  bool collided = false;
  double time_s = 0.0;         // s, until arrival, collision or the end of the run
  double path_length_m = 0.0;  // m
  double min_clearance_m = 0.0;
};

struct SimResult {
  std::vector<RobotResult> robots;
  double end_time = 0.0;  // s
  bool all_reached() const;
  bool any_collision() const;
};

class Simulation {
 public:
  explicit Simulation(const Scenario& scenario);

  // Runs to the end; `on_tick` (optional) sees every robot's record of every tick.
  SimResult run(const std::function<void(const TickRecord&)>& on_tick = {});

  // Replaces steps 1-2 from the next tick on; an empty source restores the simulator's own.
  void set_command_source(CommandSource source) { source_ = std::move(source); }

  // One tick for all robots; false when the run is over.
  bool step(const std::function<void(const TickRecord&)>& on_tick = {});

  double time() const { return t_; }
  bool done(std::size_t robot) const { return done_.at(robot); }
  const std::vector<DiffDrive>& robots() const { return plants_; }
  const SimResult& result() const { return result_; }
  const Scenario& scenario() const { return scenario_; }

 private:
  std::vector<Circle> others(std::size_t self) const;
  // The moving obstacles at t_ and the other robots, with their velocities, for robot `self`: what
  // the overhead camera sees (control::ControlInput::movers).
  void fill_movers(std::size_t self);

  Scenario scenario_;
  std::vector<DiffDrive> plants_;
  std::vector<control::Controller> controllers_;
  std::vector<bool> done_;
  std::vector<std::mt19937_64> rngs_;
  SimResult result_;
  std::vector<control::RangeReading> ranges_;
  std::vector<control::MovingDisc> movers_;
  std::vector<double> mover_reach_;  // per moving obstacle: radius of a disc about its centre that holds it
  CommandSource source_;
  std::vector<SourcedCommand> sourced_;
  double t_ = 0.0;
  long tick_ = 0;
};

}  // namespace smbc::sim
