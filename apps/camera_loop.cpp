#include "camera_loop.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "smbc/core/angle.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/core/stats.hpp"
#include "smbc/sim/frame_clock.hpp"
#include "smbc/sim/range_sensor.hpp"
#include "smbc/sim/visibility.hpp"
#include "smbc/vision/pipeline_config.hpp"
#include "smbc/vision/range_scan.hpp"

namespace smbc::apps {

namespace {

// A colour class around a look's colour: its hue +-10 (OpenCV's 0..180), saturation from half
// its own, value from 15 % of its own (the renderer shades the sides down to 0.3 and lighting and
// vignetting take another 30 %).
vision::ColourClass colour_class(const sim::ObstacleLook& look, const std::string& what) {
  cv::Mat bgr(1, 1, CV_8UC3, cv::Scalar(look.colour[0], look.colour[1], look.colour[2])), hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const cv::Vec3b c = hsv.at<cv::Vec3b>(0, 0);
  if (c[1] < 80 || c[2] < 60)
    throw core::InputError::quantity(what, "an obstacle colour must be saturated and bright enough for the camera to "
                                           "tell it from the floor (HSV saturation >= 80, value >= 60)");
  vision::ColourClass k;
  k.name = what;
  k.height = look.height;
  k.hsv_min = {std::fmod(c[0] + 170.0, 180.0), 0.5 * c[1], 0.15 * c[2]};
  k.hsv_max = {std::fmod(c[0] + 10.0, 180.0), 255.0, 255.0};
  return k;
}

}  // namespace

std::vector<vision::ColourClass> world_colour_classes(const sim::World& w) {
  std::vector<std::pair<sim::ObstacleLook, std::string>> looks;
  auto add = [&](const std::vector<sim::ObstacleLook>& given, std::size_t count, const std::string& key) {
    for (std::size_t i = 0; i < count; ++i)
      looks.emplace_back(i < given.size() ? given[i] : sim::ObstacleLook{}, key + "[" + std::to_string(i) + "].look");
  };
  add(w.obstacle_looks, w.obstacles.size(), "obstacles");
  add(w.moving_looks, w.moving.size(), "moving");
  add(w.grid_looks, w.grids.size(), "maps");
  std::vector<vision::ColourClass> classes;
  for (std::size_t i = 0; i < looks.size(); ++i) {
    const auto& [look, key] = looks[i];
    const bool seen = std::any_of(looks.begin(), looks.begin() + static_cast<std::ptrdiff_t>(i), [&](const auto& o) {
      return o.first.colour == look.colour && o.first.height == look.height;
    });
    if (!seen) classes.push_back(colour_class(look, key));
  }
  return classes;
}

vision::PipelineParams pipeline_params(const std::vector<sim::RobotSpec>& robots, const core::RayLayout& sensor,
                                       const control::ControllerParams& controller, const sim::Arena& a) {
  vision::PipelineParams vp;
  vp.detector.family = robots.front().look.tag.family;
  for (const auto& r : robots)
    if (r.look.tag.family != vp.detector.family)
      core::fail_input("the camera finds one tag family at a time; the robots carry " + vp.detector.family + " and " +
                       r.look.tag.family);
  vp.sensor = sensor;
  vp.controller = controller;
  vp.latency = 0.03;
  vp.grid = {vp.grid.resolution, a.xmin, a.ymin, a.xmax, a.ymax};
  vp.walls = a.walls;
  return vp;
}

vision::PipelineParams pipeline_params(const sim::Scenario& sc, const CameraLoopParams& p) {
  vision::PipelineParams vp = pipeline_params(sc.robots, sc.sensor, sc.controller, sc.world.arena);
  vp.nominal_dt = 1.0 / p.fps;
  vp.obstacles.classes = world_colour_classes(sc.world);
  if (sc.vision) vision::read_pipeline_params(sc.vision, "vision", sc.source, vp);
  if (p.latency) vp.latency = *p.latency;
  return vp;
}

std::vector<vision::PipelineRobot> pipeline_robots(const std::vector<sim::RobotSpec>& robots) {
  std::vector<vision::PipelineRobot> out;
  for (const auto& r : robots) {
    const auto& t = r.look.tag;
    out.push_back({r.name, {t.id, t.size, t.offset, t.yaw, r.look.height}, r.config, r.goal});
  }
  return out;
}

Filming::Filming(const sim::Scenario& sc, double fps)
    : sc_(sc), fps_(fps), camera_(sim::scenario_camera(sc)), renderer_(camera_, sc.render), states_(sc.robots.size()) {
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    states_[i].radius = sc.robots[i].config.body_radius;
    states_[i].look = sc.robots[i].look;
  }
}

