// `smbc run`: a camera over a table (or its recording) to wheel commands. Per run:
//   1. Everything is read and checked before any output exists: the calibration, robots.yaml
//      (robots, controller, sensor layout, table, vision: map, each robot's serial link), the
//      --goal and --send arguments, and the source's first frame (its size must be the
//      calibration's).
//   2. Each frame goes through the vision pipeline. A recorded video is read in order, every frame
//      (timed by the file's timestamps; --realtime paces it at them); a live source is read by its
//      capture thread into a one-frame slot (io::LiveFrames), so the pipeline always takes the
//      newest frame and the others are counted as dropped.
//   3. Safety, per robot and frame: a lost robot, a robot at its goal, a frame older than
//      --stale-after when its command would leave (live), and every robot while stopped (space in
//      the window) get a zero command. A live source that gives no frame for --watchdog seconds
//      gets every robot a zero command, repeated until frames come back.
//   4. The commands go to every sink at once; a sink that fails is reported and retried and never
//      stops the others (io::SinkSet).
//   5. At the end of the input, on q, SIGINT or SIGTERM: every robot gets a zero command on every
//      sink, the sinks are flushed, and log.csv, summary.json and overlay.mp4 are committed
//      together (whole or not at all; summary.json says `interrupted`). Interrupted runs exit
//      128 + the signal.
#include "run_command.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/highgui.hpp>
#include <optional>
#include <regex>
#include <thread>
#include <unistd.h>

#include "arguments.hpp"
#include "camera_loop.hpp"
#include "frame_sink.hpp"
#include "video_arguments.hpp"
#include "interrupt.hpp"
#include "robot_commands.hpp"
#include "smbc/calibration/camera_model.hpp"
#include "smbc/core/atomic_file.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/core/progress.hpp"
#include "smbc/core/stats.hpp"
#include "smbc/io/frame_source.hpp"
#include "smbc/io/line_template.hpp"
#include "smbc/io/sinks.hpp"
#include "smbc/sim/scenario.hpp"
#include "smbc/vision/overlay.hpp"
#include "smbc/vision/pipeline_config.hpp"

namespace smbc::apps {

namespace fs = std::filesystem;

namespace {

struct RunOptions {
  std::string video, calib, config, out = "out/run";
  CameraArgs camera;
  std::vector<std::string> goals, sends;
  bool no_window = false, realtime = false, no_overlay = false;
  double stale_after = 0.25;  // s
  double watchdog = 0.5;      // s
  std::optional<double> latency;  // s; unset: robots.yaml's vision.latency live, 0 on video
};

// --goal NAME:x,y (NAME a robot's name, or its index in robots.yaml).
void apply_goal(const std::string& text, std::vector<sim::RobotSpec>& robots) {
  static const std::regex form(R"(([^:]+):([^,]+),(.+))");
  std::smatch m;
  double x = 0.0, y = 0.0;
  if (!std::regex_match(text, m, form) || !detail::parse_finite(m[2], x) || !detail::parse_finite(m[3], y))
    core::fail_argument("--goal", "expected NAME:x,y (metres), got '" + text + "'");
  const std::string name = m[1];
  for (auto& r : robots)
    if (r.name == name) {
      r.goal = {x, y};
      return;
    }
  std::string names;
  for (const auto& r : robots) names += (names.empty() ? "" : ", ") + r.name;
  core::fail_argument("--goal", "no robot named '" + name + "' in the config (robots: " + names + ")");
}

// The floor the camera sees (the image's corners on z = 0): the grid's extent when robots.yaml
// names no arena. No walls then: a camera does not see where a table ends.
sim::Arena camera_footprint(const calibration::CameraModel& cam) {
  const auto& k = cam.intrinsics();
  sim::Arena a{1e9, 1e9, -1e9, -1e9, false};
  for (const Eigen::Vector2d& px : {Eigen::Vector2d(0, 0), Eigen::Vector2d(k.width, 0), Eigen::Vector2d(0, k.height),
                                   Eigen::Vector2d(k.width, k.height)}) {
    const auto p = cam.backproject(px, 0.0);
    if (!p) core::fail_input("the camera sees the horizon: give robots.yaml an arena: {xmin, ymin, xmax, ymax}");
    a.xmin = std::min(a.xmin, p->x());
    a.ymin = std::min(a.ymin, p->y());
    a.xmax = std::max(a.xmax, p->x());
    a.ymax = std::max(a.ymax, p->y());
  }
  return a;
}

const char* kLogHeader =
    "frame,t,robot,status,observed,x,y,yaw,command,v,omega,v_R,v_L,v_ref,phi_ref,dphi_oa,dphi_dtg,A,B,f_obs,"
    "min_range,latency_ms,goal_x,goal_y\n";

std::string number(double v) { return std::isfinite(v) ? core::format_exact(v) : (std::isnan(v) ? "" : "inf"); }

struct RobotTally {
  std::uint64_t observed = 0, tracked = 0, predicted = 0, lost = 0;
  bool at_goal = false;
};

class Run {
 public:
  explicit Run(const RunOptions& o) : o_(o) {}
  void run();

