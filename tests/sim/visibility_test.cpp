// What the camera sees: the visible fraction of a tag (image border, prisms in the way) and the
// camera's coverage of an arena.
#include "smbc/sim/visibility.hpp"

#include <gtest/gtest.h>

using namespace smbc;

namespace {

calibration::CameraModel straight_down_over(double x, double y, double height = 2.0) {
  calibration::OverheadRig rig;
  rig.height = height;
  rig.target = {x, y};
  rig.width = 640;
  rig.height_px = 480;
  return calibration::CameraModel::from_rig(rig);
}

std::vector<sim::RobotState> one_robot_at(double x, double y) {
  sim::RobotState r;
  r.pose = {x, y, 0.0};
  return {r};
}

}  // namespace

TEST(Visibility, AWholeTagInViewWithNothingInTheWayIsOne) {
  const auto cam = straight_down_over(1.0, 1.0);
  EXPECT_EQ(sim::tag_visible_fraction(cam, sim::World{}, 0.0, one_robot_at(1.2, 0.9), 0), 1.0);
}

TEST(Visibility, ATagAcrossTheImageBorderIsPartlySeen) {
  const auto cam = straight_down_over(1.0, 1.0);
  // hfov 1.2 rad from 2 m - 0.08 m: the half width on the tag's plane is 1.92 tan(0.6) = 1.316 m,
  // so the image's right edge is at x = 2.316 m; a tag centred there is half in view.
  const double f = sim::tag_visible_fraction(cam, sim::World{}, 0.0, one_robot_at(2.316, 1.0), 0);
  EXPECT_GT(f, 0.3);
  EXPECT_LT(f, 0.7);
  EXPECT_EQ(sim::tag_visible_fraction(cam, sim::World{}, 0.0, one_robot_at(5.0, 1.0), 0), 0.0);
}

TEST(Visibility, APrismBetweenTheTagAndTheCameraHidesItOnlyIfTallEnough) {
  // Camera 2 m over (0, 0); robot at (1.2, 0), tag 0.08 m up. A box whose near face is at
  // x = 1.1 m: the line of sight to the tag's near edge (x = 1.16) crosses x = 1.1 at
  // 0.08 + 1.92 * 0.06 / 1.16 = 0.18 m, to its far edge (1.24) at 0.08 + 1.92 * 0.14 / 1.24 = 0.30 m.
  const auto cam = straight_down_over(0.0, 0.0);
  sim::World w;
  w.obstacles.push_back(sim::Box{{1.0, 0.0}, {0.2, 0.6}, 0.0});
  w.obstacle_looks.push_back({0.1, {40, 40, 200}});  // lower than every sight line
  const auto robots = one_robot_at(1.2, 0.0);
  EXPECT_EQ(sim::tag_visible_fraction(cam, w, 0.0, robots, 0), 1.0);
  w.obstacle_looks[0].height = 0.24;  // hides the near part of the tag
  const double part = sim::tag_visible_fraction(cam, w, 0.0, robots, 0);
  EXPECT_GT(part, 0.1);
  EXPECT_LT(part, 0.9);
  w.obstacle_looks[0].height = 0.5;  // hides all of it
  EXPECT_EQ(sim::tag_visible_fraction(cam, w, 0.0, robots, 0), 0.0);
}

TEST(Visibility, AnotherRobotsBodyHidesToo) {
  // A robot 0.6 m tall at x = 0.5 (body to 0.6) in front of a tag spanning x = 0.66..0.74: the
  // sight lines leave its body at 0.08 + 1.92 * 0.06 / 0.66 = 0.25 m to 0.08 + 1.92 * 0.14 / 0.74 = 0.44 m.
  const auto cam = straight_down_over(0.0, 0.0);
  auto robots = one_robot_at(0.7, 0.0);
  sim::RobotState tall;
  tall.pose = {0.5, 0.0, 0.0};
  tall.look.height = 0.6;
  robots.push_back(tall);
  EXPECT_EQ(sim::tag_visible_fraction(cam, sim::World{}, 0.0, robots, 0), 0.0);
  EXPECT_EQ(sim::tag_visible_fraction(cam, sim::World{}, 0.0, robots, 1), 1.0);
}

TEST(Visibility, CoverageNamesTheFirstPointOfTheArenaOutOfView) {
  sim::Scenario s;
  s.world.arena = {0.0, 0.0, 2.0, 2.0, true};
  s.robots.resize(1);
  EXPECT_FALSE(sim::camera_coverage_problem(s, straight_down_over(1.0, 1.0, 2.5)));
  // From 1.2 m the view on the tags' plane is 2 * 1.12 tan(0.6) = 1.53 m wide: the corner (0, 0) is out.
  const auto problem = sim::camera_coverage_problem(s, straight_down_over(1.0, 1.0, 1.2));
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->rfind("the camera does not see the arena's corner (0, 0) at the tags' height 0.08 m (pixel (", 0),
            0u)
      << *problem;
}
