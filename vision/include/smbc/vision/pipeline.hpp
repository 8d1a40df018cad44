// The vision pipeline: one frame and its capture time in; per robot its status, pose, range scan,
// command and controller trace out, with the frame's obstacle grid. It sees only the frame, the
// calibration and the robots' config: the simulator (camera in the loop) and `smbc run` call it
// the same way, and it never sees a simulator's truth. Per frame:
//   1. The frame is checked (not empty, the calibration's size, 8 or 16 bits, grey or colour).
//   2. Every robot that is not lost has its tag predicted to the frame's time and searched at full
//      resolution in a window around it (regions_of_interest.hpp); the window of a robot missed
//      since it was last seen grows by twice its top speed times that time. The whole frame is
//      searched only on the first frame (at the windows' resolution); otherwise it is swept, one
//      band per frame, once every roi.full_frame_every frames with the detector's own decimation
//      and, while a robot is lost, once every roi.lost_search_every frames at the windows'
//      resolution: a lost robot stands still (its command is zero), so a small tag that
//      decimation misses would be missed in every frame. No frame pays for a whole search.
//   3. The corners of the robots' tags are refined by fitting each one's pattern to the pixels
//      (calibration/tag_refine.hpp): libapriltag's own corners tilt small tags turned a few degrees
//      off the pixel rows by up to half a degree. The detections become robot observations
//      (tag_observations.hpp), which update the trackers; a robot not observed is predicted, and
//      lost after tracker.lost_after.
//   4. Obstacles: colour classes, the robots' bodies masked out at their estimates, blobs
//      projected onto the planes of their classes' heights, into the obstacle grid.
//   5. Per robot: the pose is predicted to the time its command takes effect (t + latency), the
//      other robots that are not lost enter a copy of the grid within its reach as discs, the
//      range scan is read from it (with walls, the grid's edge is one), its hits shortened by
//      scan_margin, and the controller steps. A lost robot gets a zero command; the command is
//      given to its tracker, which predicts with it until the next frame (or, for recorded video,
//      the robot's velocity between its last two observations).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/calibration/tag_detector.hpp"
#include "smbc/calibration/tag_refine.hpp"
#include "smbc/control/controller.hpp"
#include "smbc/core/grid.hpp"
#include "smbc/core/ray_layout.hpp"
#include "smbc/vision/obstacles.hpp"
#include "smbc/vision/regions_of_interest.hpp"
#include "smbc/vision/tag_observations.hpp"
#include "smbc/vision/tracker.hpp"

namespace smbc::vision {

struct PipelineRobot {
  std::string name;
  TagMount tag;
  control::RobotConfig config;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  // m
};

struct PipelineParams {
  calibration::TagDetectorParams detector;  // for whole frames (its quad_decimate: 2)
  TagFilter tags;
  calibration::TagRefineParams refine;
  RoiParams roi;
  ObstacleParams obstacles;
  GridParams grid;
  bool walls = true;          // the grid's edge is a wall (the arena's edge; a camera does not see a table's edge)
  core::RayLayout sensor;
  // m, every hit of a scan reaches the controller this much shorter (not below 0): the grid reads
  // within about a cell of the truth either way, and a corner between two rays is not seen at all.
  double scan_margin = 0.01;
  TrackerParams tracker;
  control::ControllerParams controller;
  double latency = 0.0;       // s, from a frame's capture to its command taking effect at the robot
  // false for recorded video: the robots in it never got these commands, so the trackers predict
  // with the velocity of each robot's last two observations instead.
  bool robots_follow_commands = true;
  double nominal_dt = 1.0 / 30.0;  // s, the control period of the first frame (later: the frames' interval)
};

// Throws core::InputError naming the field.
void validate(const PipelineParams& params);

struct RobotOutput {
  TrackStatus status = TrackStatus::Lost;
  bool observed = false;       // its tag was found in this frame and accepted by the tracker
  bool duplicated = false;     // its id was seen more than once (no observation)
  control::Pose2 observation;  // valid when observed
  control::Pose2 pose;         // the estimate at the frame's time; valid unless lost
  control::Pose2 command_pose; // the estimate at t + latency, from which the command was computed
  std::vector<control::RangeReading> scan;
  control::ControlOutput control;  // zero wheels when lost or at the goal
};

struct FrameOutput {
  double t = 0.0;          // s, capture time
  bool whole_frame = false;        // searched whole (the first frame, or no regions of interest)
  std::vector<cv::Rect> windows;  // searched at full resolution
  std::vector<cv::Rect> bands;    // the sweeps' bands searched (periodic, then lost)
  std::vector<calibration::TagDetection> detections;  // robots' tags with their refined corners
  TagObservations tags;
  std::vector<ObstacleBlob> obstacles;
  core::OccupancyGrid grid;  // the obstacles of this frame, without the robots
  std::vector<RobotOutput> robots;  // in the order of the robots given
};

class Pipeline {
 public:
  // Throws core::InputError for bad parameters, an empty robot list or a repeated tag id.
  Pipeline(const calibration::CameraModel& camera, const PipelineParams& params, std::vector<PipelineRobot> robots);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Steps 1-5. Throws core::InputError for a frame that cannot be used (step 1) or a time that is
  // not finite or runs backwards; the pipeline's state is then unchanged.
  const FrameOutput& process(const cv::Mat& frame, double t);

  void set_goal(std::size_t robot, const Eigen::Vector2d& goal);
  const std::vector<PipelineRobot>& robots() const { return robots_; }
  const calibration::CameraModel& camera() const { return camera_; }
  const PipelineParams& params() const { return params_; }

 private:
  void detect(const cv::Mat& gray, double t);
  void refine_corners(const cv::Mat& gray);
  void observe(double t);
  void find_obstacles_in(const cv::Mat& bgr);
  void control_robots(double t, double dt);

  calibration::CameraModel camera_;
  PipelineParams params_;
  std::vector<PipelineRobot> robots_;
  std::vector<TagMount> mounts_;
  std::vector<calibration::TagImage> patterns_;  // per robot, its tag's
  std::vector<double> bearings_;
  std::unique_ptr<calibration::TagDetector> whole_detector_, window_detector_;
  int sweep_overlap_px_ = 0;
  std::vector<Tracker> trackers_;
  std::vector<control::Controller> controllers_;
  struct Seen {
    double t = 0.0;
    control::Pose2 pose;
  };
  std::vector<std::optional<Seen>> last_seen_, seen_before_;  // per robot, for !robots_follow_commands
  FrameOutput out_;
  core::OccupancyGrid scan_grid_;  // per robot: out_.grid within its reach, plus the other robots
  std::vector<control::MovingDisc> movers_;  // per robot: the other robots, for the ttc layer
  cv::Mat ignore_;
  long frames_ = 0;
  double last_t_ = 0.0;
};

}  // namespace smbc::vision
