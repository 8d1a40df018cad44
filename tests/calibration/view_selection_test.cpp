// Live view selection on synthetic board views: a 9x6 grid of points, 20 px apart, in a 640 px wide
// image. With the defaults a view is still below 1 px of mean motion since the previous frame and new
// above 0.05 * 640 = 32 px since the last kept view.
#include "smbc/calibration/view_selection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "smbc/core/input_error.hpp"

using namespace smbc::calibration;

namespace {

constexpr int kWidth = 640;  // px

// The board's points with its top-left corner at (x, y) px.
BoardView board_at(float x, float y) {
  BoardView v;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) {
      v.image_points.emplace_back(x + 20.0f * static_cast<float>(c), y + 20.0f * static_cast<float>(r));
      v.board_points.emplace_back(0.025f * static_cast<float>(c), 0.025f * static_cast<float>(r), 0.0f);
    }
  return v;
}

}  // namespace

TEST(MeanPointShift, AverageDistanceOrInfinityWhenThePointsDoNotCorrespond) {
  // Every point moved by (3, 4): 5 px.
  EXPECT_NEAR(mean_point_shift(board_at(103, 104).image_points, board_at(100, 100).image_points), 5.0, 1e-5);
  EXPECT_EQ(mean_point_shift(board_at(0, 0).image_points, board_at(0, 0).image_points), 0.0);
  // Two points, one moved 2 px, one 4 px: mean 3 px.
  EXPECT_NEAR(mean_point_shift({{0, 0}, {10, 0}}, {{2, 0}, {10, 4}}), 3.0, 1e-9);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(mean_point_shift(board_at(0, 0).image_points, {}), inf);
  EXPECT_EQ(mean_point_shift({}, {}), inf);
  EXPECT_EQ(mean_point_shift({{0, 0}}, {{0, 0}, {1, 1}}), inf);
}

TEST(ViewSelector, AStillBoardIsKeptOnce) {
  ViewSelector s;
  // The first sighting has no previous frame to be still against.
  EXPECT_FALSE(s.offer(board_at(100, 100), kWidth));
  // 0.5 px of motion (< 1 px): still, and new (nothing kept yet).
  EXPECT_TRUE(s.offer(board_at(100.5f, 100), kWidth));
  // Held there: still, but 0.5 px from the kept view (< 32 px): not new.
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(s.offer(board_at(100.5f, 100), kWidth)) << "frame " << i;
  EXPECT_EQ(s.kept(), 1);
  EXPECT_EQ(s.frames(), 12);
}

TEST(ViewSelector, AMovingBoardIsNotKept) {
  ViewSelector s;
  // 5 px per frame (> 1 px): never still, though far from anything kept.
  for (int i = 0; i < 40; ++i) EXPECT_FALSE(s.offer(board_at(100.0f + 5.0f * static_cast<float>(i), 100), kWidth)) << i;
  // Slowing down, but just over the limit: 1.2 px since the last frame (at x = 295).
  EXPECT_FALSE(s.offer(board_at(296.2f, 100), kWidth));
  EXPECT_EQ(s.kept(), 0);
  // It stops: the next frame is still (0 px) and new.
  EXPECT_TRUE(s.offer(board_at(296.2f, 100), kWidth));
}

TEST(ViewSelector, AStillBoardInANewPlaceIsKeptAgain) {
  ViewSelector s;
  s.offer(board_at(100, 100), kWidth);
  ASSERT_TRUE(s.offer(board_at(100, 100), kWidth));
  // 30 px away (< 32 px): still but not new enough.
  s.offer(board_at(130, 100), kWidth);
  EXPECT_FALSE(s.offer(board_at(130, 100), kWidth));
  // 40 px away from the kept view (> 32 px), held still: kept.
  s.offer(board_at(100, 140), kWidth);
  EXPECT_TRUE(s.offer(board_at(100, 140), kWidth));
  // Back at the first place: 40 px from the last kept view, so new again.
  s.offer(board_at(100, 100), kWidth);
  EXPECT_TRUE(s.offer(board_at(100, 100), kWidth));
  EXPECT_EQ(s.kept(), 3);
}

TEST(ViewSelector, TheNewPlaceRuleScalesWithTheImageWidth) {
  ViewSelector s;
  s.offer(board_at(100, 100), 1280);
  ASSERT_TRUE(s.offer(board_at(100, 100), 1280));
  // 40 px is new in a 640 px image (> 32 px) but not in a 1280 px one (< 64 px).
  s.offer(board_at(140, 100), 1280);
  EXPECT_FALSE(s.offer(board_at(140, 100), 1280));
  s.offer(board_at(170, 100), 1280);
  EXPECT_TRUE(s.offer(board_at(170, 100), 1280));  // 70 px > 64 px
}

TEST(ViewSelector, ALostBoardMustBeSeenTwiceBeforeItIsStill) {
  ViewSelector s;
  s.offer(board_at(100, 100), kWidth);
  s.missed();
  // The previous sighting is forgotten: not still yet, though it has not moved.
  EXPECT_FALSE(s.offer(board_at(100, 100), kWidth));
  EXPECT_TRUE(s.offer(board_at(100, 100), kWidth));
  EXPECT_EQ(s.frames(), 4);
}

TEST(ViewSelector, APartlySeenBoardIsNeverStillAgainstADifferentPointCount) {
  ViewSelector s;
  BoardView part = board_at(100, 100);
  part.image_points.resize(30);
  part.board_points.resize(30);
  s.offer(board_at(100, 100), kWidth);
  EXPECT_FALSE(s.offer(part, kWidth));  // 30 points against 54: no correspondence, not still
  EXPECT_TRUE(s.offer(part, kWidth));   // and against the 0 kept ones, new
}

TEST(ViewSelector, DoneAfterEnoughViewsOrFrames) {
  ViewSelectionParams p;
  p.views = 2;
  ViewSelector s(p);
  EXPECT_FALSE(s.done());
  s.offer(board_at(100, 100), kWidth);
  s.offer(board_at(100, 100), kWidth);
  EXPECT_FALSE(s.done());
  s.offer(board_at(300, 100), kWidth);
  s.offer(board_at(300, 100), kWidth);
  EXPECT_EQ(s.kept(), 2);
  EXPECT_TRUE(s.done());

  p = {};
  p.max_frames = 3;
  ViewSelector f(p);
  f.missed();
  f.missed();
  EXPECT_FALSE(f.done());
  f.offer(board_at(0, 0), kWidth);
  EXPECT_TRUE(f.done());

  p = {};
  p.views = 0;  // nothing wanted: done before the first frame
  EXPECT_TRUE(ViewSelector(p).done());
}

TEST(ViewSelector, BadParamsNameTheField) {
  auto error_of = [](const ViewSelectionParams& p) -> std::string {
    try {
      ViewSelector s(p);
    } catch (const smbc::core::InputError& e) {
      return e.what();
    }
    return "(no InputError)";
  };
  ViewSelectionParams p;
  p.still_px = 0.0;
  EXPECT_EQ(error_of(p), "still_px: must be positive, got 0");
  p.still_px = std::nan("");
  EXPECT_EQ(error_of(p).rfind("still_px: must be positive", 0), 0u) << error_of(p);
  p = {};
  p.min_move_fraction = -0.1;
  EXPECT_EQ(error_of(p), "min_move_fraction: must not be negative, got -0.1");
  p.min_move_fraction = 0.0;  // every still view is new
  EXPECT_EQ(error_of(p), "(no InputError)");
}
