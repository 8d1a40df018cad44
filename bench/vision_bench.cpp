// The vision pipeline against bare detectors, on the same rendered frames.
//   1. A 5 x 5 m arena with a disc and two boxes, N robots (1, 4, 16, 32) on a lattice, filmed
//      straight down at 1280x720 or 1920x1080 by the default scenario camera (tags 12-20 px),
//      with the doors sample's noise; either as rendered (uncompressed, noisy) or after a round
//      trip through the H.264 encoder (what a recording gives; compression removes the noise).
//   2. BM_Pipeline: the whole per-frame pipeline in steady state (tags by regions of interest with
//      a whole frame every 30, obstacles, grid, scans, control for every robot), frame after frame.
//   3. BM_RoiDetect: the pipeline's tag stage alone (windows, a whole frame every 30).
//   4. BM_Detect: libapriltag on the whole frame at quad_decimate 1 or 2; BM_Aruco: OpenCV's aruco
//      with DICT_APRILTAG_36h11. Each reports `found`, the robots' tags found per frame.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <unistd.h>

#include "bench_scene.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/sim/scenario.hpp"
#include "smbc/vision/pipeline.hpp"

using namespace smbc;

namespace {

struct Scene {
  sim::Scenario scenario;
  calibration::CameraModel camera;
  std::vector<sim::RobotState> robots;
  cv::Mat frame;
};

// Step 1. range(0) x range(1): image size; robots; compressed (0/1).
Scene scene(int w, int h, int robots, bool compressed) {
  sim::Scenario s = bench::scene_scenario();
  const std::vector<Eigen::Vector2d> spots = bench::robot_spots(robots);
  std::vector<sim::RobotState> states;
  for (int i = 0; i < robots; ++i) {
    sim::RobotSpec spec;
    spec.name = "r" + std::to_string(i);
    spec.start = {spots[i].x(), spots[i].y(), 0.3 * i};
    spec.goal = {2.5, 0.3};
    spec.look.tag.id = i;
    s.robots.push_back(spec);
    states.push_back({spec.start, {0.0, 0.0}, spec.config.body_radius, spec.look});
  }
  const auto camera = sim::scenario_camera(s, cv::Size(w, h));
  cv::Mat frame = sim::Renderer(camera, s.render).render(s.world, 0.0, states, 0);
  if (compressed) {
    const std::string file = (std::filesystem::temp_directory_path() /
                              ("smbc_bench_" + std::to_string(::getpid()) + ".mp4")).string();
    {
      cv::VideoWriter out(file, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 30.0, frame.size());
      for (int k = 0; k < 3; ++k) out.write(frame);
    }
    cv::VideoCapture in(file, cv::CAP_FFMPEG);
    in.read(frame);
    std::filesystem::remove(file);
  }
  return {s, camera, states, frame};
}

Scene scene_of(const benchmark::State& state) {
  return scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), static_cast<int>(state.range(2)),
               state.range(3) != 0);
}

