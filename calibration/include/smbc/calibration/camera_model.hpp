// The project's one camera model: pinhole intrinsics with OpenCV's lens distortion, and the
// camera's pose over the floor.
//
// Frames (REP-103 for the floor): floor x/y on the floor, z up. Camera (OpenCV): x right, y down,
// z along the optical axis. A camera looking straight down with its image x along floor +x has
// camera_from_world rotation diag(1, -1, -1): this is the one place where the image's mirror
// (v down) against the floor (y up) is handled; a counter-clockwise turn on the floor is
// clockwise in the image, and every conversion goes through project()/backproject().
//
// Pixels use OpenCV's convention: (0, 0) is the centre of the top-left pixel.
//
//   1. project: X_c = R X_w + t; x = X_c / Z_c; distort (plumb_bob: k1 k2 p1 p2 k3; rational:
//      + k4 k5 k6; fisheye: the ray's angle theta from the axis becomes theta (1 + k1 theta^2 + k2
//      theta^4 + k3 theta^6 + k4 theta^8)); u = fx x + cx, v = fy y + cy.
//   2. backproject: undistort the pixel (iteratively, as cv::undistortPoints), the ray from the
//      camera centre through it, intersected with the plane z = h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "smbc/core/names.hpp"

namespace smbc::calibration {

enum class DistortionModel {
  PlumbBob,  // 5 coefficients: k1, k2, p1, p2, k3 (all zero = no distortion)
  Rational,  // 8 coefficients: k1, k2, p1, p2, k3, k4, k5, k6
  Fisheye,   // 4 coefficients: k1..k4 of the equidistant model (cv::fisheye; ROS "equidistant")
};

std::size_t distortion_count(DistortionModel model);  // 5, 8 or 4

// The names in scenario files and on the command line, and those of ROS camera_info.
inline constexpr core::Names<DistortionModel, 3> kDistortionModelNames({{{DistortionModel::PlumbBob, "plumb_bob"},
                                                                         {DistortionModel::Rational, "rational"},
                                                                         {DistortionModel::Fisheye, "fisheye"}}});
inline constexpr core::Names<DistortionModel, 3> kRosDistortionModelNames(
    {{{DistortionModel::PlumbBob, "plumb_bob"},
      {DistortionModel::Rational, "rational_polynomial"},
      {DistortionModel::Fisheye, "equidistant"}}});

struct Intrinsics {
  int width = 0;   // px
  int height = 0;  // px
  double fx = 0.0, fy = 0.0;  // px
  double cx = 0.0, cy = 0.0;  // px
  DistortionModel model = DistortionModel::PlumbBob;
  std::vector<double> distortion = std::vector<double>(5, 0.0);  // 5 or 8, OpenCV order
};

// Throws core::InputError naming the field ("camera.fx: must be positive, got 0").
void validate(const Intrinsics& k);

// A synthetic overhead rig: the camera `height` m above the floor point `target`, its optical
// axis tilted `tilt` rad from straight down (toward floor -y of the image's up direction when
// yaw = 0, i.e. the camera sits south of its target and looks north-down), rotated `yaw` rad about
// the vertical (yaw = 0: image x along floor +x, image up along floor +y); horizontal field of view
// `hfov` rad; square pixels, principal point at the image centre, no distortion unless given.
struct OverheadRig {
  double height = 2.5;                            // m, camera centre above the floor
  double tilt = 0.0;                              // rad, 0 = looking straight down, < pi/2
  double yaw = 0.0;                               // rad
  double hfov = 1.2;                              // rad, horizontal field of view (0, pi)
  int width = 1280, height_px = 720;              // px
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  // m, floor point on the optical axis
  DistortionModel model = DistortionModel::PlumbBob;
  std::vector<double> distortion = std::vector<double>(5, 0.0);
};

class CameraModel {
 public:
  CameraModel(const Intrinsics& k, const Eigen::Isometry3d& camera_from_world);
  static CameraModel from_rig(const OverheadRig& rig);  // throws std::invalid_argument on an impossible rig

  const Intrinsics& intrinsics() const { return k_; }
  const Eigen::Isometry3d& camera_from_world() const { return T_cw_; }
  Eigen::Vector3d position() const;  // camera centre in the floor frame

  // Step 1: floor-frame point to distorted pixel; nullopt if it is not in front of the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world) const;
  // Step 1 without the lens distortion: the pixel of an ideal pinhole camera with the same K.
  std::optional<Eigen::Vector2d> project_ideal(const Eigen::Vector3d& world) const;
  // Lens distortion alone: ideal (undistorted) pixel <-> distorted pixel, same K. undistort
  // iterates to convergence and returns NaN where the inverse does not converge (far outside
  // the image, beyond where the distortion polynomial folds over).
  Eigen::Vector2d distort(const Eigen::Vector2d& ideal_pixel) const;
  Eigen::Vector2d undistort(const Eigen::Vector2d& pixel) const;
  // Step 2: distorted pixel to the point of the plane z = plane_z (m) it sees; nullopt when the
  // ray is parallel to the plane or meets it behind the camera.
  std::optional<Eigen::Vector3d> backproject(const Eigen::Vector2d& pixel, double plane_z) const;

 private:
  Intrinsics k_;
  Eigen::Isometry3d T_cw_;
};

// Calibration files: OpenCV FileStorage YAML with the keys OpenCV's calibration sample writes
// (image_width, image_height, camera_matrix, distortion_coefficients, avg_reprojection_error)
// plus ours for the floor pose: camera_from_world_rotation (3x3), camera_from_world_translation
// (3x1, m). Errors throw core::InputError naming the file and the key.
CameraModel load_camera_yaml(const std::filesystem::path& file);  // the floor pose is required

// The same file where the floor pose may be missing (after `smbc calibrate intrinsics`).
struct CalibrationFile {
  Intrinsics intrinsics;
  std::optional<Eigen::Isometry3d> camera_from_world;
  double avg_reprojection_error = -1.0;  // px; < 0: unknown
};
CalibrationFile load_calibration_yaml(const std::filesystem::path& file);
void save_calibration_yaml(const CalibrationFile& calibration, const std::filesystem::path& file);
void save_camera_yaml(const CameraModel& camera, const std::filesystem::path& file,
                      double avg_reprojection_error = -1.0);  // < 0: not written
// The text of such a file, for a caller that writes it with other files as one set.
std::string calibration_yaml_text(const CalibrationFile& calibration);

// ROS camera_info YAML (image_width, image_height, camera_name, camera_matrix, distortion_model,
// distortion_coefficients, rectification_matrix, projection_matrix): intrinsics only.
Intrinsics load_camera_info(const std::filesystem::path& file);
void save_camera_info(const Intrinsics& k, const std::filesystem::path& file, const std::string& camera_name = "smbc");
std::string camera_info_text(const Intrinsics& k, const std::string& camera_name = "smbc");

}  // namespace smbc::calibration
