// The `smbc run` path from a frame to its commands on the wire: a comparison program (both sides
// in one process, one run) rather than Google Benchmark, because it reports per-frame percentiles
// and its second part runs for minutes against a live source.
//
//   run_latency_bench [latency] [overload] [--rounds=N] [--seconds=S] [--robots=N]
//   (no part named: both; --rounds 6, --seconds 60, --robots 4 for the overload)
//
// 1. latency: vision_bench.cpp's scene (a 5 x 5 m arena with a disc and two boxes, robots on a
//    0.7 m lattice, the default straight-down camera, noise 2 grey levels), at 1280x720 and
//    1920x1080 with 1 and 4 robots. The robots drive circles of 0.1 m radius at 0.21 m/s, one lap
//    in 90 frames at 30 fps, so that the 90 rendered frames repeat without a jump and the regions
//    of interest follow the tags as in a run. One latency per frame, from the frame in memory to
//    its last datagram out: vision::Pipeline::process (robots_follow_commands = false: the
//    robots do not obey the commands, the trackers predict with their own motion), the commands
//    made as `smbc run` makes them, and sent by an io::SinkSet with one udp:// sink (io::to_json,
//    one send() per robot on a connected socket) to an io::UdpCommandReceiver bound on 127.0.0.1
//    in this process (drained after each frame, outside the timing). Baseline on the same frames:
//    calibration::TagDetector on the whole frame at quad_decimate 1 and 2 (the pipeline's
//    whole-frame decimation). The four configurations and their baselines run interleaved in
//    rounds (pipeline 300 frames, decimate 1 on 2 frames, decimate 2 on 5 frames per round and
//    configuration), so that the machine's drift falls on all of them alike.
// 2. overload: a GStreamer source `videotestsrc is-live=true ! ... 1280x720 ... ! appsink` through
//    io::parse_source, io::FrameSource and io::LiveFrames (the capture thread and one-frame slot
//    of `smbc run`). First the pipeline's rate on that source's frames is measured alone (frames
//    per second of process + commands + send over 600 frames, after 30); the source is then
//    reopened at F = ceil(2 x that rate) frames/s and run for --seconds. The test pattern has no tags: every
//    robot stays lost (zero commands), and the pipeline still runs the lost robots' whole-frame
//    search every roi.lost_search_every frames, obstacle segmentation and the grid every frame.
//    Latency = source.now() - frame.t once the commands are sent (frame.t: when the capture
//    thread got the frame from OpenCV), dropped frames (Frame::dropped), resident memory
//    (/proc/self/statm) and the load average at the start and every 10 s; the time from taking a
//    frame to sending its commands is split into frames searched whole and the others.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "smbc/calibration/tag_detector.hpp"
#include "smbc/core/stats.hpp"
#include "smbc/io/command.hpp"
#include "smbc/io/frame_source.hpp"
#include "smbc/io/receivers.hpp"
#include "smbc/io/sinks.hpp"
#include "apps/robot_commands.hpp"
#include "bench_scene.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/sim/scenario.hpp"
#include "smbc/vision/pipeline.hpp"

using namespace smbc;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

constexpr double kDt = 1.0 / 30.0;   // s, the rendered frames' interval
constexpr int kLap = 90;             // frames per lap of the circles
constexpr double kCircle = 0.1;      // m, radius of each robot's circle

// vision_bench.cpp's scene, without its frame.
struct Setup {
  sim::Scenario scenario;
  calibration::CameraModel camera;
  std::vector<vision::PipelineRobot> robots;
};

Setup setup(int w, int h, int robots) {
  sim::Scenario s = bench::scene_scenario();
  const std::vector<Eigen::Vector2d> spots = bench::robot_spots(robots);
  std::vector<vision::PipelineRobot> config;
  for (int i = 0; i < robots; ++i) {
    sim::RobotSpec spec;
    spec.name = "r" + std::to_string(i);
    spec.start = {spots[i].x(), spots[i].y(), 0.3 * i};  // the centre of its circle
    spec.goal = {4.5, 4.5};  // far from every circle: no robot is at its goal
    spec.look.tag.id = i;
    s.robots.push_back(spec);
    const auto& t = spec.look.tag;
    config.push_back({spec.name, {t.id, t.size, t.offset, t.yaw, spec.look.height}, spec.config, spec.goal});
  }
  const auto camera = sim::scenario_camera(s, cv::Size(w, h));
  return {s, camera, config};
}

