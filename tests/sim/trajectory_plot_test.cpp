#include "smbc/sim/trajectory_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace smbc::sim;

namespace {

cv::Vec3b bgr(const cv::Scalar& s) {
  return {cv::saturate_cast<uchar>(s[0]), cv::saturate_cast<uchar>(s[1]), cv::saturate_cast<uchar>(s[2])};
}

// Pixels of the region that are not the white background.
int inked(const cv::Mat& img, const cv::Rect& region) {
  cv::Mat white;
  cv::inRange(img(region & cv::Rect(0, 0, img.cols, img.rows)), cv::Scalar::all(255), cv::Scalar::all(255), white);
  return static_cast<int>(white.total()) - cv::countNonZero(white);
}

// The most multiples of step that an interval of length span can hold.
int most_ticks(double span, double step) { return static_cast<int>(std::floor(span / step + 1e-9)) + 1; }

Scenario two_by_one() {
  Scenario s;
  s.world.arena = {0, 0, 2, 1, true};
  s.world.obstacles.push_back(Circle{{1.5, 0.5}, 0.2});
  RobotSpec r;
  r.start = {0.2, 0.5, 0};
  r.goal = {1.8, 0.5};
  s.robots.push_back(r);
  return s;
}

}  // namespace

TEST(TrajectoryPlot, DrawsObstaclesAndPathWhereTheyAre) {
  const Scenario s = two_by_one();
  std::vector<std::vector<PathSample>> paths{{{{0.2, 0.2}, 0.0}, {{1.0, 0.2}, 0.0}}};
  const double ppm = 100.0;
  const cv::Mat img = plot_trajectories(s, paths, 1.0, "test", ppm);
  // x right, y up from the arena's top-left pixel (xmin, ymax): floor (1.5, 0.5) is 150 px right, 50 px down.
  const cv::Point o = plot_layout(s.world.arena, ppm).arena.tl();
  const cv::Vec3b obstacle = img.at<cv::Vec3b>(o.y + 50, o.x + 150);
  EXPECT_GT(obstacle[2], 150);  // red (BGR)
  EXPECT_LT(obstacle[1], 100);
  // Path at y = 0.2 m, A = 0: green, at pixel row (1 - 0.2) * 100 = 80 under the top.
  const cv::Vec3b path = img.at<cv::Vec3b>(o.y + 80, o.x + 60);  // between the 1 m grid lines
  EXPECT_GT(path[1], 150);
  EXPECT_LT(path[2], 100);
  // Free floor stays white.
  EXPECT_EQ(img.at<cv::Vec3b>(o.y + 20, o.x + 60), cv::Vec3b(255, 255, 255));
}

TEST(TrajectoryPlot, TickStepIsOneTwoOrFiveTimesAPowerOfTenWithABoundedNumberOfTicks) {
  EXPECT_DOUBLE_EQ(nice_tick_step(5.0, 10), 1.0);  // 0.5 would give 11
  EXPECT_DOUBLE_EQ(nice_tick_step(5.0, 11), 0.5);
  EXPECT_DOUBLE_EQ(nice_tick_step(0.3, 10), 0.05);  // 7 ticks; 0.02 would give 16
  EXPECT_DOUBLE_EQ(nice_tick_step(0.3, 4), 0.1);
  EXPECT_DOUBLE_EQ(nice_tick_step(6.0, 10), 1.0);
  EXPECT_DOUBLE_EQ(nice_tick_step(4.0, 10), 0.5);   // 0, 0.5, ..., 4: 9
  EXPECT_DOUBLE_EQ(nice_tick_step(1.0, 5), 0.5);    // 0.2 would give 6
  EXPECT_DOUBLE_EQ(nice_tick_step(10.0, 10), 2.0);  // 1 would give 11
  EXPECT_DOUBLE_EQ(nice_tick_step(250.0, 6), 50.0);
  for (const double span : {0.013, 0.3, 0.77, 1.0, 2.0, 3.3, 5.0, 6.0, 9.99, 10.0, 47.0, 1234.5})
    for (int max_ticks = 2; max_ticks <= 12; ++max_ticks) {
      SCOPED_TRACE(testing::Message() << "span " << span << ", at most " << max_ticks);
      const double step = nice_tick_step(span, max_ticks);
      const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
      EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9)
          << step;
      EXPECT_LE(most_ticks(span, step), max_ticks);
      // The smallest such step: the next smaller one (at most 2.5 times smaller) would give too many.
      const double smaller = std::abs(mantissa - 5) < 1e-9 ? step / 2.5 : step / 2;
      EXPECT_GT(most_ticks(span, smaller), max_ticks);
      if (max_ticks == 10) {
        EXPECT_GE(most_ticks(span, step), 4);
      }
    }
  // Nothing to divide: a step all the same, so that a caller need not check.
  EXPECT_DOUBLE_EQ(nice_tick_step(0.0, 10), 1.0);
  EXPECT_DOUBLE_EQ(nice_tick_step(-2.0, 10), 1.0);
  EXPECT_DOUBLE_EQ(nice_tick_step(std::nan(""), 10), 1.0);
  EXPECT_DOUBLE_EQ(nice_tick_step(2.0, 0), 2.0);  // counts as 2: 0 and 2
}

