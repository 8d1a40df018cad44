// Camera in the loop (`smbc sim SCENARIO --camera`): the simulator's robots driven only by what
// the vision pipeline makes of rendered frames.
//   1. Frames at k / fps (sim/frame_clock.hpp), drawn by the scenario's camera after each tick
//      from the plants carried forward to the frame's time.
//   2. Each frame goes to the vision pipeline, timed at its mid-exposure (what a blurred frame
//      shows), with the scenario's robots (tag mounts from their looks), sensor layout, controller
//      and the obstacle colours of its world: nothing else of the simulator's truth.
//   3. The command of a frame takes effect at the first tick at or after its time plus the
//      latency; until then the previous one holds (zero before the first).
//   4. Scored against the truth at each frame's time: pose and yaw error of every robot the
//      pipeline does not call lost, detection of the tags fully in view (sim/visibility.hpp), and
//      the range error of the grid scan against the exact sensor, both cast from the true pose.
#pragma once

#include <deque>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "smbc/sim/frame_clock.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/sim/simulation.hpp"
#include "smbc/vision/pipeline.hpp"

namespace smbc::apps {

struct CameraLoopParams {
  double fps = 30.0;              // frames per second
  // s, from a frame's mid-exposure to its command at the robot; unset: the scenario's
  // vision.latency, else 0.03
  std::optional<double> latency;
};

// The pipeline's parameters for a scenario (step 2): its sensor layout, controller, arena (the
// grid's extent and walls) and obstacle colours, then its vision: map (vision/pipeline_config.hpp)
// over them, then the latency given. Throws core::InputError.
vision::PipelineParams pipeline_params(const sim::Scenario& sc, const CameraLoopParams& p);
// What every run of the pipeline takes from its robots' config: the robots' tag family (one for
// all), the sensor layout, the controller, and the arena as the grid's extent and walls; latency
// 0.03 s. Throws core::InputError.
vision::PipelineParams pipeline_params(const std::vector<sim::RobotSpec>& robots, const core::RayLayout& sensor,
                                       const control::ControllerParams& controller, const sim::Arena& arena);
std::vector<vision::PipelineRobot> pipeline_robots(const std::vector<sim::RobotSpec>& robots);
// One colour class per obstacle look of the world (missing looks take the defaults; the same look
// twice, one class): its hue +-10. Throws core::InputError for a look the camera cannot tell from
// the floor.
std::vector<vision::ColourClass> world_colour_classes(const sim::World& w);

// The scenario's camera filming a simulation: frames at k / fps (sim/frame_clock.hpp), each drawn
// after the tick before it from the plants carried forward to the frame's time (steps 1 of the
// camera loop and of the stand-in table, serve_loop.hpp).
class Filming {
 public:
  Filming(const sim::Scenario& sc, double fps);
  // Renders every frame due after the simulation's last tick and calls on_frame(k, tf, image).
  template <class F>
  void frames_due(const sim::Simulation& sim, F&& on_frame) {
    const sim::FrameClock clock{fps_, sc_.dt, sc_.duration};
    for (; sim::frame_due(clock, sim::frame_time(next_, fps_), sim.time()); ++next_) {
      const double tf = sim::frame_time(next_, fps_);
      sim::carry_forward(sim, tf - sim.time(), states_);
      on_frame(next_, tf, renderer_.render(sc_.world, tf, states_, next_));
    }
  }
  const calibration::CameraModel& camera() const { return camera_; }
  const std::vector<sim::RobotState>& states() const { return states_; }  // at the last frame
  std::uint64_t frames() const { return next_; }

 private:
  const sim::Scenario& sc_;
  double fps_;
  calibration::CameraModel camera_;
  sim::Renderer renderer_;
  std::vector<sim::RobotState> states_;
  std::uint64_t next_ = 0;
};

// One robot's estimate when a tick's command was chosen, for log.csv.
struct RobotEstimate {
  double t = 0.0;  // s, the frame's capture time
  vision::TrackStatus status = vision::TrackStatus::Lost;
  control::Pose2 pose;        // estimate at t
  double error_m = NAN;       // against the truth at t; NaN when lost
  double yaw_error_rad = NAN;
};

class CameraLoop {
 public:
  CameraLoop(const sim::Scenario& sc, const CameraLoopParams& params);

  // The simulation's command source (steps 1-3), to be given to Simulation::set_command_source.
  void operator()(const sim::Simulation& sim, std::vector<sim::SourcedCommand>& out);

  const std::vector<RobotEstimate>& estimates() const { return estimates_; }
  const calibration::CameraModel& camera() const { return filming_.camera(); }
  // pose_rmse_m, yaw_rmse_deg, detection_rate, range_error_p95_m, frames, and their counts.
  nlohmann::json summary() const;

 private:
  struct Pending {
    double effective = 0.0;  // s
    std::vector<sim::SourcedCommand> commands;
  };
  void process_frame(const sim::Simulation& sim, double tf, const cv::Mat& frame);

  sim::Scenario sc_;
  CameraLoopParams params_;
  Filming filming_;
  vision::Pipeline pipeline_;
  std::vector<double> bearings_;
  std::deque<Pending> pending_;
  std::vector<sim::SourcedCommand> in_force_;
  std::vector<RobotEstimate> estimates_;
  // Step 4.
  double sq_pos_ = 0.0, sq_yaw_ = 0.0;
  std::size_t estimated_ = 0, visible_ = 0, found_ = 0;
  std::vector<double> range_errors_;
};

}  // namespace smbc::apps