 private:
  void load();
  void open_sinks();
  std::string loop(FrameSink* overlay);
  std::vector<io::RobotCommand> zeros(double t, const std::string& status) const;
  void log_frame(const io::Frame& frame, const vision::FrameOutput& out, const std::vector<io::RobotCommand>& cmds,
                 double latency_ms);
  void window(const cv::Mat& shown);

  RunOptions o_;
  std::optional<calibration::CameraModel> camera_;
  sim::RobotsFile config_;
  vision::PipelineParams params_;
  std::vector<vision::PipelineRobot> robots_;
  std::vector<io::SinkSpec> sink_specs_;
  std::map<std::string, io::LineTemplate> templates_;  // by robot name
  std::unique_ptr<io::SinkSet> sinks_;
  std::shared_ptr<io::FrameSource> source_;  // shared with the capture thread (live)
  std::unique_ptr<vision::Pipeline> pipeline_;
  std::unique_ptr<vision::Overlay> overlay_;
  std::ostringstream log_;
  std::vector<RobotTally> tally_;
  std::vector<double> latencies_ms_;
  std::uint64_t frames_ = 0, dropped_ = 0, watchdog_stops_ = 0;
  double last_t_ = 0.0;  // s, the last frame's time
  bool stopped_ = false, quit_ = false, show_ = false, window_made_ = false;
  int selected_ = 0;
  std::optional<cv::Point> click_;  // set by the window's mouse callback, in the loop's thread
};

void Run::load() {
  camera_.emplace(calibration::load_camera_yaml(o_.calib));
  config_ = sim::load_robots_yaml(o_.config);
  for (const auto& g : o_.goals) apply_goal(g, config_.robots);
  const sim::Arena arena = config_.arena ? *config_.arena : camera_footprint(*camera_);
  params_ = pipeline_params(config_.robots, config_.sensor, config_.controller, arena);
  if (config_.vision) vision::read_pipeline_params(config_.vision, "vision", o_.config, params_);
  // A recording's robots never got these commands: the trackers predict with the robots' own
  // motion, and nothing leaves late, so each command is for the pose at its frame's time.
  // (Predicted ahead, the motion controller would see the robot run ahead of its reference, frame
  // after frame, and saturate backwards: the robot never answers.)
  params_.robots_follow_commands = o_.video.empty();
  if (o_.latency) params_.latency = *o_.latency;
  else if (!o_.video.empty()) params_.latency = 0.0;
  robots_ = pipeline_robots(config_.robots);

  for (std::size_t i = 0; i < config_.robots.size(); ++i)
    if (config_.links[i])
      templates_[config_.robots[i].name] =
          io::read_line_template(config_.links[i], core::index_key("robots", i) + ".link", o_.config);
  for (const auto& uri : o_.sends) sink_specs_.push_back(io::parse_sink(uri));

  const std::string arg = o_.video.empty() ? "--camera" : "--video";
  source_ = o_.video.empty() ? open_camera(o_.camera)
                             : std::make_unique<io::FrameSource>(io::parse_source(o_.video, arg), io::CaptureParams{}, arg);
  const auto& k = camera_->intrinsics();
  if (source_->frame_size() != cv::Size(k.width, k.height))
    core::fail_argument(arg, "frames are " + std::to_string(source_->frame_size().width) + "x" +
                                 std::to_string(source_->frame_size().height) + " but the calibration " + o_.calib +
                                 " is for " + std::to_string(k.width) + "x" + std::to_string(k.height));
  params_.nominal_dt = 1.0 / (source_->fps() > 0.0 ? source_->fps() : 30.0);
  try {
    pipeline_ = std::make_unique<vision::Pipeline>(*camera_, params_, robots_);
  } catch (const core::InputError& e) {  // a robot's entry: robots.yaml's key
    throw e.located(o_.config);
  }
  overlay_ = std::make_unique<vision::Overlay>(*camera_, robots_, params_.sensor);
  tally_.assign(robots_.size(), {});
}

// After the output folder is made, so that a run refused for its --out leaves no sink's file
// behind; a sink refused here (a CSV file that cannot be written, a serial path that is not a
// terminal) takes the new folder with it.
void Run::open_sinks() {
  sinks_ = std::make_unique<io::SinkSet>([](const std::string& line) { std::cerr << "smbc run: " << line << "\n"; });
  for (const auto& spec : sink_specs_) sinks_->add(spec, templates_);
}

std::vector<io::RobotCommand> Run::zeros(double t, const std::string& status) const {
  std::vector<io::RobotCommand> z;
  for (const auto& r : robots_) z.push_back({r.name, r.tag.id, t, 0, 0, 0, 0, 0, 0, status});
  return z;
}

void Run::log_frame(const io::Frame& frame, const vision::FrameOutput& out, const std::vector<io::RobotCommand>& cmds,
                    double latency_ms) {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const auto& r = out.robots[i];
    const auto& tr = r.control.trace;
    const bool lost = r.status == vision::TrackStatus::Lost;
    const double nan = std::nan("");
    log_ << frames_ << ',' << number(frame.t) << ',' << robots_[i].name << ',' << vision::to_string(r.status) << ','
         << (r.observed ? 1 : 0) << ',' << number(lost ? nan : r.pose.x) << ',' << number(lost ? nan : r.pose.y) << ','
         << number(lost ? nan : r.pose.yaw) << ',' << cmds[i].status << ',' << number(cmds[i].v) << ','
         << number(cmds[i].omega) << ',' << number(cmds[i].v_R) << ',' << number(cmds[i].v_L) << ','
         << number(tr.v_ref) << ',' << number(tr.phi_ref) << ',' << number(tr.dphi_oa) << ',' << number(tr.dphi_dtg)
         << ',' << number(tr.a) << ',' << number(tr.b) << ',' << number(tr.f_obs) << ',' << number(tr.min_range) << ','
         << number(latency_ms) << ',' << number(pipeline_->robots()[i].goal.x()) << ','
         << number(pipeline_->robots()[i].goal.y()) << '\n';
    auto& t = tally_[i];
    t.observed += r.observed ? 1 : 0;
    t.tracked += r.status == vision::TrackStatus::Tracked ? 1 : 0;
    t.predicted += r.status == vision::TrackStatus::Predicted ? 1 : 0;
    t.lost += lost ? 1 : 0;
    t.at_goal = cmds[i].status == "at_goal";
  }
}

// The live window: number keys select a robot, a click sets its goal (on the floor), space stops
// and resumes all, q quits. No toolbar (GUI_NORMAL): the image is the whole window, so a click's
// window position is its pixel.
void Run::window(const cv::Mat& shown) {
  static constexpr const char* kName = "smbc run";
  if (!window_made_) {
    cv::namedWindow(kName, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
    cv::setMouseCallback(
        kName,
        [](int event, int x, int y, int, void* self) {
          if (event == cv::EVENT_LBUTTONDOWN) static_cast<Run*>(self)->click_ = cv::Point(x, y);
        },
        this);
    window_made_ = true;
  }
  cv::imshow(kName, shown);
  const int key = cv::waitKey(1);
  if (key == 'q' || key == 27) quit_ = true;
  if (key == ' ') stopped_ = !stopped_;
  if (key >= '1' && key <= '9' && static_cast<std::size_t>(key - '1') < robots_.size()) selected_ = key - '1';
  if (click_) {
    if (const auto p = camera_->backproject(Eigen::Vector2d(click_->x, click_->y), 0.0)) {
      pipeline_->set_goal(static_cast<std::size_t>(selected_), p->head<2>());
      overlay_->set_goal(static_cast<std::size_t>(selected_), p->head<2>());
    }
    click_.reset();
  }
}

// Steps 2-4, until the end of the input, q or a signal; returns which.
std::string Run::loop(FrameSink* overlay) {
  std::optional<io::LiveFrames> live;
  if (source_->live()) live.emplace(source_);
  std::optional<core::Progress> progress;
  if (!live && source_->frame_count() > 0)
    progress.emplace("run " + fs::path(o_.video).filename().string(), source_->frame_count(), "frames");
  const double started = io::steady_seconds();
  io::Frame frame;
  while (true) {
    if (InterruptGuard::signal()) return "interrupted";
    if (quit_) return "quit";
    if (live) {
      if (!live->take(frame, o_.watchdog)) {
        if (live->ended()) return "source_ended";
        ++watchdog_stops_;
        sinks_->send(zeros(last_t_, "no_frames"));
        continue;
      }
    } else if (!source_->read(frame)) {
      return "end_of_input";
    }
    const double arrival = io::steady_seconds();
    if (o_.realtime && !live) {
      const double wait = frame.t - (arrival - started);
      if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    }
    const vision::FrameOutput& out = pipeline_->process(frame.image, frame.t);
    const bool stale = source_->live() && source_->now() - frame.t > o_.stale_after;
    const auto cmds = robot_commands(out, robots_, frame.t, stopped_, stale);
    sinks_->send(cmds);
    // From capture (live: the grab; a file: the frame's decoding) to the commands sent.
    const double latency_ms = 1000.0 * (live ? source_->now() - frame.t : io::steady_seconds() - arrival);
    latencies_ms_.push_back(latency_ms);
    dropped_ = frame.dropped;
    log_frame(frame, out, cmds, latency_ms);
    if (overlay || show_) {
      cv::Mat shown = frame.image.clone();
      overlay_->draw(shown, out, selected_);
      if (overlay) overlay->write(shown, frames_);
      if (show_) window(shown);
    }
    ++frames_;
    last_t_ = frame.t;
    if (progress) progress->update(std::min<std::uint64_t>(frames_, source_->frame_count()));
  }
}

void Run::run() {
  load();
  const fs::path dir = o_.out;
  const bool existed = fs::exists(dir);
  core::check_output_targets(dir, o_.no_overlay ? std::vector<std::string>{"log.csv", "summary.json"}
                                                : std::vector<std::string>{"log.csv", "summary.json", "overlay.mp4"});
  core::make_output_dir(dir);
  try {
    open_sinks();
  } catch (...) {
    std::error_code ec;
    if (!existed) fs::remove_all(dir, ec);  // made by this run: nothing of the user's is in it
    throw;
  }
  core::AtomicFile log(dir / "log.csv"), summary(dir / "summary.json");
  const auto& k = camera_->intrinsics();
  std::optional<FrameSink> overlay;
  if (!o_.no_overlay)
    overlay.emplace(dir, "overlay", "mp4", source_->fps() > 0.0 ? source_->fps() : 30.0, cv::Size(k.width, k.height));
  show_ = source_->live() && !o_.no_window && std::getenv("DISPLAY") != nullptr;
  log_ << kLogHeader;
  const double started = io::steady_seconds();
  InterruptGuard guard;
  // A closed stdout (jsonl:- into a pipe that ended) is the sink's failure, reported; not a kill.
  std::signal(SIGPIPE, SIG_IGN);
  std::string end;
  try {
    end = loop(overlay ? &*overlay : nullptr);
  } catch (...) {
    sinks_->send(zeros(last_t_, "stopped"));  // step 5 even for a frame that could not be used
    sinks_->flush();
    throw;
  }
  sinks_->send(zeros(last_t_, "stopped"));
  sinks_->flush();

  nlohmann::ordered_json j;
  j["source"] = o_.video.empty() ? o_.camera.source : o_.video;
  j["live"] = source_->live();
  j["calibration"] = o_.calib;
  j["config"] = o_.config;
  j["end"] = end;
  j["interrupted"] = end == "interrupted";
  j["frames"] = frames_;
  j["dropped_frames"] = dropped_;
  j["watchdog_stops"] = watchdog_stops_;
  j["duration_s"] = io::steady_seconds() - started;
  auto ms = [&](double q) {
    const double v = core::percentile(latencies_ms_, q);
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  };
  j["latency_ms"] = {{"p50", ms(0.5)}, {"p95", ms(0.95)}, {"p99", ms(0.99)}, {"max", ms(1.0)}};
  j["robots"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const auto& t = tally_[i];
    j["robots"].push_back({{"name", robots_[i].name},
                           {"tag_id", robots_[i].tag.id},
                           {"detection_rate", frames_ ? static_cast<double>(t.observed) / frames_ : 0.0},
                           {"tracked_frames", t.tracked},
                           {"predicted_frames", t.predicted},
                           {"lost_frames", t.lost},
                           {"at_goal", t.at_goal},
                           {"goal", {pipeline_->robots()[i].goal.x(), pipeline_->robots()[i].goal.y()}}});
  }
  j["sinks"] = o_.sends;
  j["sinks_failing_at_end"] = sinks_->failing();
  log.stream() << log_.str();
  summary.stream() << j.dump(2) << "\n";
  core::AtomicFile::commit_all({&log, &summary});
  if (overlay) overlay->commit();
  std::cerr << "smbc run: " << frames_ << " frames (" << dropped_ << " dropped), " << end << "; wrote "
            << (dir / "log.csv").string() << ", summary.json" << (overlay ? ", overlay.mp4" : "") << "\n";
  if (end == "interrupted") throw Interrupted(InterruptGuard::signal());
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Recorded video or a live camera through the vision pipeline to wheel commands");
  CLI::Option_group* src = run->add_option_group("source", "Where the frames come from");
  src->add_option("--video", o->video, "Video file (frames timed by its timestamps)")->check(CLI::ExistingFile);
  add_camera_options(run, src, o->camera, "Live source");
  src->require_option(1);
  run->add_option("--calib", o->calib, "Calibration with the floor pose (smbc calibrate floor)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--config", o->config, "robots.yaml: robots, controller, sensor, table, vision:, serial links")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--goal", o->goals, "NAME:x,y, a robot's goal (m), over the config's; repeatable");
  run->add_option("--out", o->out, "Folder for log.csv, summary.json, overlay.mp4")->capture_default_str();
  run->add_option("--send", o->sends,
                  "Command sink, repeatable: csv:FILE, jsonl:- | jsonl:FILE, udp://HOST:PORT, "
                  "serial:///dev/ttyUSB0?baud=115200, mqtt://HOST:PORT/TOPIC");
  run->add_option("--latency", o->latency,
                  "Frame capture to command at the robot (s); default: vision.latency live, 0 on a video")
      ->check(number_in(0.0, 10.0));
  run->add_flag("--no-window", o->no_window, "Live: no window");
  run->add_flag("--no-overlay", o->no_overlay, "No overlay.mp4 (drawing and encoding it costs frames on a slow machine)");
  run->add_flag("--realtime", o->realtime, "Video: pace the frames at their timestamps");
  run->add_option("--stale-after", o->stale_after, "Live: zero a command whose frame is older than this (s)")
      ->check(positive_number())
      ->capture_default_str();
  run->add_option("--watchdog", o->watchdog, "Live: zero every robot after this long without a frame (s)")
      ->check(positive_number())
      ->capture_default_str();
  run->callback([o] { Run(*o).run(); });
}

}  // namespace smbc::apps