// Frame k of the lap: robot i on its circle about its lattice spot, heading along it.
std::vector<sim::RobotState> states_at(const Setup& s, int k) {
  const double omega = 2.0 * M_PI / (kLap * kDt);
  std::vector<sim::RobotState> states;
  for (const auto& r : s.scenario.robots) {
    const double yaw = r.start.yaw + omega * k * kDt;
    const control::Pose2 pose{r.start.x + kCircle * std::sin(yaw), r.start.y - kCircle * std::cos(yaw), yaw};
    states.push_back({pose, {kCircle * omega, omega}, r.config.body_radius, r.look});
  }
  return states;
}

vision::PipelineParams params_for(bool follow, double nominal_dt) {
  vision::PipelineParams p;
  p.grid = {0.01, 0.0, 0.0, 5.0, 5.0};
  p.robots_follow_commands = follow;
  p.nominal_dt = nominal_dt;
  return p;
}


// The UDP link of `smbc run --send udp://127.0.0.1:PORT`, with its receiver in this process.
struct Link {
  io::UdpCommandReceiver receiver{"127.0.0.1", 0};
  io::SinkSet sinks{[](const std::string& line) { std::cerr << "run_latency_bench: " << line << "\n"; }};
  std::size_t sent = 0, received = 0;
  Link() { sinks.add(io::parse_sink("udp://127.0.0.1:" + std::to_string(receiver.port()))); }
  void send(const std::vector<io::RobotCommand>& cmds) {
    sinks.send(cmds);
    sent += cmds.size();
  }
  void drain() { received += receiver.poll().size(); }
};

double pct(const std::vector<double>& v, double q) { return core::percentile(v, q); }
double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

