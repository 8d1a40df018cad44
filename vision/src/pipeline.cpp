#include "smbc/vision/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>

#include "smbc/core/angle.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/vision/range_scan.hpp"

namespace smbc::vision {

namespace {

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Step 1: the frame as 8-bit BGR and grey.
void normalise(const cv::Mat& frame, const calibration::Intrinsics& k, cv::Mat& bgr, cv::Mat& gray) {
  if (frame.empty()) core::fail_input("frame: the image is empty");
  if (frame.cols != k.width || frame.rows != k.height)
    core::fail_input("frame: the image is " + size_text(frame.cols, frame.rows) + " px but the calibration is for " +
                     size_text(k.width, k.height) + " px");
  cv::Mat eight;
  if (frame.depth() == CV_8U) {
    eight = frame;
  } else if (frame.depth() == CV_16U) {
    frame.convertTo(eight, CV_8U, 1.0 / 257.0);
  } else {
    core::fail_input("frame: expected 8 or 16 bits per channel");
  }
  switch (eight.channels()) {
    case 1:
      gray = eight;
      cv::cvtColor(eight, bgr, cv::COLOR_GRAY2BGR);
      break;
    case 3:
      bgr = eight;
      cv::cvtColor(eight, gray, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(eight, bgr, cv::COLOR_BGRA2BGR);
      cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
      break;
    default:
      core::fail_input("frame: expected 1, 3 or 4 channels, got " + std::to_string(eight.channels()));
  }
}

}  // namespace

void validate(const PipelineParams& p) {
  validate(p.tags);
  calibration::validate(p.refine);
  validate(p.roi);
  validate(p.obstacles);
  validate(p.grid);
  try {
    core::validate(p.sensor);
  } catch (const core::InputError& e) {
    throw e.prefixed("sensor.");
  }
  validate(p.tracker);
  if (!(p.scan_margin >= 0.0 && p.scan_margin < 1.0))
    throw core::InputError::quantity("scan_margin", "must be in [0, 1) m");
  if (!(p.latency >= 0.0 && p.latency < 1.0)) throw core::InputError::quantity("latency", "must be in [0, 1) s");
  if (!(p.nominal_dt > 0.0 && p.nominal_dt < 1.0)) throw core::InputError::quantity("nominal_dt", "must be in (0, 1) s");
}

Pipeline::Pipeline(const calibration::CameraModel& camera, const PipelineParams& params,
                   std::vector<PipelineRobot> robots)
    : camera_(camera), params_(params), robots_(std::move(robots)) {
  validate(params_);
  if (robots_.empty()) core::fail_input("the pipeline needs at least one robot");
  std::set<int> ids;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const auto& r = robots_[i];
    if (!ids.insert(r.tag.id).second)
      throw core::InputError::quantity("robots[" + std::to_string(i) + "].tag.id",
                                       "tag id " + std::to_string(r.tag.id) + " is already another robot's");
    control::validate(params_.controller, r.config);
    mounts_.push_back(r.tag);
    patterns_.push_back(calibration::tag_image(params_.detector.family, r.tag.id));
    trackers_.emplace_back(params_.tracker, r.config.axle_length);
    controllers_.emplace_back(params_.controller, r.config);
  }
  bearings_ = core::ray_bearings(params_.sensor);
  whole_detector_ = std::make_unique<calibration::TagDetector>(params_.detector);
  calibration::TagDetectorParams window = params_.detector;
  window.quad_decimate = params_.roi.quad_decimate;
  window_detector_ = std::make_unique<calibration::TagDetector>(window);
  sweep_overlap_px_ = sweep_overlap_px(camera_, mounts_, params_.roi);
  out_.robots.resize(robots_.size());
  last_seen_.resize(robots_.size());
  seen_before_.resize(robots_.size());
}

Pipeline::~Pipeline() = default;

void Pipeline::set_goal(std::size_t robot, const Eigen::Vector2d& goal) {
  robots_.at(robot).goal = goal;
  controllers_[robot].reset();
}

const FrameOutput& Pipeline::process(const cv::Mat& frame, double t) {
  if (!std::isfinite(t)) core::fail_input("frame time: must be finite");
  if (frames_ > 0 && t <= last_t_)
    core::fail_input("frame time: " + std::to_string(t) + " s is not after the previous frame's " +
                     std::to_string(last_t_) + " s");
  cv::Mat bgr, gray;
  normalise(frame, camera_.intrinsics(), bgr, gray);
  const double dt = frames_ > 0 ? t - last_t_ : params_.nominal_dt;
  out_.t = t;
  detect(gray, t);
  refine_corners(gray);
  observe(t);
  find_obstacles_in(bgr);
  control_robots(t, dt);
  ++frames_;
  last_t_ = t;
  return out_;
}

// Step 2.
void Pipeline::detect(const cv::Mat& gray, double t) {
  const std::size_t n = robots_.size();
  bool any_lost = false;
  out_.windows.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const auto predicted = trackers_[i].predict(t);
    if (!predicted) {
      any_lost = true;
      continue;
    }
    if (!params_.roi.enabled) continue;
    // A robot missed since it was last seen is at most twice its top speed times that long from
    // its prediction (both may have gone their fastest, in opposite directions): its window grows
    // so, instead of the whole frame being searched at a decimation its small tag may not survive.
    RoiParams roi = params_.roi;
    if (trackers_[i].status(t) != TrackStatus::Tracked && last_seen_[i])
      roi.margin += 2.0 * robots_[i].config.max_wheel_speed * (t - last_seen_[i]->t);
    const cv::Rect window = search_window(camera_, *predicted, mounts_[i], roi);
    // No window (its prediction left the image, or a grown corner would not project): the lost
    // robots' sweep looks for it.
    if (window.empty()) any_lost = true;
    out_.windows.push_back(window);
  }
  out_.windows = merge_windows(std::move(out_.windows));
  out_.detections = detect_in_windows(*window_detector_, gray, out_.windows, params_.roi.upsample);
  // Without regions of interest every frame is searched whole (at the windows' resolution every
  // lost_search_every frames while a robot is lost); with them only the first frame is, at the
  // windows' resolution, and otherwise the whole frame is swept, a band per frame.
  out_.whole_frame = !params_.roi.enabled || frames_ == 0;
  out_.bands.clear();
  const auto frame = static_cast<std::uint64_t>(frames_);
  if (out_.whole_frame) {
    const auto lost_every = static_cast<std::uint64_t>(params_.roi.lost_search_every);
    const bool fine = frames_ == 0 || (any_lost && frame % lost_every == 0);
    merge_detections(out_.detections, (fine ? window_detector_ : whole_detector_)->detect(gray));
    return;
  }
  const auto sweep = [&](int every, const calibration::TagDetector& detector) {
    const cv::Rect band = sweep_band(gray.size(), every, frame, sweep_overlap_px_);
    if (band.empty()) return;
    merge_detections(out_.detections, detect_in_windows(detector, gray, std::span(&band, 1)));
    out_.bands.push_back(band);
  };
  sweep(params_.roi.full_frame_every, *whole_detector_);
  if (any_lost) sweep(params_.roi.lost_search_every, *window_detector_);
}

