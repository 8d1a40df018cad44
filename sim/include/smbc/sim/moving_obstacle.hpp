// An obstacle that moves at constant speed along a polyline of waypoints.
//   1. Before start_time it waits at path[0]; after it, it has travelled s = speed * (t - start_time).
//   2. Loop: the path is closed from the last waypoint back to the first, and s is taken modulo
//      its length. BackAndForth: it runs to the last waypoint and back, period twice the length.
//   3. The arc length s is located on its segment; velocity is speed along that segment (its
//      sign reversed on the way back). Zero-length segments are skipped.
#pragma once

#include <vector>

#include "smbc/sim/geometry.hpp"
#include "smbc/core/names.hpp"

namespace smbc::sim {

struct MovingObstacle {
  Shape shape;             // defined around the origin (0, 0); placed at the path position
  std::vector<Vec2> path;  // >= 2 waypoints, m
  double speed = 0.2;      // m/s, >= 0
  enum class Mode { Loop, BackAndForth } mode = Mode::BackAndForth;
  static constexpr core::Names<Mode, 2> kModeNames{{{{Mode::Loop, "loop"}, {Mode::BackAndForth, "back-and-forth"}}}};
  double start_time = 0.0;  // s, waits at path[0] before this
};

// Throws std::invalid_argument naming the field (path has >= 2 finite waypoints, speed finite
// and >= 0, start_time finite, shape valid).
void validate(const MovingObstacle& obstacle);

// Position of the shape's origin at time t (s). Throws std::invalid_argument for an empty path.
Vec2 position_at(const MovingObstacle& obstacle, double t);
// Velocity (m/s) at time t: zero while waiting; on a waypoint, that of the segment it leaves.
Vec2 velocity_at(const MovingObstacle& obstacle, double t);
// The shape placed at position_at(obstacle, t).
Shape shape_at(const MovingObstacle& obstacle, double t);

}  // namespace smbc::sim
