// Tag corners to robot poses: exact on the tag's plane for any lens, far off on the floor plane,
// and the mount transform and its inverse.
#include "smbc/vision/tag_pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "smbc/calibration/tag_family.hpp"
#include "smbc/core/angle.hpp"

using namespace smbc;
using Eigen::Vector2d;

namespace {

calibration::CameraModel tilted_barrel_camera() {
  calibration::OverheadRig rig;
  rig.height = 2.5;
  rig.tilt = 0.3;
  rig.hfov = 1.3;
  rig.target = {2.0, 2.0};
  rig.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};
  return calibration::CameraModel::from_rig(rig);
}

std::array<Vector2d, 4> pixels_of(const calibration::CameraModel& cam, const Vector2d& centre, double yaw,
                                  double size, double z) {
  std::array<Vector2d, 4> px;
  const auto w = calibration::tag_corners(centre, yaw, size, z);
  for (int i = 0; i < 4; ++i) px[i] = *cam.project(w[i]);
  return px;
}

}  // namespace

TEST(TagPose, ExactOnTheTagsPlaneForADistortedTiltedCamera) {
  const auto cam = tilted_barrel_camera();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(1.0, 3.0), ang(-M_PI, M_PI);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector2d c(pos(rng), pos(rng));
    const double yaw = ang(rng);
    const auto tag = vision::tag_pose_on_plane(cam, pixels_of(cam, c, yaw, 0.08, 0.1), 0.1, 0.08);
    ASSERT_TRUE(tag);
    EXPECT_LT((tag->centre - c).norm(), 1e-6);
    EXPECT_LT(std::abs(core::wrap_angle(tag->yaw - yaw)), 1e-6);
    EXPECT_LT(tag->edge_rms, 1e-6);
  }
}

TEST(TagPose, TheFloorPlaneMisplacesATagThatIsUp) {
  // A tag 0.1 m up, about 1 m from the point under the camera (2.5 m up): its rays meet the floor
  // 0.1 / 2.4 of the way further out, about 4 cm (DESIGN.md), and its edges look longer.
  calibration::OverheadRig rig;
  rig.target = {0.0, 0.0};
  const auto cam = calibration::CameraModel::from_rig(rig);
  const Vector2d c(1.0, 0.0);
  const auto px = pixels_of(cam, c, 0.3, 0.08, 0.1);
  const auto on_floor = vision::tag_pose_on_plane(cam, px, 0.0, 0.08);
  const auto on_plane = vision::tag_pose_on_plane(cam, px, 0.1, 0.08);
  ASSERT_TRUE(on_floor && on_plane);
  EXPECT_NEAR((on_floor->centre - c).norm(), 1.0 * 0.1 / 2.4, 2e-3);
  EXPECT_LT((on_plane->centre - c).norm(), 1e-6);
  EXPECT_GT(on_floor->edge_rms, 0.08 * 0.1 / 2.4 * 0.9);  // every edge 0.08 * 2.5 / 2.4 long
}

TEST(TagPose, ACounterClockwiseTurnOnTheFloorIsAPositiveYaw) {
  calibration::OverheadRig rig;
  const auto cam = calibration::CameraModel::from_rig(rig);
  const auto a = vision::tag_pose_on_plane(cam, pixels_of(cam, {0.2, 0.1}, 0.0, 0.08, 0.08), 0.08, 0.08);
  const auto b = vision::tag_pose_on_plane(cam, pixels_of(cam, {0.2, 0.1}, 0.5, 0.08, 0.08), 0.08, 0.08);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(b->yaw - a->yaw, 0.5, 1e-9);
}

TEST(TagPose, ACornerBehindTheCameraGivesNoPose) {
  calibration::OverheadRig rig;
  const auto cam = calibration::CameraModel::from_rig(rig);
  auto px = pixels_of(cam, {0.0, 0.0}, 0.0, 0.08, 0.0);
  // Plane above the camera (2.5 m): the rays meet it behind the camera.
  EXPECT_FALSE(vision::tag_pose_on_plane(cam, px, 3.0, 0.08));
  px[2] = {std::nan(""), 0.0};
  EXPECT_FALSE(vision::tag_pose_on_plane(cam, px, 0.0, 0.08));
}

TEST(TagPose, MountRobotPoseAndTagCentreAreInverse) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    vision::TagMount m;
    m.offset = {0.03 * u(rng), 0.03 * u(rng)};
    m.yaw = M_PI * u(rng);
    const control::Pose2 robot{u(rng), u(rng), M_PI * u(rng)};
    vision::TagPose tag;
    tag.centre = vision::tag_centre_of(robot, m);
    tag.yaw = robot.yaw + m.yaw;
    const control::Pose2 back = vision::robot_pose_from_tag(tag, m);
    EXPECT_NEAR(back.x, robot.x, 1e-12);
    EXPECT_NEAR(back.y, robot.y, 1e-12);
    EXPECT_NEAR(core::wrap_angle(back.yaw - robot.yaw), 0.0, 1e-12);
  }
}

TEST(TagPose, MountAnOffsetTagIsBehindTheRobotsCentreAlongItsHeading) {
  // A robot at the origin facing +y (yaw 90 deg) with its tag 5 cm ahead: the tag is at (0, 0.05).
  vision::TagMount m;
  m.offset = {0.05, 0.0};
  const Vector2d c = vision::tag_centre_of({0.0, 0.0, M_PI / 2}, m);
  EXPECT_NEAR(c.x(), 0.0, 1e-12);
  EXPECT_NEAR(c.y(), 0.05, 1e-12);
}