std::string fmt(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// ---- part 1 ----

struct Config {
  Config(int w_, int h_, int robots_) : w(w_), h(h_), robots(robots_), s(setup(w_, h_, robots_)) {}
  int w, h, robots;
  Setup s;
  std::vector<cv::Mat> frames;  // one lap
  std::unique_ptr<vision::Pipeline> pipeline;
  std::unique_ptr<Link> link;
  long k = 0;  // frames given to the pipeline
  std::vector<double> total, process, send, round_medians, dec1, dec2;
  double observed = 0.0, whole = 0.0, found1 = 0.0, found2 = 0.0;
  long base_frame = 0;
};

void latency(int rounds) {
  calibration::TagDetectorParams dp;
  dp.quad_decimate = 1.0;
  const calibration::TagDetector dec1(dp);
  dp.quad_decimate = vision::PipelineParams{}.detector.quad_decimate;  // the pipeline's whole frames: 2
  const calibration::TagDetector dec2(dp);
  std::vector<Config> configs;
  for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}})
    for (int n : {1, 4}) configs.emplace_back(w, h, n);
  for (auto& c : configs) {
    const sim::Renderer renderer(c.s.camera, c.s.scenario.render);
    for (int k = 0; k < kLap; ++k)
      c.frames.push_back(renderer.render(c.s.scenario.world, k * kDt, states_at(c.s, k), static_cast<std::uint64_t>(k)));
    c.pipeline = std::make_unique<vision::Pipeline>(c.s.camera, params_for(false, kDt), c.s.robots);
    c.link = std::make_unique<Link>();
    for (; c.k < 3; ++c.k) {  // past the first whole frames, as vision_bench.cpp
      const auto& out = c.pipeline->process(c.frames[c.k % kLap], c.k * kDt);
      c.link->send(apps::robot_commands(out, c.s.robots, c.k * kDt, false, false));
      c.link->drain();
    }
  }
  constexpr int kBlock = 300, kDec1 = 2, kDec2 = 5;
  for (int r = 0; r < rounds; ++r) {
    for (auto& c : configs) {
      std::vector<double> block;
      for (int i = 0; i < kBlock; ++i, ++c.k) {
        const cv::Mat& frame = c.frames[c.k % kLap];
        const double t = c.k * kDt;
        const auto t0 = Clock::now();
        const vision::FrameOutput& out = c.pipeline->process(frame, t);
        const auto t1 = Clock::now();
        c.link->send(apps::robot_commands(out, c.s.robots, t, false, false));
        const double total = ms_since(t0);
        const double process = std::chrono::duration<double, std::milli>(t1 - t0).count();
        c.link->drain();
        c.total.push_back(total);
        c.process.push_back(process);
        c.send.push_back(total - process);
        block.push_back(total);
        for (const auto& ro : out.robots) c.observed += ro.observed;
        c.whole += out.whole_frame;
      }
      c.round_medians.push_back(pct(block, 0.5));
      auto base = [&](const calibration::TagDetector& d, int n, std::vector<double>& times, double& found) {
        for (int i = 0; i < n; ++i) {
          const cv::Mat& frame = c.frames[(c.base_frame++ * 7) % kLap];
          const auto t0 = Clock::now();
          const auto dets = d.detect(frame);
          times.push_back(ms_since(t0));
          for (const auto& det : dets) found += det.id < c.robots;
        }
      };
      base(dec1, kDec1, c.dec1, c.found1);
      base(dec2, kDec2, c.dec2, c.found2);
    }
    std::cerr << "run_latency_bench: round " << r + 1 << " of " << rounds << "\n";
  }
  std::cout << "## latency: frame in memory to commands out (" << rounds << " rounds, " << kBlock
            << " pipeline frames, " << kDec1 << " + " << kDec2 << " baseline frames per round and configuration; ms)\n\n";
  std::cout << "| configuration | frames | median | p99 | max | mean | round medians | process median | commands + "
               "send median | found | whole frames | decimate 1 median (found) | decimate 2 median (found) | median / "
               "dec 1 | median / dec 2 |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (auto& c : configs) {
    const double n = static_cast<double>(c.total.size());
    const double med = pct(c.total, 0.5), d1 = pct(c.dec1, 0.5), d2 = pct(c.dec2, 0.5);
    const auto [lo, hi] = std::minmax_element(c.round_medians.begin(), c.round_medians.end());
    std::cout << "| " << c.w << "x" << c.h << ", " << c.robots << (c.robots == 1 ? " robot" : " robots") << " | "
              << c.total.size() << " | " << fmt(med) << " | " << fmt(pct(c.total, 0.99)) << " | "
              << fmt(pct(c.total, 1.0)) << " | " << fmt(mean(c.total)) << " | " << fmt(*lo) << "-" << fmt(*hi) << " | "
              << fmt(pct(c.process, 0.5)) << " | " << fmt(1000.0 * pct(c.send, 0.5), 1) << " us | "
              << fmt(c.observed / n) << "/" << c.robots << " | " << fmt(100.0 * c.whole / n, 1) << " % | " << fmt(d1)
              << " (" << fmt(c.found1 / static_cast<double>(c.dec1.size())) << ") | " << fmt(d2) << " ("
              << fmt(c.found2 / static_cast<double>(c.dec2.size())) << ") | " << fmt(med / d1, 3) << " | "
              << fmt(med / d2, 3) << " |\n";
    if (c.link->received != c.link->sent)
      std::cout << "  (" << c.w << "x" << c.h << "/" << c.robots << ": " << c.link->received << " of " << c.link->sent
                << " datagrams received)\n";
  }
  std::cout << "\n";
}

// ---- part 2 ----

double resident_mb() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// The 1-minute load average: how busy the shared machine was.
std::string load() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one;
}

std::string test_source(int fps) {
  return "videotestsrc is-live=true ! video/x-raw,width=1280,height=720,framerate=" + std::to_string(fps) +
         "/1 ! videoconvert ! video/x-raw,format=BGR ! appsink";
}

