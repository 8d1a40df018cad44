// Search windows around predicted tags: they hold the tag, do not overlap, and a tag found in a
// window has the corners it has in the whole frame.
#include "smbc/vision/regions_of_interest.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "smbc/calibration/tag_family.hpp"
#include "smbc/sim/renderer.hpp"

using namespace smbc;
using Eigen::Vector2d;

namespace {

calibration::CameraModel camera() {
  calibration::OverheadRig rig;
  rig.tilt = 0.2;
  rig.target = {1.0, 1.0};
  rig.distortion = {-0.15, 0.02, 0.0, 0.0, 0.0};
  return calibration::CameraModel::from_rig(rig);
}

}  // namespace

TEST(RegionsOfInterest, SearchWindowHoldsTheTagWithItsMarginAndIsClippedToTheImage) {
  const auto cam = camera();
  vision::TagMount m;
  vision::RoiParams p;
  const control::Pose2 robot{1.2, 0.9, 0.7};
  const cv::Rect w = vision::search_window(cam, robot, m, p);
  ASSERT_FALSE(w.empty());
  // Every corner of the square grown by the margin (0.08 m + 2 margins) is inside the window.
  for (const auto& c :
       calibration::tag_corners(vision::tag_centre_of(robot, m), robot.yaw, m.size + 2.0 * p.margin, m.height)) {
    const auto px = *cam.project(c);
    EXPECT_TRUE(w.contains(cv::Point(static_cast<int>(px.x()), static_cast<int>(px.y()))));
  }
  // Not much more: the grown square (0.12 m with the defaults) is about 90 px here (at 45 degrees,
  // 128), plus 2 * pad_px of padding.
  EXPECT_LT(w.width, 180);
  // A robot at the image's edge gets a clipped window; one far outside, none.
  const auto& k = cam.intrinsics();
  const cv::Rect image(0, 0, k.width, k.height);
  for (double x : {-0.7, -0.6, 2.5, 30.0}) {
    const cv::Rect e = vision::search_window(cam, {x, 1.0, 0.0}, m, p);
    EXPECT_EQ(e & image, e);
  }
  EXPECT_TRUE(vision::search_window(cam, {30.0, 1.0, 0.0}, m, p).empty());
}

TEST(RegionsOfInterest, MergeWindowsNoTwoOverlapAndEveryInputIsCovered) {
  const std::vector<cv::Rect> in{{0, 0, 10, 10}, {5, 5, 10, 10}, {30, 30, 5, 5}, {14, 0, 20, 3}, {}, {100, 100, 4, 4}};
  const auto out = vision::merge_windows(in);
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = i + 1; j < out.size(); ++j) EXPECT_EQ((out[i] & out[j]).area(), 0);
  for (const auto& r : in) {
    if (r.empty()) continue;
    EXPECT_TRUE(std::any_of(out.begin(), out.end(), [&](const cv::Rect& o) { return (o & r) == r; }));
  }
  // {0,0,10,10} and {5,5,10,10} merge into {0,0,15,15}, which then meets {14,0,20,3}: {0,0,34,15};
  // {30,30,5,5} and {100,100,4,4} stay apart, the empty one is dropped.
  EXPECT_EQ(out.size(), 3u);
}

TEST(RegionsOfInterest, DetectInWindowsFindsTheTagsTheWholeFrameFindsWithTheSameCorners) {
  const auto cam = camera();
  sim::RenderParams rp;
  rp.noise_std = 1.0;
  const sim::Renderer renderer(cam, rp);
  std::vector<sim::RobotState> robots(3);
  const double xs[] = {0.6, 1.0, 1.5};
  for (int i = 0; i < 3; ++i) {
    robots[i].pose = {xs[i], 1.0 + 0.2 * i, 0.5 * i};
    robots[i].look.tag.id = 10 + i;
  }
  cv::Mat gray;
  cv::cvtColor(renderer.render(sim::World{}, 0.0, robots, 0), gray, cv::COLOR_BGR2GRAY);
  const calibration::TagDetector detector({.quad_decimate = 1.0});
  const auto whole = detector.detect(gray);
  ASSERT_EQ(whole.size(), 3u);
  std::vector<cv::Rect> windows;
  vision::TagMount m;
  for (int i = 0; i < 3; ++i) {
    m.id = 10 + i;
    windows.push_back(vision::search_window(cam, robots[i].pose, m, {}));
  }
  const auto found = vision::detect_in_windows(detector, gray, vision::merge_windows(windows));
  ASSERT_EQ(found.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(found[i].id, whole[i].id);
    // libapriltag's threshold tiles start at the window's corner: a few hundredths of a pixel.
    for (int c = 0; c < 4; ++c) EXPECT_LT((found[i].corners[c] - whole[i].corners[c]).norm(), 0.1);
  }
  // Merging the same tags again adds nothing; a tag of another place is kept.
  auto merged = found;
  vision::merge_detections(merged, whole);
  EXPECT_EQ(merged.size(), 3u);
  auto moved = whole[0];
  moved.centre += Vector2d(50, 0);
  vision::merge_detections(merged, {moved});
  EXPECT_EQ(merged.size(), 4u);
}

