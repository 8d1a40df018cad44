// Robot poses on the floor from the corners of the AprilTags they carry.
//   1. Each corner pixel is undistorted and its ray intersected with the plane z = tag height
//      (CameraModel::backproject), not with the floor: a tag 0.1 m up, 1 m off the image centre,
//      seen from 2.5 m, lands 4 cm off on a floor homography (DESIGN.md, the loop, step 2).
//   2. The tag's centre is the mean of the four plane points (exact: they are the corners of the
//      square itself). Its yaw is the direction of its top row: the sum of its two upward edges
//      (lt - lb, rt - rb) and of its two rightward edges turned by +90 degrees, so that all four
//      edges vote and the pixel noise of one corner moves the yaw least.
//   3. The robot sits behind its tag: yaw_robot = yaw_tag - mount.yaw, and the centre is the tag
//      centre minus the mount offset turned into the floor by yaw_robot.
// The edge residual is the RMS difference of the four edge lengths from the tag's size: a tag
// assumed at the wrong height, or a false detection, shows there.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/control/types.hpp"

namespace smbc::vision {

// How a robot carries its tag (robots.yaml's look.tag and look.height).
struct TagMount {
  int id = 0;
  double size = 0.08;  // m, edge at the family's width_at_border (tag36h11: the black square)
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // m, tag centre in the robot frame
  double yaw = 0.0;     // rad, the tag's top row relative to the robot's heading
  double height = 0.08; // m, the plane of the tag above the floor
};

struct TagPose {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // m, floor frame
  double yaw = 0.0;                                  // rad, the direction the top row faces
  double edge_rms = 0.0;                             // m, edge lengths against the tag's size
};

// Steps 1-2. corners: distorted pixels in libapriltag's order (lb, rb, rt, lt). nullopt when a
// corner's ray does not meet the plane in front of the camera.
std::optional<TagPose> tag_pose_on_plane(const calibration::CameraModel& camera,
                                         const std::array<Eigen::Vector2d, 4>& corners, double plane_z,
                                         double tag_size);

// Step 3, and its inverse (where the robot's tag is, for searching it in the next frame).
control::Pose2 robot_pose_from_tag(const TagPose& tag, const TagMount& mount);
Eigen::Vector2d tag_centre_of(const control::Pose2& robot, const TagMount& mount);

}  // namespace smbc::vision
