// Tag detections to robot observations, one frame.
//   1. Detections that fail the filters (hamming bits corrected, decision margin) are dropped:
//      a weak decode is more likely a false tag than a robot.
//   2. An id that belongs to no robot is ignored (floor tags, other people's robots) and listed.
//   3. An id seen more than once in one frame is reported and gives that robot no observation:
//      averaging two places would invent a pose between them.
//   4. The rest give the robot's pose on the plane of its tag (tag_pose.hpp); a pose whose edge
//      residual exceeds the filter's bound is dropped as a false or occluded detection.
#pragma once

#include <span>
#include <vector>

#include "smbc/calibration/tag_detector.hpp"
#include "smbc/vision/tag_pose.hpp"

namespace smbc::vision {

struct TagFilter {
  int max_hamming = 1;               // bits corrected at most
  double min_decision_margin = 20.0; // libapriltag's decision margin, at least
  double max_edge_rms = 0.01;        // m, edge-length residual on the tag's plane, at most
};

// Throws core::InputError naming the field ("tags.max_hamming: ...").
void validate(const TagFilter& filter);

struct RobotObservation {
  bool seen = false;        // one detection passed every check
  bool duplicated = false;  // the robot's id was seen more than once (step 3)
  calibration::TagDetection detection;
  TagPose tag;
  control::Pose2 pose;      // the robot's, on the floor
};

struct TagObservations {
  std::vector<RobotObservation> robots;  // one per mount, in the mounts' order
  std::vector<int> unknown_ids;          // step 2, sorted
  std::vector<int> duplicated_ids;       // step 3, sorted
  int filtered = 0;                      // detections dropped by step 1 or 4
};

TagObservations observe_tags(std::span<const calibration::TagDetection> detections,
                             const calibration::CameraModel& camera, std::span<const TagMount> mounts,
                             const TagFilter& filter);

}  // namespace smbc::vision