void pipeline(benchmark::State& state, bool refine) {
  const Scene s = scene_of(state);
  vision::PipelineParams p;
  p.refine.enabled = refine;
  p.grid = {0.01, 0.0, 0.0, 5.0, 5.0};
  std::vector<vision::PipelineRobot> robots;
  for (const auto& r : s.scenario.robots)
    robots.push_back({r.name, {r.look.tag.id, r.look.tag.size, r.look.tag.offset, r.look.tag.yaw, r.look.height},
                      r.config, r.goal});
  vision::Pipeline pipeline(s.camera, p, robots);
  double t = 0.0, found = 0.0;
  for (int k = 0; k < 3; ++k) pipeline.process(s.frame, t += 1.0 / 30.0);  // past the first whole frames
  for (auto _ : state) {
    const auto& out = pipeline.process(s.frame, t += 1.0 / 30.0);
    for (const auto& r : out.robots) found += r.observed;
  }
  state.counters["found"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
}

void BM_Pipeline(benchmark::State& state) { pipeline(state, true); }
// Without the corners' photometric refinement (calibration/tag_refine.hpp): its cost, in one run.
void BM_PipelineUnrefined(benchmark::State& state) { pipeline(state, false); }

// The tag stage of the pipeline alone: the robots' windows at full resolution, enlarged `upsample`
// times, and a whole frame at decimation 2 every 30 frames (its cost spread over them), then the
// robots' corners fitted (calibration/tag_refine.hpp), as the pipeline does while all are tracked.
void roi_detect(benchmark::State& state, int upsample) {
  const Scene s = scene_of(state);
  calibration::TagDetectorParams p;
  const calibration::TagDetector whole(p);
  p.quad_decimate = 1.0;
  const calibration::TagDetector windows(p);
  cv::Mat gray;
  cv::cvtColor(s.frame, gray, cv::COLOR_BGR2GRAY);
  std::vector<calibration::TagImage> patterns;  // by id: the robots' ids are 0 .. robots - 1
  for (int id = 0; id < state.range(2); ++id) patterns.push_back(calibration::tag_image(p.family, id));
  double found = 0.0;
  long frame = 0;
  for (auto _ : state) {
    std::vector<cv::Rect> rects;
    for (const auto& r : s.robots)
      rects.push_back(vision::search_window(s.camera, r.pose, {r.look.tag.id, r.look.tag.size, r.look.tag.offset,
                                                               r.look.tag.yaw, r.look.height}, {}));
    auto dets = vision::detect_in_windows(windows, gray, vision::merge_windows(std::move(rects)), upsample);
    if (frame++ % 30 == 0) vision::merge_detections(dets, whole.detect(gray));
    for (auto& d : dets)
      if (d.id < state.range(2)) {
        calibration::refine_tag_corners(gray, patterns[static_cast<std::size_t>(d.id)], d.corners);
        ++found;
      }
  }
  state.counters["found"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
}

void BM_RoiDetect(benchmark::State& state) { roi_detect(state, vision::RoiParams{}.upsample); }
// The windows' enlargement against none, in one run (the last argument).
void BM_RoiUpsample(benchmark::State& state) { roi_detect(state, static_cast<int>(state.range(4))); }

void BM_Detect(benchmark::State& state) {
  const Scene s = scene_of(state);
  calibration::TagDetectorParams p;
  p.quad_decimate = static_cast<double>(state.range(4));
  const calibration::TagDetector detector(p);
  double found = 0.0;
  for (auto _ : state)
    for (const auto& d : detector.detect(s.frame)) found += d.id < state.range(2);
  state.counters["found"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
}

void BM_Aruco(benchmark::State& state) {
  const Scene s = scene_of(state);
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  const auto params = cv::aruco::DetectorParameters::create();
  cv::Mat gray;
  cv::cvtColor(s.frame, gray, cv::COLOR_BGR2GRAY);
  double found = 0.0;
  for (auto _ : state) {
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(gray, dictionary, corners, ids, params);
    for (int id : ids) found += id < state.range(2);
  }
  state.counters["found"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
}

void sizes(benchmark::internal::Benchmark* b, bool decimations) {
  for (int c : {0, 1})
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}})
      for (int d : decimations ? std::vector<int>{1, 2} : std::vector<int>{0}) {
        if (decimations) b->Args({w, h, 4, c, d});
        else b->Args({w, h, 4, c});
      }
}

}  // namespace

BENCHMARK(BM_Pipeline)
    ->ArgNames({"w", "h", "robots", "h264"})
    ->Apply([](benchmark::internal::Benchmark* b) {
      sizes(b, false);
      for (int n : {1, 16, 32}) b->Args({1280, 720, n, 0});
    })
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelineUnrefined)
    ->ArgNames({"w", "h", "robots", "h264"})
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (int n : {1, 4, 16, 32}) b->Args({1280, 720, n, 0});
    })
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RoiDetect)
    ->ArgNames({"w", "h", "robots", "h264"})
    ->Apply([](benchmark::internal::Benchmark* b) { sizes(b, false); })
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RoiUpsample)
    ->ArgNames({"w", "h", "robots", "h264", "upsample"})
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (int c : {0, 1})
        for (int u : {1, 2, 3, 4}) b->Args({1280, 720, 4, c, u});
    })
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Detect)
    ->ArgNames({"w", "h", "robots", "h264", "decimate"})
    ->Apply([](benchmark::internal::Benchmark* b) { sizes(b, true); })
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Aruco)
    ->ArgNames({"w", "h", "robots", "h264"})
    ->Apply([](benchmark::internal::Benchmark* b) { sizes(b, false); })
    ->Unit(benchmark::kMillisecond);