CameraLoop::CameraLoop(const sim::Scenario& sc, const CameraLoopParams& params)
    : sc_(sc),
      params_(params),
      filming_(sc_, params.fps),
      pipeline_(filming_.camera(), pipeline_params(sc, params), pipeline_robots(sc.robots)),
      bearings_(core::ray_bearings(sc.sensor)),
      in_force_(sc.robots.size()),
      estimates_(sc.robots.size()) {}

void CameraLoop::operator()(const sim::Simulation& sim, std::vector<sim::SourcedCommand>& out) {
  filming_.frames_due(sim, [&](std::uint64_t, double tf, const cv::Mat& frame) { process_frame(sim, tf, frame); });
  while (!pending_.empty() && pending_.front().effective <= sim.time() + 1e-9) {
    in_force_ = std::move(pending_.front().commands);
    pending_.pop_front();
  }
  out = in_force_;
}

void CameraLoop::process_frame(const sim::Simulation& sim, double tf, const cv::Mat& frame) {
  const std::vector<sim::RobotState>& states = filming_.states();
  const double t = tf - sc_.render.exposure / 2.0;  // mid-exposure
  const vision::FrameOutput& out = pipeline_.process(frame, t);

  const std::size_t n = states.size();
  std::vector<control::Pose2> truth(n);
  std::vector<sim::Circle> bodies(n);
  for (std::size_t i = 0; i < n; ++i) {
    truth[i] = sim::carried_pose(sim.robots()[i], t - sim.time());
    bodies[i] = {truth[i].position(), states[i].radius};
  }
  Pending p{t + pipeline_.params().latency, std::vector<sim::SourcedCommand>(n)};
  // The scenario's rays without its noise and dropout: the exact sensor draws no random number.
  sim::RangeSensorParams exact_sensor;
  static_cast<core::RayLayout&>(exact_sensor) = sc_.sensor;
  std::mt19937_64 unused_rng;
  std::vector<control::RangeReading> scan;
  for (std::size_t i = 0; i < n; ++i) {
    const vision::RobotOutput& r = out.robots[i];
    p.commands[i] = {r.control.wheels, r.control.trace};
    RobotEstimate& e = estimates_[i];
    e = {t, r.status, r.pose, NAN, NAN};
    if (sim.done(i)) continue;
    if (sim::tag_visible_fraction(filming_.camera(), sc_.world, tf, states, i) >= 1.0) {
      ++visible_;
      if (r.observed) ++found_;
    }
    if (r.status == vision::TrackStatus::Lost) continue;
    e.error_m = (r.pose.position() - truth[i].position()).norm();
    e.yaw_error_rad = core::wrap_angle(r.pose.yaw - truth[i].yaw);
    sq_pos_ += e.error_m * e.error_m;
    sq_yaw_ += e.yaw_error_rad * e.yaw_error_rad;
    ++estimated_;
    // The grid scan against the exact sensor, both from the true pose; other robots as the
    // pipeline sees them (discs at their estimates) and as they are.
    std::vector<sim::Circle> others;
    core::OccupancyGrid grid = out.grid;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) {
        others.push_back(bodies[j]);
        if (out.robots[j].status != vision::TrackStatus::Lost)
          vision::add_disc(grid, out.robots[j].pose.position(), states[j].radius);
      }
    const sim::WorldSnapshot world(sc_.world, t, others);
    const auto exact = sim::sense(world, truth[i], exact_sensor, unused_rng);
    vision::scan_grid(grid, pipeline_.params().walls, truth[i], bearings_, sc_.sensor.max_range, scan);
    for (std::size_t b = 0; b < scan.size(); ++b)
      if (exact[b].hit || scan[b].hit)
        range_errors_.push_back(std::abs((exact[b].hit ? exact[b].range : sc_.sensor.max_range) -
                                         (scan[b].hit ? scan[b].range : sc_.sensor.max_range)));
  }
  pending_.push_back(std::move(p));
}

nlohmann::json CameraLoop::summary() const {
  nlohmann::json j;
  const double nan = std::nan("");
  auto or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["frames"] = filming_.frames();
  j["fps"] = params_.fps;
  j["latency_s"] = pipeline_.params().latency;
  j["pose_rmse_m"] = or_null(estimated_ ? std::sqrt(sq_pos_ / estimated_) : nan);
  j["yaw_rmse_deg"] = or_null(estimated_ ? core::rad_to_deg(std::sqrt(sq_yaw_ / estimated_)) : nan);
  j["detection_rate"] = or_null(visible_ ? static_cast<double>(found_) / visible_ : nan);
  j["fully_visible_tags"] = visible_;
  j["range_error_p50_m"] = or_null(core::percentile(range_errors_, 0.5));
  j["range_error_p95_m"] = or_null(core::percentile(range_errors_, 0.95));
  j["range_readings"] = range_errors_.size();
  return j;
}

}  // namespace smbc::apps
