// The synthetic overhead camera: a BGR frame of the world as a calibrated camera sees it, with
// ground truth. Per frame:
//   1. The scene is drawn on an ideal (distortion-free) pinhole canvas, `supersample` times the
//      image resolution and large enough to cover the distorted image: the floor (colour, grid
//      lines), flat distractors, then obstacles, grid blocks and robots from far to near (painter's
//      order), each a prism of its height: visible sides shaded, then the top. A robot's tag lies on
//      its top: a white quiet square, then the libapriltag pattern mapped by the plane's homography.
//      Polygon edges are anti-aliased at 1/16 px, each polygon drawn 0.7 canvas px inside its
//      outline, as cv::fillPoly's anti-aliasing spreads it that far out (so that shapes have their
//      true area in the image).
//   2. With exposure > 0 the canvas is the mean of `motion_samples` renders over [t - exposure, t]
//      (robots moved back along their velocity, moving obstacles at their times): motion blur.
//   3. Box-filtered down to the ideal image, then remapped through the lens distortion (the map is
//      computed once from CameraModel::undistort), so that straight edges bend as the lens bends them.
//   4. Lighting gradient and vignetting (one gain map), defocus blur, Gaussian noise (a window of a
//      pool drawn once, at an offset drawn per frame), JPEG artefacts.
// Deterministic for (seed, frame index).
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/calibration/tag_family.hpp"
#include "smbc/control/plant.hpp"
#include "smbc/sim/appearance.hpp"
#include "smbc/sim/world.hpp"

namespace smbc::sim {

struct RenderParams {
  Bgr floor_colour{165, 170, 175};  // light grey
  double grid_spacing = 0.5;        // m, floor grid lines; 0 = none
  Bgr grid_colour{135, 140, 145};
  int supersample = 2;              // canvas pixels per image pixel (1..4)
  double light_gradient = 0.15;     // relative brightness change from the left to the right edge
  double vignetting = 0.2;          // relative darkening at the image corners
  double noise_std = 2.0;           // grey levels, Gaussian, per channel
  double defocus_sigma = 0.0;       // px, Gaussian blur
  double exposure = 0.0;            // s, motion blur over [t - exposure, t]; 0 = none
  int motion_samples = 4;           // renders averaged when exposure > 0
  int jpeg_quality = 0;             // 0 = none, else 1..100: compression artefacts
  int distractors = 0;              // flat patches on the floor that are not obstacles
  std::uint64_t seed = 1;
};

// Throws std::invalid_argument naming the field ("render.supersample: must be 1..4, got 9").
void validate(const RenderParams& p);

struct RobotState {
  control::Pose2 pose;
  control::BodyVelocity velocity;  // for motion blur
  double radius = 0.1;             // m, body
  RobotLook look;
};

// The tag's four corners in the floor frame (calibration::tag_corners: libapriltag's order; the
// pattern's top row faces TagSpec::yaw from the robot's heading), at the height of the robot's top.
std::array<Eigen::Vector3d, 4> tag_corners(const RobotState& robot);

// Throws std::invalid_argument when the tag with its quiet border does not fit on the body disc.
void validate_tag_fits(const RobotLook& look, double body_radius, const std::string& what);

class Renderer {
 public:
  Renderer(const calibration::CameraModel& camera, const RenderParams& params);

  cv::Mat render(const World& world, double t, std::span<const RobotState> robots, std::uint64_t frame) const;

  // The tag corners of a robot in image pixels (distorted, OpenCV convention), libapriltag's order.
  std::array<Eigen::Vector2d, 4> tag_corners_px(const RobotState& robot) const;

  const calibration::CameraModel& camera() const { return camera_; }

 private:
  struct Canvas;
  void draw_scene(cv::Mat& canvas, const World& world, double t, std::span<const RobotState> robots) const;
  const calibration::TagImage& tag(const TagSpec& spec) const;

  calibration::CameraModel camera_;
  RenderParams params_;
  cv::Point2d canvas_origin_;  // ideal pixel of canvas pixel (0, 0)'s centre, before supersampling
  cv::Size ideal_size_;
  cv::Mat map1_, map2_;        // output pixel -> ideal pixel (empty: no distortion)
  cv::Mat gain_;               // CV_8UC3, lighting gradient x vignetting, 160 = 1
  cv::Mat noise_;              // CV_16SC3 pool, larger than the image; a window of it per frame
  mutable std::vector<calibration::TagImage> tags_;
};

}  // namespace smbc::sim