void overload(double seconds, int robots) {
  const Setup s = setup(1280, 720, robots);
  const io::CaptureParams cp;
  // The pipeline's rate alone, on the source's own frames.
  double rate = 0.0;
  std::vector<double> alone_whole, alone_windows;  // ms, frames searched whole or not
  {
    io::FrameSource source(io::parse_source(test_source(30), "--camera"), cp, "--camera");
    std::vector<cv::Mat> frames;
    io::Frame f;
    while (frames.size() < 10 && source.read(f)) frames.push_back(f.image.clone());
    vision::Pipeline pipeline(s.camera, params_for(true, kDt), s.robots);
    Link link;
    constexpr int kWarm = 30, kFrames = 600;
    Clock::time_point t0;
    for (int k = 0; k < kWarm + kFrames; ++k) {
      if (k == kWarm) t0 = Clock::now();
      const auto t1 = Clock::now();
      const auto& out = pipeline.process(frames[k % frames.size()], k * kDt);
      link.send(apps::robot_commands(out, s.robots, k * kDt, false, false));
      if (k >= kWarm) (out.whole_frame ? alone_whole : alone_windows).push_back(ms_since(t1));
      link.drain();
    }
    rate = kFrames / (ms_since(t0) / 1000.0);
  }
  const int fps = static_cast<int>(std::ceil(2.0 * rate));
  const double period_ms = 1000.0 / fps, pipeline_ms = 1000.0 / rate;
  std::cout << "## overload: " << robots << " robots, 1280x720, " << seconds << " s\n\n"
            << "pipeline alone: " << fmt(rate, 1) << " frames/s (" << fmt(pipeline_ms) << " ms a frame); offered at "
            << fps << " frames/s (period " << fmt(period_ms) << " ms); medians " << fmt(pct(alone_windows, 0.5))
            << " ms (" << alone_windows.size() << " frames not searched whole), " << fmt(pct(alone_whole, 0.5)) << " ms ("
            << alone_whole.size() << " searched whole)\nsource: " << test_source(fps) << "\n\n";

  const auto shared_source = std::make_shared<io::FrameSource>(io::parse_source(test_source(fps), "--camera"), cp, "--camera");
  io::FrameSource& source = *shared_source;
  vision::Pipeline pipeline(s.camera, params_for(true, 1.0 / fps), s.robots);
  Link link;
  // ms: latency; in the slot when taken; taken to sent, in all and for frames searched whole or not
  std::vector<double> all, window, ages, work, work_whole, work_windows;
  std::uint64_t dropped = 0, index = 0, watchdog = 0;
  const double rss_start = resident_mb();
  std::cout << "| at | frames processed | p50 | p99 | max | dropped so far | offered so far | resident | load |\n"
               "|---|---|---|---|---|---|---|---|---|\n"
            << "| start | | | | | | | " << fmt(rss_start, 1) << " MB | " << load() << " |\n";
  io::LiveFrames live(shared_source);
  const double start = source.now();
  double next_report = start + 10.0;
  io::Frame frame;
  auto report = [&](const std::string& at) {
    std::cout << "| " << at << " | " << window.size() << " | " << fmt(pct(window, 0.5)) << " | "
              << fmt(pct(window, 0.99)) << " | " << fmt(pct(window, 1.0)) << " | " << dropped << " | " << index + 1
              << " | " << fmt(resident_mb(), 1) << " MB | " << load() << " |" << std::endl;
    window.clear();
  };
  while (source.now() - start < seconds) {
    if (!live.take(frame, 0.5)) {
      if (live.ended()) break;
      ++watchdog;
      continue;
    }
    const double taken = source.now();
    const vision::FrameOutput& out = pipeline.process(frame.image, frame.t);
    link.send(apps::robot_commands(out, s.robots, frame.t, false, source.now() - frame.t > 0.25));
    const double sent = source.now();
    const double latency_ms = 1000.0 * (sent - frame.t);
    link.drain();
    ages.push_back(1000.0 * (taken - frame.t));
    work.push_back(1000.0 * (sent - taken));
    (out.whole_frame ? work_whole : work_windows).push_back(1000.0 * (sent - taken));
    all.push_back(latency_ms);
    window.push_back(latency_ms);
    dropped = frame.dropped;
    index = frame.index;
    if (source.now() >= next_report) {
      report(fmt(next_report - start, 0) + " s");
      next_report += 10.0;
    }
  }
  const double elapsed = source.now() - start;
  if (!window.empty()) report("end (" + fmt(elapsed, 1) + " s)");
  live.stop();
  const double rss_end = resident_mb();
  const double p50 = pct(all, 0.5), p99 = pct(all, 0.99), mx = pct(all, 1.0);
  const double given = static_cast<double>(index + 1);
  std::cout << "\nframes processed " << all.size() << " (" << fmt(static_cast<double>(all.size()) / elapsed, 1)
            << " frames/s), offered " << index + 1 << " (" << fmt(given / source.now(), 1) << " frames/s since opening, "
            << fps << " asked), dropped " << dropped << " (" << fmt(100.0 * static_cast<double>(dropped) / given, 1)
            << " %), watchdog timeouts " << watchdog << "; datagrams " << link.received << " of " << link.sent << "\n"
            << "latency p50 " << fmt(p50) << " ms, p99 " << fmt(p99) << " ms, max " << fmt(mx) << " ms = "
            << fmt(p50 / period_ms) << ", " << fmt(p99 / period_ms) << ", " << fmt(mx / period_ms)
            << " offered frame periods (" << fmt(period_ms) << " ms); " << fmt(p50 / pipeline_ms) << ", "
            << fmt(p99 / pipeline_ms) << ", " << fmt(mx / pipeline_ms) << " of the pipeline's own period ("
            << fmt(pipeline_ms) << " ms)\n"
            << "of which the frame's age when taken p50 " << fmt(pct(ages, 0.5)) << ", p99 " << fmt(pct(ages, 0.99))
            << ", max " << fmt(pct(ages, 1.0)) << " ms; taken to sent p50 " << fmt(pct(work, 0.5)) << ", p90 "
            << fmt(pct(work, 0.9)) << ", p99 " << fmt(pct(work, 0.99)) << ", max " << fmt(pct(work, 1.0))
            << " ms (medians " << fmt(pct(work_windows, 0.5)) << " ms for " << work_windows.size()
            << " frames not searched whole, " << fmt(pct(work_whole, 0.5)) << " ms for " << work_whole.size()
            << " searched whole)\n"
            << "p99 within two offered frame periods: " << (p99 <= 2.0 * period_ms ? "yes" : "NO") << "\n"
            << "resident memory " << fmt(rss_start, 1) << " MB at the start, " << fmt(rss_end, 1) << " MB at the end\n\n";
}

}  // namespace

int main(int argc, char** argv) {
  bool run_latency = false, run_overload = false;
  int rounds = 6, robots = 4;
  double seconds = 60.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "latency") run_latency = true;
    else if (a == "overload") run_overload = true;
    else if (a.rfind("--rounds=", 0) == 0) rounds = std::stoi(a.substr(9));
    else if (a.rfind("--seconds=", 0) == 0) seconds = std::stod(a.substr(10));
    else if (a.rfind("--robots=", 0) == 0) robots = std::stoi(a.substr(9));
    else {
      std::cerr << "usage: run_latency_bench [latency] [overload] [--rounds=N] [--seconds=S] [--robots=N]\n";
      return 2;
    }
  }
  if (!run_latency && !run_overload) run_latency = run_overload = true;
  if (rounds < 1 || robots < 1 || !(seconds > 0.0)) {
    std::cerr << "run_latency_bench: --rounds and --robots must be >= 1, --seconds > 0\n";
    return 2;
  }
  try {
    if (run_latency) latency(rounds);
    if (run_overload) overload(seconds, robots);
  } catch (const std::exception& e) {
    std::cerr << "run_latency_bench: " << e.what() << "\n";
    return 1;
  }
}
