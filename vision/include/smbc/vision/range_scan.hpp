// The virtual range sensor of a robot seen by the camera: the paper's d_i and r_hat_i read from
// the obstacle grid. The bearings and reach are the project's one ray layout (core::RayLayout, as
// the simulator's exact sensor uses it) and each ray is the one grid ray caster (core::cast_ray),
// so that a scan from the camera and a scan in the simulator differ only in what the grid holds.
#pragma once

#include <span>
#include <vector>

#include "smbc/control/types.hpp"
#include "smbc/core/grid.hpp"

namespace smbc::vision {

// One reading per bearing (rad, from the heading; core::ray_bearings), rays from the robot's
// centre into the grid, nothing seen beyond max_range (m). With walls the grid's edge is a wall
// where it lies, not in the outermost cells (which would read every wall a cell short): a ray that
// leaves the grid within max_range hits it there, and a robot outside the grid reads 0.
void scan_grid(const core::OccupancyGrid& grid, bool walls, const control::Pose2& pose,
               std::span<const double> bearings, double max_range, std::vector<control::RangeReading>& out);

}  // namespace smbc::vision
