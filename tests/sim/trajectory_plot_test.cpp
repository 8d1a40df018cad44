#include "smbc/sim/trajectory_plot.hpp"

#include <gtest/gtest.h>

using namespace smbc::sim;

TEST(TrajectoryPlot, DrawsObstaclesAndPathWhereTheyAre) {
  Scenario s;
  s.world.arena = {0, 0, 2, 1, true};
  s.world.obstacles.push_back(Circle{{1.5, 0.5}, 0.2});
  RobotSpec r;
  r.start = {0.2, 0.5, 0};
  r.goal = {1.8, 0.5};
  s.robots.push_back(r);
  std::vector<std::vector<PathSample>> paths{{{{0.2, 0.2}, 0.0}, {{1.0, 0.2}, 0.0}}};
  const double ppm = 100.0;
  const cv::Mat img = plot_trajectories(s, paths, 1.0, "test", ppm);
  // margin 30 px; x right, y up: floor (1.5, 0.5) is pixel (30 + 150, 30 + 50).
  const cv::Vec3b obstacle = img.at<cv::Vec3b>(30 + 50, 30 + 150);
  EXPECT_GT(obstacle[2], 150);  // red (BGR)
  EXPECT_LT(obstacle[1], 100);
  // Path at y = 0.2 m, A = 0: green, at pixel row 30 + (1 - 0.2) * 100 = 110.
  const cv::Vec3b path = img.at<cv::Vec3b>(110, 30 + 60);  // between the 1 m grid lines
  EXPECT_GT(path[1], 150);
  EXPECT_LT(path[2], 100);
  // Free floor stays white.
  EXPECT_EQ(img.at<cv::Vec3b>(30 + 20, 30 + 60), cv::Vec3b(255, 255, 255));
}