// Step 4: over `every` frames the bands cover the image, neighbours overlap by the overlap, and a
// tag with its white border anywhere in the image (at any yaw) is whole in at least one band.
TEST(RegionsOfInterest, SweepBandsCoverTheImageAndHoldEveryTagWhole) {
  const auto cam = camera();
  const auto& k = cam.intrinsics();
  const cv::Size image(k.width, k.height);
  const std::vector<vision::TagMount> mounts{{.id = 0, .size = 0.08, .height = 0.08}, {.id = 1, .size = 0.12, .height = 0.0}};
  const vision::RoiParams p;
  const int overlap = vision::sweep_overlap_px(cam, mounts, p);
  ASSERT_GT(overlap, 0);
  for (int every : {1, 3, 10, 1000}) {
    std::vector<cv::Rect> bands;
    for (std::uint64_t f = 0; f < static_cast<std::uint64_t>(every); ++f) {
      const cv::Rect b = vision::sweep_band(image, every, f + 7 * static_cast<std::uint64_t>(every), overlap);
      if (!b.empty()) bands.push_back(b);
    }
    ASSERT_FALSE(bands.empty()) << every;
    EXPECT_LE(static_cast<int>(bands.size()), every);
    cv::Mat covered = cv::Mat::zeros(image, CV_8UC1);
    for (std::size_t i = 0; i < bands.size(); ++i) {
      EXPECT_EQ(bands[i] & cv::Rect(cv::Point(), image), bands[i]);
      covered(bands[i]).setTo(255);
      if (i > 0) {
        EXPECT_GE((bands[i] & bands[i - 1]).width, std::min(overlap, bands[i - 1].width)) << every;
      }
    }
    EXPECT_EQ(cv::countNonZero(covered), image.area()) << every;
    if (every == 1) continue;  // one band: the image
    cv::RNG rng(every);
    for (int trial = 0; trial < 300; ++trial) {
      const auto& m = mounts[static_cast<std::size_t>(trial % 2)];
      const control::Pose2 robot{rng.uniform(-0.5, 2.5), rng.uniform(-0.5, 2.5), rng.uniform(-M_PI, M_PI)};
      vision::RoiParams border;
      border.margin = m.size / 8.0;
      border.pad_px = 0;
      const cv::Rect tag = vision::search_window(cam, robot, m, border);
      if (tag.empty() || tag.x == 0 || tag.y == 0 || tag.br().x == image.width || tag.br().y == image.height)
        continue;  // not whole in the image
      EXPECT_TRUE(std::any_of(bands.begin(), bands.end(), [&](const cv::Rect& b) { return (b & tag) == tag; }))
          << "every " << every << ", tag at " << tag;
    }
  }
}

// Step 3: 11 px tags turned near 45 degrees, where libapriltag's quads are least sure: enlarged
// windows find every one, with corners nearer the truth than the windows at their own size give
// (measured: 0.24 px RMS at 1, 0.08 px at 2).
TEST(RegionsOfInterest, EnlargedWindowsPutSmallTurnedTagsCornersNearerTheTruth) {
  calibration::OverheadRig rig;
  rig.height = 3.0;
  rig.hfov = 2.0;  // fx = 640 / tan(1) = 411 px: an 8 cm tag 2.92 m away is 11 px
  rig.width = 1280;
  rig.height_px = 720;
  rig.target = {2.5, 2.0};
  const auto cam = calibration::CameraModel::from_rig(rig);
  const sim::Renderer renderer(cam, sim::RenderParams{});  // noise 2 grey levels, lighting, vignetting
  std::vector<sim::RobotState> robots;
  for (int i = 0; i < 24; ++i) {
    sim::RobotState r;
    r.pose = {1.0 + 0.6 * (i % 6), 1.0 + 0.6 * (i / 6), M_PI / 4 + 0.05 * (i % 5) + M_PI / 2 * (i % 4)};
    r.look.tag.id = i;
    robots.push_back(r);
  }
  cv::Mat gray;
  cv::cvtColor(renderer.render(sim::World{}, 0.0, robots, 0), gray, cv::COLOR_BGR2GRAY);
  const calibration::TagDetector detector({.quad_decimate = 1.0});
  std::vector<cv::Rect> windows;
  for (const auto& r : robots)
    windows.push_back(vision::search_window(cam, r.pose, {.id = r.look.tag.id, .size = r.look.tag.size,
                                                          .height = r.look.height}, {}));
  windows = vision::merge_windows(windows);
  auto score = [&](int upsample) {
    int found = 0;
    double sq = 0.0;
    for (const auto& d : vision::detect_in_windows(detector, gray, windows, upsample)) {
      if (d.id < 0 || d.id >= 24) continue;
      ++found;
      const auto truth = renderer.tag_corners_px(robots[static_cast<std::size_t>(d.id)]);
      for (int c = 0; c < 4; ++c) sq += (d.corners[c] - truth[c]).squaredNorm();
    }
    return std::pair{found, found ? std::sqrt(sq / (4 * found)) : 0.0};
  };
  const auto [found1, rms1] = score(1);
  const auto [found2, rms2] = score(2);
  EXPECT_EQ(found1, 24);
  EXPECT_EQ(found2, 24);
  EXPECT_LT(rms2, 0.5 * rms1) << rms1 << " px at 1, " << rms2 << " px at 2";
}
