#include "smbc/vision/tag_observations.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "smbc/core/input_error.hpp"

namespace smbc::vision {

void validate(const TagFilter& f) {
  if (f.max_hamming < 0 || f.max_hamming > 2)
    throw core::InputError::quantity("tags.max_hamming", "must be 0, 1 or 2, got " + std::to_string(f.max_hamming));
  if (!(f.min_decision_margin >= 0.0) || !std::isfinite(f.min_decision_margin))
    throw core::InputError::quantity("tags.min_decision_margin", "must be a non-negative number");
  if (!(f.max_edge_rms > 0.0)) throw core::InputError::quantity("tags.max_edge_rms", "must be positive");
}

TagObservations observe_tags(std::span<const calibration::TagDetection> detections,
                             const calibration::CameraModel& camera, std::span<const TagMount> mounts,
                             const TagFilter& filter) {
  TagObservations out;
  out.robots.resize(mounts.size());
  std::unordered_map<int, std::size_t> robot_of;
  for (std::size_t i = 0; i < mounts.size(); ++i) robot_of.emplace(mounts[i].id, i);
  for (const auto& d : detections) {
    if (d.hamming > filter.max_hamming || d.decision_margin < filter.min_decision_margin) {
      ++out.filtered;
      continue;
    }
    const auto it = robot_of.find(d.id);
    if (it == robot_of.end()) {
      out.unknown_ids.push_back(d.id);
      continue;
    }
    RobotObservation& o = out.robots[it->second];
    if (o.seen || o.duplicated) {
      if (!o.duplicated) out.duplicated_ids.push_back(d.id);
      o.duplicated = true;
      o.seen = false;
      continue;
    }
    const TagMount& m = mounts[it->second];
    const auto tag = tag_pose_on_plane(camera, d.corners, m.height, m.size);
    if (!tag || tag->edge_rms > filter.max_edge_rms) {
      ++out.filtered;
      continue;
    }
    o.seen = true;
    o.detection = d;
    o.tag = *tag;
    o.pose = robot_pose_from_tag(*tag, m);
  }
  std::sort(out.unknown_ids.begin(), out.unknown_ids.end());
  out.unknown_ids.erase(std::unique(out.unknown_ids.begin(), out.unknown_ids.end()), out.unknown_ids.end());
  std::sort(out.duplicated_ids.begin(), out.duplicated_ids.end());
  return out;
}

}  // namespace smbc::vision
