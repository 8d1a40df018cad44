// A stand-in table for closed-loop tests of `smbc run` (`smbc sim SCENARIO --serve PIPELINE
// --listen URI`): the simulator plays the table, its camera and its robots, in real time.
//   1. The simulation is paced by the steady clock: tick k runs at k * dt after the first.
//   2. Frames at k / fps are drawn by the scenario's camera (Filming) and written to a GStreamer
//      pipeline that starts with appsrc (for example RTP/JPEG to a local UDP port), which
//      `smbc run --camera` reads back as a live source.
//   3. The robots are driven only by the commands received on the --listen link (UDP or MQTT,
//      io/receivers.hpp), by robot name: each applies the newest one it got; a robot that has had
//      none, or none for `command_timeout` s, stands still (what robot firmware does when the link
//      goes quiet). A robot has reached its goal when its command says at_goal and its true
//      position is within the controller's goal tolerance plus kEstimateSlack of the goal.
#pragma once

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "camera_loop.hpp"
#include "smbc/io/receivers.hpp"

namespace smbc::apps {

inline constexpr double kEstimateSlack = 0.02;  // m, the camera's pose error a remote controller may have

struct ServeParams {
  std::string pipeline;          // GStreamer, from appsrc
  std::string listen;            // udp://HOST:PORT or mqtt://HOST:PORT/TOPIC
  double fps = 30.0;             // frames per second
  double command_timeout = 0.5;  // s without a command after which a robot stops
};

class ServeLoop {
 public:
  // Throws core::InputError naming --serve or --listen when the pipeline or the link cannot be
  // opened.
  ServeLoop(const sim::Scenario& sc, const ServeParams& params);

  // The simulation's command source (steps 1-3).
  void operator()(const sim::Simulation& sim, std::vector<sim::SourcedCommand>& out);
  // frames, commands received, bad messages.
  nlohmann::json summary() const;
  const calibration::CameraModel& camera() const { return filming_.camera(); }

 private:
  using Clock = std::chrono::steady_clock;
  const sim::Scenario& sc_;
  ServeParams params_;
  Filming filming_;
  cv::VideoWriter writer_;
  std::unique_ptr<io::CommandReceiver> receiver_;
  struct Held {
    io::RobotCommand command;
    Clock::time_point at;
  };
  std::vector<std::optional<Held>> held_;  // per robot
  std::optional<Clock::time_point> start_;
  std::size_t received_ = 0;
};

}  // namespace smbc::apps