// Step 3.
void Pipeline::refine_corners(const cv::Mat& gray) {
  if (!params_.refine.enabled) return;
  for (auto& d : out_.detections)
    for (std::size_t i = 0; i < mounts_.size(); ++i)
      if (mounts_[i].id == d.id) {
        calibration::refine_tag_corners(gray, patterns_[i], d.corners, params_.refine);
        break;
      }
}

void Pipeline::observe(double t) {
  const std::size_t n = robots_.size();
  out_.tags = observe_tags(out_.detections, camera_, mounts_, params_.tags);
  for (std::size_t i = 0; i < n; ++i) {
    const RobotObservation& o = out_.tags.robots[i];
    RobotOutput& r = out_.robots[i];
    r.duplicated = o.duplicated;
    r.observed = o.seen && trackers_[i].observe(t, o.pose);
    if (r.observed) {
      seen_before_[i] = last_seen_[i];
      last_seen_[i] = Seen{t, o.pose};
    }
    if (o.seen)
      r.observation = o.pose;
    else
      trackers_[i].miss(t);
    r.status = trackers_[i].status(t);
    const auto pose = trackers_[i].predict(t);
    r.pose = pose.value_or(control::Pose2{});
  }
}

// Step 4.
void Pipeline::find_obstacles_in(const cv::Mat& bgr) {
  ignore_ = cv::Mat::zeros(bgr.size(), CV_8UC1);
  for (std::size_t i = 0; i < robots_.size(); ++i)
    if (out_.robots[i].status != TrackStatus::Lost)
      mask_cylinder(ignore_, camera_, out_.robots[i].pose.position(), robots_[i].config.body_radius,
                    robots_[i].tag.height);
  const cv::Mat labels = classify_colours(bgr, params_.obstacles.classes);
  out_.obstacles = find_obstacles(labels, ignore_, camera_, params_.obstacles);
  out_.grid = obstacle_grid(out_.obstacles, params_.grid);
}

