// The vision: map onto the pipeline's parameters: every key read, unknown keys and bad values
// refused with the file and the key.
#include "smbc/vision/pipeline_config.hpp"

#include <gtest/gtest.h>

#include "smbc/core/input_error.hpp"

using namespace smbc;

namespace {

vision::PipelineParams read(const std::string& text) {
  vision::PipelineParams p;
  vision::read_pipeline_params(YAML::Load(text), "vision", "robots.yaml", p);
  return p;
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PipelineConfig, EveryKeyReachesItsField) {
  const auto p = read(
      "latency: 0.07\n"
      "walls: false\n"
      "scan_margin: 0.025\n"
      "tags: {family: tag25h9, quad_decimate: 3, max_hamming: 0, min_decision_margin: 45, max_edge_rms: 0.004,\n"
      "       refine: false, refine_iterations: 5, refine_max_shift: 0.25}\n"
      "roi: {enabled: false, full_frame_every: 12, lost_search_every: 4, margin: 0.05, pad_px: 2, quad_decimate: 1.5, upsample: 3}\n"
      "tracker: {sigma_xy: 0.003, sigma_yaw: 0.02, process_v: 0.1, process_omega: 0.5, gate_chi2: 9,\n"
      "          reinit_after: 5, lost_after: 0.8}\n"
      "obstacles: {open_px: 0, close_px: 3, min_area_px: 12,\n"
      "            classes: [{name: blue, height: 0.3, hsv_min: [100, 120, 40], hsv_max: [130, 255, 255]}]}\n"
      "grid: {resolution: 0.005}\n");
  EXPECT_EQ(p.latency, 0.07);
  EXPECT_FALSE(p.walls);
  EXPECT_EQ(p.scan_margin, 0.025);
  EXPECT_EQ(p.detector.family, "tag25h9");
  EXPECT_EQ(p.detector.quad_decimate, 3.0);
  EXPECT_EQ(p.tags.max_hamming, 0);
  EXPECT_EQ(p.detector.max_hamming, 0);  // the detector corrects no more bits than are accepted
  EXPECT_EQ(p.tags.min_decision_margin, 45.0);
  EXPECT_EQ(p.tags.max_edge_rms, 0.004);
  EXPECT_FALSE(p.refine.enabled);
  EXPECT_EQ(p.refine.max_iterations, 5);
  EXPECT_EQ(p.refine.max_shift, 0.25);
  EXPECT_FALSE(p.roi.enabled);
  EXPECT_EQ(p.roi.full_frame_every, 12);
  EXPECT_EQ(p.roi.lost_search_every, 4);
  EXPECT_EQ(p.roi.margin, 0.05);
  EXPECT_EQ(p.roi.pad_px, 2);
  EXPECT_EQ(p.roi.quad_decimate, 1.5);
  EXPECT_EQ(p.roi.upsample, 3);
  EXPECT_EQ(p.tracker.sigma_xy, 0.003);
  EXPECT_EQ(p.tracker.sigma_yaw, 0.02);
  EXPECT_EQ(p.tracker.process_v, 0.1);
  EXPECT_EQ(p.tracker.process_omega, 0.5);
  EXPECT_EQ(p.tracker.gate_chi2, 9.0);
  EXPECT_EQ(p.tracker.reinit_after, 5);
  EXPECT_EQ(p.tracker.lost_after, 0.8);
  EXPECT_EQ(p.obstacles.open_px, 0);
  EXPECT_EQ(p.obstacles.close_px, 3);
  EXPECT_EQ(p.obstacles.min_area_px, 12.0);
  ASSERT_EQ(p.obstacles.classes.size(), 1u);
  EXPECT_EQ(p.obstacles.classes[0].name, "blue");
  EXPECT_EQ(p.obstacles.classes[0].height, 0.3);
  EXPECT_EQ(p.obstacles.classes[0].hsv_min, (std::array<double, 3>{100, 120, 40}));
  EXPECT_EQ(p.obstacles.classes[0].hsv_max, (std::array<double, 3>{130, 255, 255}));
  EXPECT_EQ(p.grid.resolution, 0.005);
}

TEST(PipelineConfig, AnEmptyMapKeepsTheDefaults) {
  const auto p = read("{}");
  const vision::PipelineParams d;
  EXPECT_EQ(p.tags.min_decision_margin, d.tags.min_decision_margin);
  EXPECT_EQ(p.tracker.lost_after, d.tracker.lost_after);
  EXPECT_EQ(p.obstacles.classes.size(), d.obstacles.classes.size());
}

TEST(PipelineConfig, BadInputNamesTheFileAndTheKey) {
  EXPECT_EQ(error_of("tags: {max_hamming: 3}"), "robots.yaml: key 'vision.tags.max_hamming': must be 0, 1 or 2, got 3");
  EXPECT_EQ(error_of("tags: {family: tag99h99}").rfind("robots.yaml: key 'vision.tags.family': ", 0), 0u)
      << error_of("tags: {family: tag99h99}");
  EXPECT_EQ(error_of("tracker: {lost_after: -1}"), "robots.yaml: key 'vision.tracker.lost_after': must be positive, got -1");
  EXPECT_NE(error_of("roi: {margin: 0.1, speed: 3}").find("vision.roi"), std::string::npos);
  EXPECT_NE(error_of("roi: {margin: 0.1, speed: 3}").find("speed"), std::string::npos);
  EXPECT_EQ(error_of("obstacles: {classes: []}"), "robots.yaml: key 'vision.obstacles.classes': must be a non-empty list");
  EXPECT_EQ(error_of("obstacles: {classes: [{hsv_min: [1, 2]}]}"),
            "robots.yaml: key 'vision.obstacles.classes[0].hsv_min': must be a list of three numbers [H, S, V]");
  EXPECT_NE(error_of("obstacles: {classes: [{height: 0}]}").find("vision.obstacles.classes[0].height"), std::string::npos);
  EXPECT_NE(error_of("latency: 2").find("vision.latency"), std::string::npos);
}
