// The camera's pose over the floor, from points whose floor positions are known: the corners of
// AprilTags laid on the floor (floor.yaml, the way Robotarium and RoboCup mark their fields) or
// listed pixel/floor pairs.
//   1. The pixels undistorted with the camera model (any lens model), then perspective-n-point on
//      the ideal pixels (OpenCV's SQPnP, for planar and non-planar points alike), refined with
//      Levenberg-Marquardt on the reprojection error.
//   2. Report, per point, the floor error: the pixel back-projected onto the point's plane
//      (CameraModel::backproject), against its known floor position, in millimetres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "smbc/calibration/camera_model.hpp"

namespace smbc::calibration {

struct FloorTag {
  int id = 0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // m, floor frame
  double yaw = 0.0;   // rad, the direction the tag's top row faces
  double size = 0.1;  // m, edge at the family's width_at_border (tag36h11: the black square)
};

struct FloorTags {
  std::string family = "tag36h11";
  std::vector<FloorTag> tags;
};

// floor.yaml: {family: tag36h11, tags: [{id: 0, x: 0.5, y: 0.5, yaw_deg: 0, size: 0.1}, ...]}.
// Throws core::InputError "FILE: key 'tags[2].size': must be positive, got -1" style errors.
FloorTags load_floor_tags(const std::filesystem::path& file);

// Pixel/floor pairs: {points: [{pixel: [u, v], floor: [x, y]} or floor: [x, y, z], ...]}.
struct FloorCorrespondence {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();   // px, distorted, OpenCV convention
  Eigen::Vector3d floor = Eigen::Vector3d::Zero();   // m
};
std::vector<FloorCorrespondence> load_point_pairs(const std::filesystem::path& file);

struct FloorFit {
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  std::size_t points = 0;
  double rms_px = 0.0;  // reprojection error
  double rms_mm = 0.0;  // floor error (step 2)
  double max_mm = 0.0;
};

// Steps 1-2. Throws std::runtime_error with the cause: fewer than 4 points, all on a line.
FloorFit solve_floor_pose(const Intrinsics& k, const std::vector<FloorCorrespondence>& points);

// Step 2 alone, for a saved calibration (camera_from_world of the result is the camera's).
FloorFit evaluate_floor_pose(const CameraModel& camera, const std::vector<FloorCorrespondence>& points);

}  // namespace smbc::calibration
