// The overlay of `smbc run` (overlay.mp4 and the live window): what the pipeline saw and decided,
// drawn onto a copy of the frame in image pixels. Floor-frame quantities are projected by the
// camera model at the height where they are seen, point by point, so that they bend with the lens
// and lean with a tilted camera as the image does. Per frame, back to front:
//   1. Every robot that is not lost has its estimate appended to its trail (the oldest point
//      dropped beyond trail_length) and kept as its last pose, where it is labelled once lost.
//   2. Obstacle blobs: their top faces' outlines (already in pixels), filled translucent.
//   3. The regions of interest and the sweeps' bands searched (thin, dim), then every tag detection:
//      its quadrilateral, a dot on its first corner (libapriltag's order) and its id.
//   4. Per robot, trail first (at the tag height: where the drawn body is). Not lost: the goal as
//      a cross on the floor; the range rays from command_pose at ray_height, hits red to the hit
//      point, misses grey to max range; the body circle at the tag height in the status colour
//      (tracked green, predicted yellow) with its heading; F_obs (magenta, OA) and F_atr (cyan,
//      DTG) as arrows of fixed length (their magnitudes have arbitrary units, so only the
//      directions are shown; |F_obs| is in the label), phi_ref as a white line; the name and
//      status, A and B as text and as a bar (magenta A, cyan B). Lost: a red "LOST" label at the
//      last pose, if there is one. The selected robot is ringed in white and drawn thicker.
//   5. The header: a dark band with the frame time and the status counts.
#pragma once

#include <deque>
#include <optional>
#include <opencv2/core.hpp>
#include <vector>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/control/types.hpp"
#include "smbc/core/ray_layout.hpp"
#include "smbc/vision/pipeline.hpp"

namespace smbc::vision {

struct OverlayParams {
  int trail_length = 300;  // points per robot (10 s at 30 fps); 0 = no trail
  // m. The scan is read from the floor-plane obstacle grid (footprints), so its rays are drawn
  // near the floor: a hit lands where the obstacle stands on the floor in the image. At the tag
  // height it would be drawn r h / (H - h) further from the camera's nadir than it is (3.3 cm for
  // a point r = 1 m out, h = 8 cm, H = 2.5 m), off the base edge it hit; at 2 cm, 8 mm. 2 cm is
  // about where a real robot's range sensors sit.
  double ray_height = 0.02;
  bool rays = true;
  bool detections = true;
  bool windows = true;  // the regions of interest searched at full resolution, and the sweeps' bands
  bool obstacles = true;
  double arrow_length = 0.25;    // m on the floor, F_obs and F_atr
  double phi_ref_length = 0.35;  // m on the floor
  double fill_alpha = 0.35;      // opacity of the obstacle fill, [0, 1]
  double text_scale = 0.0;       // font scale; 0: from the image's height (0.45 at 720 px)
};

// Throws std::invalid_argument naming the field.
void validate(const OverlayParams& params);

// The colour of a robot's trail, goal and name (BGR): one of a few, by its index.
cv::Scalar robot_colour(std::size_t robot);

class Overlay {
 public:
  // robots and sensor as given to the Pipeline (Pipeline::robots(), Pipeline::params().sensor).
  // Throws std::invalid_argument for bad parameters.
  Overlay(const calibration::CameraModel& camera, std::vector<PipelineRobot> robots, core::RayLayout sensor,
          OverlayParams params = {});

  // Steps 1-5 onto bgr (CV_8UC3 of the camera's image size: a copy of the frame the pipeline
  // processed). selected_robot: the index of the robot to highlight, -1 (or out of range) for none.
  // Throws std::invalid_argument for another image or an output for another number of robots.
  void draw(cv::Mat& bgr, const FrameOutput& out, int selected_robot = -1);

  // As Pipeline::set_goal, so that the cross follows the pipeline's goal.
  void set_goal(std::size_t robot, const Eigen::Vector2d& goal);

  // Forgets the trails and last poses (a new video).
  void clear();

  const std::deque<Eigen::Vector2d>& trail(std::size_t robot) const { return tracks_.at(robot).trail; }
  // The pose a robot was last seen at (not lost), if ever.
  const std::optional<control::Pose2>& last_pose(std::size_t robot) const { return tracks_.at(robot).last; }
  // px, the rows of the header band (step 5), drawn last over whatever lies under it.
  int header_height() const { return header_height_; }
  const OverlayParams& params() const { return params_; }

 private:
  struct Track {
    std::deque<Eigen::Vector2d> trail;  // m, oldest first
    std::optional<control::Pose2> last;
  };

  calibration::CameraModel camera_;
  std::vector<PipelineRobot> robots_;
  core::RayLayout sensor_;
  OverlayParams params_;
  std::vector<Track> tracks_;
  double text_scale_ = 0.45;
  int header_height_ = 0;
};

}  // namespace smbc::vision
