#include "smbc/vision/tag_pose.hpp"

#include <cmath>

#include "smbc/core/angle.hpp"

namespace smbc::vision {

namespace {
Eigen::Vector2d rotated(const Eigen::Vector2d& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
}  // namespace

std::optional<TagPose> tag_pose_on_plane(const calibration::CameraModel& camera,
                                         const std::array<Eigen::Vector2d, 4>& corners, double plane_z,
                                         double tag_size) {
  std::array<Eigen::Vector2d, 4> p;
  for (int i = 0; i < 4; ++i) {
    const auto q = camera.backproject(corners[i], plane_z);
    if (!q || !q->allFinite()) return std::nullopt;
    p[i] = q->head<2>();
  }
  const auto& [lb, rb, rt, lt] = p;
  const Eigen::Vector2d up = (lt - lb) + (rt - rb);
  const Eigen::Vector2d right = (rb - lb) + (rt - lt);
  const Eigen::Vector2d dir = up + Eigen::Vector2d(-right.y(), right.x());
  TagPose pose;
  pose.centre = (lb + rb + rt + lt) / 4.0;
  pose.yaw = std::atan2(dir.y(), dir.x());
  double sq = 0.0;
  for (int i = 0; i < 4; ++i) sq += std::pow((p[(i + 1) % 4] - p[i]).norm() - tag_size, 2);
  pose.edge_rms = std::sqrt(sq / 4.0);
  return pose;
}

control::Pose2 robot_pose_from_tag(const TagPose& tag, const TagMount& mount) {
  const double yaw = core::wrap_angle(tag.yaw - mount.yaw);
  const Eigen::Vector2d c = tag.centre - rotated(mount.offset, yaw);
  return {c.x(), c.y(), yaw};
}

Eigen::Vector2d tag_centre_of(const control::Pose2& robot, const TagMount& mount) {
  return robot.position() + rotated(mount.offset, robot.yaw);
}

}  // namespace smbc::vision
