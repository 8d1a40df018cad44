// Rendering a synthetic frame next to libapriltag detecting tags in the same frame (quad_decimate
// 2, one thread), at 1280x720 and 1920x1080: the target is that rendering is not slower
// than detection, so that a camera-in-the-loop run is not bound by the renderer.
#include <benchmark/benchmark.h>

#include "smbc/sim/renderer.hpp"
#include "smbc/sim/scenario.hpp"
#include "smbc/calibration/tag_detector.hpp"

using namespace smbc;

namespace {

struct Setup {
  sim::Scenario scenario;
  calibration::CameraModel camera;
  std::vector<sim::RobotState> robots;
};

Setup setup(int w, int h) {
  sim::Scenario s = sim::load_scenario(std::string(SMBC_SOURCE_DIR) + "/datasets/scenarios/crossing.yaml");
  calibration::CameraModel cam = sim::scenario_camera(s, cv::Size(w, h));
  std::vector<sim::RobotState> robots;
  for (const auto& r : s.robots) robots.push_back({r.start, {0.2, 0.5}, r.config.body_radius, r.look});
  return {s, cam, robots};
}

void BM_Render(benchmark::State& state) {
  const Setup s = setup(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const sim::Renderer renderer(s.camera, s.scenario.render);
  std::uint64_t frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(s.scenario.world, 0.0, s.robots, frame++));
}

void BM_DetectTags(benchmark::State& state) {
  const Setup s = setup(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const sim::Renderer renderer(s.camera, s.scenario.render);
  const cv::Mat frame = renderer.render(s.scenario.world, 0.0, s.robots, 0);
  calibration::TagDetectorParams p;
  p.quad_decimate = 2.0;
  p.threads = 1;
  const calibration::TagDetector detector(p);
  std::size_t found = 0;
  for (auto _ : state) found = detector.detect(frame).size();
  state.counters["tags_found"] = static_cast<double>(found);
}

}  // namespace

BENCHMARK(BM_Render)->Args({1280, 720})->Args({1920, 1080})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DetectTags)->Args({1280, 720})->Args({1920, 1080})->Unit(benchmark::kMillisecond);