// Step 5.
void Pipeline::control_robots(double t, double dt) {
  const double t_cmd = t + params_.latency;
  const std::size_t n = robots_.size();
  // Each scan reads only the cells within reach of its robot (a cell beyond): no ray leaves that
  // window within max_range but through the grid's own edge, so walls read as in the whole grid.
  const control::Vec2 reach = control::Vec2::Constant(params_.sensor.max_range + params_.grid.resolution);
  for (std::size_t i = 0; i < n; ++i) {
    RobotOutput& r = out_.robots[i];
    const auto pose = trackers_[i].predict(t_cmd);
    r.command_pose = pose.value_or(control::Pose2{});
    if (pose) {
      core::crop(out_.grid, pose->position() - reach, pose->position() + reach, scan_grid_);
      movers_.clear();
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i || out_.robots[j].status == TrackStatus::Lost) continue;
        add_disc(scan_grid_, out_.robots[j].pose.position(), robots_[j].config.body_radius);
        // Its velocity from its last two tag observations: what the camera measured, not our command.
        control::Vec2 velocity = control::Vec2::Zero();
        if (seen_before_[j] && last_seen_[j]->t > seen_before_[j]->t)
          velocity = (last_seen_[j]->pose.position() - seen_before_[j]->pose.position()) /
                     (last_seen_[j]->t - seen_before_[j]->t);
        movers_.push_back({out_.robots[j].pose.position(), velocity, robots_[j].config.body_radius});
      }
      scan_grid(scan_grid_, params_.walls, *pose, bearings_, params_.sensor.max_range, r.scan);
      for (control::RangeReading& q : r.scan)
        if (q.hit) q.range = std::max(0.0, q.range - params_.scan_margin);
    } else {
      r.scan.clear();
      movers_.clear();
    }
    control::ControlInput in{t_cmd,   dt,          r.command_pose, pose.has_value(), robots_[i].goal,
                             r.scan,  std::nullopt, movers_};
    std::optional<control::WheelSpeeds> measured;
    if (!params_.robots_follow_commands && r.observed && seen_before_[i]) {
      measured = control::wheel_speeds_between(seen_before_[i]->pose, last_seen_[i]->pose,
                                               last_seen_[i]->t - seen_before_[i]->t, robots_[i].config);
      in.applied = measured;  // the recorded robot's own motion, not our last command
    }
    r.control = controllers_[i].step(in);
    if (params_.robots_follow_commands) {
      trackers_[i].command(t_cmd, r.control.wheels);
    } else if (measured) {
      trackers_[i].command(t, *measured);
    }
  }
}

}  // namespace smbc::vision
