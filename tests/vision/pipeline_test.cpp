// The pipeline on rendered frames: poses within a millimetre, statuses through occlusion and loss,
// zero commands when lost, obstacles in the grid, and bad frames refused.
#include "smbc/vision/pipeline.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "smbc/core/angle.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/sim/scenario.hpp"
#include "test_support.hpp"
#include "two_robot_table.hpp"

using namespace smbc;
using Eigen::Vector2d;

namespace {

// Both robots heading for (1.8, 0.3), 0.6 m apart.
struct Bench : test::TwoRobotTable {
  Bench() : TwoRobotTable(0.6, {Vector2d(1.8, 0.3), Vector2d(1.8, 0.3)}) {}
};

}  // namespace

TEST(Pipeline, TracksRobotsThatFollowItsCommandsToAMillimetre) {
  Bench b;
  vision::Pipeline p(b.camera, b.params(), b.config);
  const double dt = 1.0 / 30.0;
  for (int k = 0; k < 10; ++k) {
    const auto& out = p.process(b.frame(k * dt, k), k * dt);
    ASSERT_EQ(out.robots.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      const auto& r = out.robots[i];
      EXPECT_EQ(r.status, vision::TrackStatus::Tracked) << "frame " << k << " robot " << i;
      EXPECT_LT((r.pose.position() - b.robots[i].pose.position()).norm(), 1e-3) << "frame " << k;
      EXPECT_LT(std::abs(core::wrap_angle(r.pose.yaw - b.robots[i].pose.yaw)), core::deg_to_rad(0.5));
      EXPECT_FALSE(r.scan.empty());
    }
    // After the first frame, while both are tracked, the windows and one band of the periodic
    // sweep are searched, never the whole frame.
    if (k > 0) {
      EXPECT_FALSE(out.whole_frame) << k;
      EXPECT_FALSE(out.windows.empty());
      ASSERT_LE(out.bands.size(), 1u);
      for (const auto& band : out.bands) EXPECT_LT(band.area(), b.camera.intrinsics().width * b.camera.intrinsics().height / 4);
    }
    for (std::size_t i = 0; i < 2; ++i)
      b.robots[i].velocity = control::body_velocity(out.robots[i].control.wheels, b.config[i].config.axle_length);
    b.advance(dt);
  }
}

TEST(Pipeline, ARobotThatIgnoresItsCommandsIsStillFollowedWithinMillimetres) {
  // Pushed along at 0.2 m/s while its commands say otherwise (up to 0.4 m/s on a wheel): the
  // tracker's prediction is off by up to 2 cm a frame, and the observation pulls it back.
  Bench b;
  vision::Pipeline p(b.camera, b.params(), b.config);
  const double dt = 1.0 / 30.0;
  for (int k = 0; k < 10; ++k) {
    const auto& out = p.process(b.frame(k * dt, k), k * dt);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(out.robots[i].status, vision::TrackStatus::Tracked);
      EXPECT_LT((out.robots[i].pose.position() - b.robots[i].pose.position()).norm(), 3e-3) << k;
    }
    b.advance(dt);
  }
}

TEST(Pipeline, TheBoxIsInTheGridAndTheRobotsAreNot) {
  Bench b;
  vision::Pipeline p(b.camera, b.params(), b.config);
  const auto& out = p.process(b.frame(0.0, 0), 0.0);
  ASSERT_EQ(out.obstacles.size(), 1u);
  const auto& g = out.grid;
  EXPECT_TRUE(g.occupied(g.col_of(1.5), g.row_of(1.5)));
  for (const auto& r : b.robots) EXPECT_FALSE(g.occupied(g.col_of(r.pose.x), g.row_of(r.pose.y)));
  EXPECT_FALSE(g.occupied(0, 100));  // the arena's wall is the scan's, not the grid's cells
  // Robot 0 (at 0.5, 0.6, facing +x) sees robot 1 (a disc of 0.1 m at 1.1, 0.6) straight ahead:
  // 0.6 - 0.1 = 0.5 m within half a 1 cm cell (cells whose centres the disc holds), less the
  // 1 cm scan margin.
  const auto& ahead = out.robots[0].scan.front();
  EXPECT_EQ(ahead.bearing, 0.0);
  EXPECT_TRUE(ahead.hit);
  EXPECT_NEAR(ahead.range, 0.49, 0.006);
  // Behind it the wall at x = 0, 0.5 m away less the margin.
  const auto behind = std::ranges::find_if(out.robots[0].scan, [](const control::RangeReading& q) {
    return std::abs(std::abs(q.bearing) - M_PI) < 1e-9;
  });
  ASSERT_NE(behind, out.robots[0].scan.end());
  EXPECT_TRUE(behind->hit);
  EXPECT_NEAR(behind->range, 0.49, 0.005);
}

