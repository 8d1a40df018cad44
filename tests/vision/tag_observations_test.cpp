// Detections to robot observations: unknown ids ignored, a repeated id never averaged, filters.
#include "smbc/vision/tag_observations.hpp"

#include <gtest/gtest.h>

#include "smbc/calibration/tag_family.hpp"
#include "smbc/core/input_error.hpp"

using namespace smbc;
using Eigen::Vector2d;

namespace {

const calibration::CameraModel& camera() {
  static const auto cam = calibration::CameraModel::from_rig({});
  return cam;
}

calibration::TagDetection detection(int id, const Vector2d& centre, double yaw, double z = 0.08) {
  calibration::TagDetection d;
  d.id = id;
  d.decision_margin = 80.0;
  const auto w = calibration::tag_corners(centre, yaw, 0.08, z);
  for (int i = 0; i < 4; ++i) d.corners[i] = *camera().project(w[i]);
  d.centre = (d.corners[0] + d.corners[2]) / 2.0;
  return d;
}

std::vector<vision::TagMount> mounts() {
  vision::TagMount a, b;
  a.id = 3;
  b.id = 7;
  b.yaw = M_PI / 2;  // tag turned a quarter left on robot 7
  return {a, b};
}

}  // namespace

TEST(TagObservations, EachRobotGetsItsOwnTagsPose) {
  const std::vector dets{detection(3, {0.1, 0.2}, 0.4), detection(7, {-0.3, 0.1}, 1.0)};
  const auto m = mounts();
  const auto obs = vision::observe_tags(dets, camera(), m, {});
  ASSERT_EQ(obs.robots.size(), 2u);
  ASSERT_TRUE(obs.robots[0].seen);
  ASSERT_TRUE(obs.robots[1].seen);
  EXPECT_NEAR(obs.robots[0].pose.x, 0.1, 1e-6);
  EXPECT_NEAR(obs.robots[0].pose.yaw, 0.4, 1e-6);
  EXPECT_NEAR(obs.robots[1].pose.x, -0.3, 1e-6);
  EXPECT_NEAR(obs.robots[1].pose.yaw, 1.0 - M_PI / 2, 1e-6);  // 1.0 rad tag, mounted at +90 deg
  EXPECT_TRUE(obs.unknown_ids.empty());
}

TEST(TagObservations, UnknownIdsAreIgnoredAndListed) {
  const std::vector dets{detection(5, {0.1, 0.2}, 0.0), detection(5, {0.5, 0.2}, 0.0), detection(3, {0, 0}, 0)};
  const auto m = mounts();
  const auto obs = vision::observe_tags(dets, camera(), m, {});
  EXPECT_EQ(obs.unknown_ids, std::vector<int>{5});
  EXPECT_TRUE(obs.robots[0].seen);
  EXPECT_FALSE(obs.robots[1].seen);
}

TEST(TagObservations, ARepeatedIdIsReportedAndGivesNoPose) {
  const std::vector dets{detection(7, {0.1, 0.2}, 0.0), detection(7, {0.5, 0.2}, 0.0),
                         detection(7, {0.5, -0.2}, 0.0)};
  const auto m = mounts();
  const auto obs = vision::observe_tags(dets, camera(), m, {});
  EXPECT_EQ(obs.duplicated_ids, std::vector<int>{7});
  EXPECT_TRUE(obs.robots[1].duplicated);
  EXPECT_FALSE(obs.robots[1].seen);
}

TEST(TagObservations, WeakDecodesAndOffPlaneTagsAreFiltered) {
  auto weak = detection(3, {0.1, 0.2}, 0.0);
  weak.decision_margin = 5.0;
  auto flipped = detection(7, {0.1, -0.2}, 0.0);
  flipped.hamming = 2;
  const auto m = mounts();
  vision::TagFilter f;
  f.min_decision_margin = 20.0;
  f.max_hamming = 1;
  auto obs = vision::observe_tags(std::vector{weak, flipped}, camera(), m, f);
  EXPECT_EQ(obs.filtered, 2);
  EXPECT_FALSE(obs.robots[0].seen || obs.robots[1].seen);
  // A tag on the floor read as if 0.08 m up: every edge shrinks by (2.5 - 0.08) / 2.5, 2.6 mm short.
  f.max_edge_rms = 0.002;
  obs = vision::observe_tags(std::vector{detection(3, {0.4, 0.2}, 0.0, 0.0)}, camera(), m, f);
  EXPECT_EQ(obs.filtered, 1);
  f.max_edge_rms = 0.004;
  obs = vision::observe_tags(std::vector{detection(3, {0.4, 0.2}, 0.0, 0.0)}, camera(), m, f);
  EXPECT_EQ(obs.filtered, 0);
}

TEST(TagObservations, FilterValidationNamesTheKey) {
  vision::TagFilter f;
  f.max_hamming = 3;
  try {
    vision::validate(f);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "tags.max_hamming: must be 0, 1 or 2, got 3");
  }
}
