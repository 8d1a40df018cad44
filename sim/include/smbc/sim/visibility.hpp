// What the camera sees: how much of a robot's tag (the ground truth's visible fraction, against
// which a tracker's detection rate is scored), and whether it covers the whole arena.
//   1. A 7 x 7 lattice of points on the tag's square (at the robot's top), each projected with
//      the camera model: outside the image, it is not seen.
//   2. A point P seen from the camera centre C is hidden when the segment C-P passes through a
//      prism (an obstacle of its look's height, a grid block, another robot's body). The segment
//      descends from C to P, so it is lowest inside a prism where it last leaves it: cast the 2-D
//      ray from P towards C (the first boundary it meets is that last exit) and compare the
//      segment's height there with the prism's.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/sim/scenario.hpp"
#include "smbc/sim/world.hpp"

namespace smbc::sim {

// In [0, 1]; 1: the whole tag is in the image and nothing stands between it and the camera.
double tag_visible_fraction(const calibration::CameraModel& camera, const World& world, double t,
                            std::span<const RobotState> robots, std::size_t robot);

// Coverage: a robot's tag stays within the arena (its body does, and the tag lies on the body), so
// the camera covers every reachable tag when it sees the arena's outline on the plane of the
// highest tag. Its corners and 15 points along each edge (a lens bends the image's border) are
// projected; the first outside the image is named, e.g. "the camera does not see the arena's
// corner (6, 4) at the tags' height 0.08 m (pixel (1302.5, -12.1) of 1280x720)". nullopt: all seen.
std::optional<std::string> camera_coverage_problem(const Scenario& s, const calibration::CameraModel& camera);

}  // namespace smbc::sim