TEST(Pipeline, ARobotOutOfViewIsPredictedThenLostWithAZeroCommand) {
  Bench b;
  auto params = b.params();
  params.tracker.lost_after = 0.2;
  vision::Pipeline p(b.camera, params, b.config);
  const double dt = 1.0 / 30.0;
  p.process(b.frame(0.0, 0), 0.0);
  b.robots[1].pose.x = 50.0;  // carried away, out of the image
  int k = 1;
  int window_area = 0;  // px, of all windows
  for (; k * dt <= 0.2 + 1e-9; ++k) {  // up to lost_after since the last observation: predicted
    const auto& out = p.process(b.frame(k * dt, k), k * dt);
    EXPECT_EQ(out.robots[1].status, vision::TrackStatus::Predicted) << k;
    // Once a frame has missed it (k = 1), its window grows with the time since it was seen, and
    // the whole frame is not searched.
    EXPECT_FALSE(out.whole_frame) << k;
    int area = 0;
    for (const auto& w : out.windows) area += w.area();
    if (k > 1) {
      EXPECT_GT(area, window_area) << k;
    }
    window_area = area;
  }
  const auto& out = p.process(b.frame(k * dt, k), k * dt);
  EXPECT_EQ(out.robots[1].status, vision::TrackStatus::Lost);
  EXPECT_EQ(out.robots[1].control.wheels.right, 0.0);
  EXPECT_EQ(out.robots[1].control.wheels.left, 0.0);
  EXPECT_EQ(out.robots[0].status, vision::TrackStatus::Tracked);
  // Put back somewhere else: the lost robots' sweep finds it within one sweep (10 frames).
  b.robots[1].pose = {1.0, 1.4, 2.0};
  int found_after = 0;
  for (int j = k + 1; j <= k + 12; ++j, ++found_after)
    if (p.process(b.frame(j * dt, j), j * dt).robots[1].status == vision::TrackStatus::Tracked) break;
  EXPECT_LT(found_after, 10);
}

TEST(Pipeline, ARobotNeverSeenIsLostAndNotMadeUp) {
  Bench b;
  auto config = b.config;
  config[1].tag.id = 99;
  vision::Pipeline p(b.camera, b.params(), config);
  const auto& out = p.process(b.frame(0.0, 0), 0.0);
  EXPECT_EQ(out.robots[1].status, vision::TrackStatus::Lost);
  EXPECT_FALSE(out.robots[1].observed);
  EXPECT_TRUE(out.robots[1].scan.empty());
  EXPECT_EQ(out.robots[1].control.wheels.right, 0.0);
  EXPECT_EQ(out.tags.unknown_ids, std::vector<int>{5});
  // A robot that is not on the table costs no frame a whole search: the frame is swept at full
  // resolution in bands, one a frame, over roi.lost_search_every (10) frames, which together
  // cover the image; robot 0, tracked, is searched in its window meanwhile.
  cv::Mat covered = cv::Mat::zeros(b.camera.intrinsics().height, b.camera.intrinsics().width, CV_8UC1);
  for (int k = 1; k <= 20; ++k) {
    const auto& o = p.process(b.frame(k / 30.0, k), k / 30.0);
    EXPECT_FALSE(o.whole_frame) << k;
    ASSERT_FALSE(o.bands.empty()) << k;
    covered(o.bands.back()).setTo(255);
    EXPECT_EQ(o.robots[0].status, vision::TrackStatus::Tracked);
    EXPECT_EQ(o.robots[1].status, vision::TrackStatus::Lost);
  }
  EXPECT_EQ(cv::countNonZero(covered), covered.rows * covered.cols);
}

TEST(Pipeline, TwoRobotsShowingOneIdAreReportedAndNeitherPoseIsUsed) {
  Bench b;
  b.robots[1].look.tag.id = 4;
  auto config = b.config;
  config.pop_back();
  vision::Pipeline p(b.camera, b.params(), config);
  const auto& out = p.process(b.frame(0.0, 0), 0.0);
  EXPECT_EQ(out.tags.duplicated_ids, std::vector<int>{4});
  EXPECT_TRUE(out.robots[0].duplicated);
  EXPECT_EQ(out.robots[0].status, vision::TrackStatus::Lost);
}

