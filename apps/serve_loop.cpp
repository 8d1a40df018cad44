#include "serve_loop.hpp"

#include <cmath>
#include <thread>

#include "smbc/core/input_error.hpp"

namespace smbc::apps {

ServeLoop::ServeLoop(const sim::Scenario& sc, const ServeParams& params)
    : sc_(sc), params_(params), filming_(sc, params.fps), held_(sc.robots.size()) {
  const auto& k = filming_.camera().intrinsics();
  if (params.pipeline.rfind("appsrc", 0) != 0)
    core::fail_argument("--serve", "must be a GStreamer pipeline that starts with appsrc, got '" + params.pipeline + "'");
  if (!writer_.open(params.pipeline, cv::CAP_GSTREAMER, 0, params.fps, cv::Size(k.width, k.height), true))
    core::fail_argument("--serve", "GStreamer cannot open the pipeline '" + params.pipeline + "'");
  try {
    receiver_ = io::open_receiver(params.listen, "--listen");
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& e) {
    core::fail_argument("--listen", e.what());
  }
}

void ServeLoop::operator()(const sim::Simulation& sim, std::vector<sim::SourcedCommand>& out) {
  // Step 1: this tick runs at its time on the steady clock.
  if (!start_) start_ = Clock::now();
  std::this_thread::sleep_until(*start_ + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(sim.time())));
  // Step 2.
  filming_.frames_due(sim, [&](std::uint64_t, double, const cv::Mat& frame) { writer_.write(frame); });
  // Step 3.
  const auto now = Clock::now();
  for (io::RobotCommand& c : receiver_->poll()) {
    ++received_;
    for (std::size_t i = 0; i < sc_.robots.size(); ++i)
      if (sc_.robots[i].name == c.robot) held_[i] = Held{c, now};
  }
  out.assign(sc_.robots.size(), {});
  const auto timeout = std::chrono::duration<double>(params_.command_timeout);
  for (std::size_t i = 0; i < held_.size(); ++i) {
    if (!held_[i] || now - held_[i]->at > timeout) continue;
    const io::RobotCommand& c = held_[i]->command;
    if (std::isfinite(c.v_R) && std::isfinite(c.v_L)) out[i].wheels = {c.v_R, c.v_L};
    // Reached: the remote controller says so, and the truth agrees within the goal tolerance
    // plus what the camera's estimate may be off by.
    const double off = (sim.robots()[i].pose().position() - sc_.robots[i].goal).norm();
    out[i].trace.goal_reached = c.status == "at_goal" && off <= sc_.controller.goal_tolerance + kEstimateSlack;
  }
}

nlohmann::json ServeLoop::summary() const {
  return {{"frames", filming_.frames()},
          {"fps", params_.fps},
          {"pipeline", params_.pipeline},
          {"listen", params_.listen},
          {"commands_received", received_},
          {"bad_messages", receiver_->bad_messages()}};
}

}  // namespace smbc::apps