TEST(TrajectoryPlot, PaperArenaGetsMetreTicksAndTheImageGrowsByAConstant) {
  const Arena a{0, 0, 6, 4, true};
  const PlotLayout l = plot_layout(a, 160.0);
  EXPECT_DOUBLE_EQ(l.x_step, 1.0);  // 0..6 and 0..4: 7 and 5 ticks
  EXPECT_DOUBLE_EQ(l.y_step, 1.0);
  EXPECT_EQ(l.arena.size(), cv::Size(960, 640));
  // The margins do not grow with the scale.
  const PlotLayout twice = plot_layout(a, 320.0);
  EXPECT_EQ(twice.arena.size(), cv::Size(1920, 1280));
  EXPECT_EQ(twice.canvas.width - twice.arena.width, l.canvas.width - l.arena.width);
  EXPECT_EQ(twice.canvas.height - twice.arena.height, l.canvas.height - l.arena.height);
  EXPECT_LT(l.canvas.width - l.arena.width, 220);
  EXPECT_LT(l.canvas.height - l.arena.height, 140);
  // The colour bar is right of the arena, inside the image.
  EXPECT_GT(l.colour_bar.x, l.arena.x + l.arena.width);
  EXPECT_LE(l.colour_bar.x + l.colour_bar.width, l.canvas.width);
  EXPECT_LE(l.colour_bar.y + l.colour_bar.height, l.canvas.height);
}

TEST(TrajectoryPlot, AxisLabelsSitInTheMarginAndTheColourBarRunsFromDtgToOa) {
  const Scenario s = two_by_one();
  const double ppm = 100.0;
  // A segment takes the A of its end: green from 0.2 to 0.6 m, magenta on to 1 m.
  const std::vector<std::vector<PathSample>> paths{{{{0.2, 0.2}, 0.0}, {{0.6, 0.2}, 0.0}, {{1.0, 0.2}, 1.0}}};
  const cv::Mat img = plot_trajectories(s, paths, 1.0, "test", ppm);
  const PlotLayout l = plot_layout(s.world.arena, ppm);
  ASSERT_EQ(img.size(), l.canvas);
  const cv::Rect& r = l.arena;
  // Under the arena (x ticks and labels, "x (m)"), left of it (y ticks and labels, "y (m)"), over it (scale bar).
  EXPECT_GT(inked(img, {r.x, r.y + r.height + 3, r.width, 40}), 100);
  EXPECT_GT(inked(img, {0, r.y, r.x - 2, r.height}), 100);
  EXPECT_GT(inked(img, {r.x, 0, r.width, r.y - 2}), 20);
  // Tick labels: the ends of each axis are labelled under and beside their ticks.
  EXPECT_GT(inked(img, {r.x - 6, r.y + r.height + 6, 12, 16}), 5);            // "0" under x = 0
  EXPECT_GT(inked(img, {r.x + r.width - 6, r.y + r.height + 6, 12, 16}), 5);  // "2" under x = 2
  EXPECT_GT(inked(img, {r.x - 24, r.y - 7, 16, 14}), 5);                      // "1" left of y = 1
  // The turned "y (m)" at the left edge, midway down.
  EXPECT_GT(inked(img, {0, r.y + r.height / 2 - 20, 24, 40}), 20);
  // The colour bar: A = 1 at the top, A = 0 at the bottom, in the paths' colours; ticks and label right of it.
  const cv::Rect& b = l.colour_bar;
  const int mid = b.x + b.width / 2;
  EXPECT_EQ(img.at<cv::Vec3b>(b.y, mid), bgr(oa_weight_colour(1.0)));
  EXPECT_EQ(img.at<cv::Vec3b>(b.y + b.height - 1, mid), bgr(oa_weight_colour(0.0)));
  const cv::Vec3b half = img.at<cv::Vec3b>(b.y + (b.height - 1) / 2, mid), want = bgr(oa_weight_colour(0.5));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(half[c], want[c], 2) << c;  // the middle row is A = 0.5 within a row
  EXPECT_GT(inked(img, {b.x + b.width + 1, b.y - 8, img.cols - b.x - b.width - 1, b.height + 16}), 150);
  // The path's DTG and OA parts take the colours of the bar's ends.
  EXPECT_EQ(img.at<cv::Vec3b>(r.y + 80, r.x + 40), bgr(oa_weight_colour(0.0)));
  EXPECT_EQ(img.at<cv::Vec3b>(r.y + 80, r.x + 75), bgr(oa_weight_colour(1.0)));  // short of the end circle
}

// A 10 km arena at the default 160 px/m would be 1.6 million pixels a side: it is drawn at fewer
// pixels per metre, within the budget, with the obstacle still where it is.
TEST(TrajectoryPlot, ALargeArenaIsScaledDownToThePixelBudget) {
  Scenario s = two_by_one();
  s.world.arena = {0, 0, 10000, 5000, true};
  s.world.obstacles = {Circle{{5000, 2500}, 200}};
  const cv::Mat img = plot_trajectories(s, {{{{100, 100}, 0.0}}}, 1.0, "large");
  ASSERT_FALSE(img.empty());
  const double ppm = std::sqrt(kMaxArenaPixels / (10000.0 * 5000.0));
  const PlotLayout l = plot_layout(s.world.arena, ppm);
  EXPECT_EQ(img.size(), l.canvas);
  EXPECT_LE(l.arena.area(), kMaxArenaPixels * 1.01);
  EXPECT_LE(std::max(l.arena.width, l.arena.height), kMaxArenaSidePixels);
  const cv::Point centre = l.arena.tl() + cv::Point(l.arena.width / 2, l.arena.height / 2);
  EXPECT_GT(img.at<cv::Vec3b>(centre)[2], 150);  // the obstacle, red
}