TEST(Pipeline, BadFramesAreRefusedWithOneClearErrorAndOthersConverted) {
  Bench b;
  vision::Pipeline p(b.camera, b.params(), b.config);
  auto message = [&](const cv::Mat& m, double t) {
    try {
      p.process(m, t);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(cv::Mat(), 0.0), "frame: the image is empty");
  EXPECT_EQ(message(cv::Mat(541, 960, CV_8UC3), 0.0), "frame: the image is 960x541 px but the calibration is for 960x540 px");
  EXPECT_EQ(message(cv::Mat(540, 960, CV_32FC3), 0.0), "frame: expected 8 or 16 bits per channel");
  EXPECT_EQ(message(cv::Mat(540, 960, CV_8UC2), 0.0), "frame: expected 1, 3 or 4 channels, got 2");
  EXPECT_EQ(message(b.frame(0.0, 0), std::nan("")), "frame time: must be finite");
  // Grey and 16-bit frames work: the tags are found in them.
  cv::Mat grey, sixteen;
  cv::cvtColor(b.frame(0.0, 0), grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(p.process(grey, 0.0).robots[0].status, vision::TrackStatus::Tracked);
  b.frame(0.0, 0).convertTo(sixteen, CV_16UC3, 257.0);
  EXPECT_EQ(p.process(sixteen, 0.1).robots[0].status, vision::TrackStatus::Tracked);
  EXPECT_NE(message(b.frame(0.0, 0), 0.05).find("is not after the previous frame's"), std::string::npos);
}

TEST(Pipeline, ANewGoalAtTheRobotStopsIt) {
  Bench b;
  vision::Pipeline p(b.camera, b.params(), b.config);
  const auto& first = p.process(b.frame(0.0, 0), 0.0);
  ASSERT_EQ(first.robots[0].status, vision::TrackStatus::Tracked);
  p.set_goal(0, b.robots[0].pose.position());  // within goal_tolerance (5 cm) of where it is
  EXPECT_EQ(p.robots()[0].goal, b.robots[0].pose.position());
  const auto& out = p.process(b.frame(1.0 / 30.0, 1), 1.0 / 30.0);
  EXPECT_TRUE(out.robots[0].control.trace.goal_reached);
  EXPECT_EQ(out.robots[0].control.wheels.right, 0.0);
  EXPECT_EQ(out.robots[0].control.wheels.left, 0.0);
  EXPECT_FALSE(out.robots[1].control.trace.goal_reached);
}

TEST(Pipeline, RobotsSharingATagIdAreRefused) {
  Bench b;
  auto config = b.config;
  config[1].tag.id = config[0].tag.id;
  EXPECT_THROW(vision::Pipeline(b.camera, b.params(), config), core::InputError);
  EXPECT_THROW(vision::Pipeline(b.camera, b.params(), {}), core::InputError);
}

// The recorded sample (datasets/samples/doors: H.264, 1280x720, 12 px tags): every frame through
// the pipeline, scored against groundtruth.csv (poses at mid-exposure, visible fraction). The
// figures are printed for the README.
TEST(Pipeline, OnTheSampleFindsTheRobotInEveryFrameWithinAMillimetre) {
  const std::filesystem::path dir = std::filesystem::path(SMBC_SOURCE_DIR) / "datasets/samples/doors";
  const auto camera = calibration::load_camera_yaml(dir / "camera.yaml");
  const auto robots_file = sim::load_robots_yaml(dir / "robots.yaml");
  std::vector<vision::PipelineRobot> robots;
  for (const auto& r : robots_file.robots) {
    const auto& t = r.look.tag;
    robots.push_back({r.name, {t.id, t.size, t.offset, t.yaw, r.look.height}, r.config, r.goal});
  }
  vision::PipelineParams params;
  params.controller = robots_file.controller;
  params.grid = {0.01, 0.0, 0.0, 6.0, 4.0};
  params.robots_follow_commands = false;  // recorded: the robot drove by the simulator's commands
  vision::Pipeline pipeline(camera, params, robots);
  cv::VideoCapture video((dir / "doors.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  const test::Csv gt = test::read_csv(dir / "groundtruth.csv");
  int frames = 0, visible = 0, found = 0, tracked = 0, observed = 0;
  double sq = 0.0, sq_yaw = 0.0, sq_obs = 0.0, sq_obs_yaw = 0.0, sq_floor = 0.0;
  cv::Mat frame;
  for (const auto& v : gt.rows) {
    ASSERT_TRUE(video.read(frame)) << "frame " << frames;
    ASSERT_EQ(v.size(), 17u);
    const auto& whole = pipeline.process(frame, v[15]);  // t_pose: mid-exposure
    const auto& out = whole.robots[0];
    ++frames;
    if (v[16] == 1.0) {
      ++visible;
      found += out.observed;
    }
    if (out.observed) {
      // What a floor homography makes of the same corners: the tag put on z = 0.
      const auto& seen = whole.tags.robots[0];
      const auto floor = vision::tag_pose_on_plane(camera, seen.detection.corners, 0.0, robots[0].tag.size);
      ASSERT_TRUE(floor);
      const auto on_floor = vision::robot_pose_from_tag(*floor, robots[0].tag);
      sq_floor += std::pow(on_floor.x - v[4], 2) + std::pow(on_floor.y - v[5], 2);
      ++observed;
      sq_obs += std::pow(out.observation.x - v[4], 2) + std::pow(out.observation.y - v[5], 2);
      sq_obs_yaw += std::pow(core::wrap_angle(out.observation.yaw - v[6]), 2);
    }
    if (out.status == vision::TrackStatus::Lost) continue;
    ++tracked;
    sq += std::pow(out.pose.x - v[4], 2) + std::pow(out.pose.y - v[5], 2);
    sq_yaw += std::pow(core::wrap_angle(out.pose.yaw - v[6]), 2);
  }
  const double rmse = std::sqrt(sq / tracked), yaw_rmse = core::rad_to_deg(std::sqrt(sq_yaw / tracked));
  std::cout << "sample: " << found << "/" << visible << " fully visible tags found, " << tracked << "/" << frames
            << " frames tracked, position RMSE " << rmse * 1e3 << " mm, yaw RMSE " << yaw_rmse
            << " deg (the tags alone: " << std::sqrt(sq_obs / observed) * 1e3 << " mm, "
            << core::rad_to_deg(std::sqrt(sq_obs_yaw / observed)) << " deg; on the floor plane instead: "
            << std::sqrt(sq_floor / observed) * 1e3 << " mm)\n";
  EXPECT_EQ(frames, 301);
  EXPECT_EQ(visible, 301);
  EXPECT_GE(found, 300);
  EXPECT_LT(rmse, 1e-3);
  EXPECT_GT(std::sqrt(sq_floor / observed), 10.0 * rmse);
  // The sample's tags are 12 px wide, and H.264 moves their corners: 0.35 deg here, against 0.28 deg
  // on the same scenario's uncompressed frames (smbc sim --camera, README).
  EXPECT_LT(yaw_rmse, 0.45);
}

// The other robots reach the time-to-collision layer as movers with the velocity of their last
// two tag observations: one crossing the path ahead makes it claim, the same one standing still
// 0.6 m to the side does not (it is not in the way).
TEST(Pipeline, AnotherRobotCrossingAheadIsAMoverWithItsObservedVelocity) {
  auto ttc_claim = [](double crossing_speed) {
    test::TwoRobotTable b(0.6, {Vector2d(1.8, 0.6), Vector2d(1.1, 0.1)}, false);
    b.robots[0].pose = {0.5, 0.6, 0.0};
    b.robots[0].velocity = {0.2, 0.0};
    b.robots[1].pose = {1.1, 1.2, -M_PI / 2};
    b.robots[1].velocity = {crossing_speed, 0.0};
    vision::PipelineParams params = b.params();
    params.robots_follow_commands = false;  // both move as set here, whatever they are sent
    vision::Pipeline p(b.camera, params, b.config);
    const double dt = 1.0 / 30.0;
    double claim = 0.0;
    for (int k = 0; k < 6; ++k) {
      const auto& out = p.process(b.frame(k * dt, static_cast<std::uint64_t>(k)), k * dt);
      EXPECT_EQ(out.robots[1].status, vision::TrackStatus::Tracked) << k;
      for (const auto& layer : out.robots[0].control.trace.layers())
        if (layer.name == "ttc") claim = layer.claim;
      b.advance(dt);
    }
    return claim;
  };
  EXPECT_GT(ttc_claim(0.3), 0.5);
  EXPECT_EQ(ttc_claim(0.0), 0.0);
}
