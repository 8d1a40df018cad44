// Exact simulated range sensor: rays from the robot's centre cast on the world.
//   1. Bearings: the ray layout (core/ray_layout.hpp).
//   2. Per ray, in bearing order: with probability dropout the ray reads no hit; otherwise the
//      exact distance to the nearest surface (WorldSnapshot::cast_ray) plus Gaussian noise,
//      clamped to [0, max_range]; nothing within max_range reads no hit.
// The random draws are, per ray: one uniform (only when dropout > 0), then one normal (only
// when a surface was hit and noise_std > 0), so a seed gives one sequence of readings.
#pragma once

#include <random>
#include <span>
#include <vector>

#include "smbc/control/types.hpp"
#include "smbc/core/ray_layout.hpp"
#include "smbc/sim/world.hpp"

namespace smbc::sim {

// rays, fov, bearings, max_range: the layout; the rest: what each ray reads.
struct RangeSensorParams : core::RayLayout {
  double noise_std = 0.0;               // m, Gaussian on each hit
  double dropout = 0.0;                 // probability that a ray returns no hit
};

// Throws core::InputError naming the field, e.g. "sensor.max_range: must be positive, got 0".
void validate(const RangeSensorParams& params);

// One reading per bearing, in core::ray_bearings order. other_robots: the footprints of the other
// robots (not this one's). Validates params first.
std::vector<control::RangeReading> sense(const World& world, double t, const control::Pose2& pose,
                                         const RangeSensorParams& params, std::span<const Circle> other_robots,
                                         std::mt19937_64& rng);

// The same on a snapshot (one per tick, shared by all robots' sensors; it must already hold
// the other robots as its extra circles).
std::vector<control::RangeReading> sense(const WorldSnapshot& world, const control::Pose2& pose,
                                         const RangeSensorParams& params, std::mt19937_64& rng);

}  // namespace smbc::sim
