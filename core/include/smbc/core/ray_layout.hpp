// The rays of a range sensor, their bearings and reach, shared by the simulator's exact sensor
// and the virtual sensor that reads an obstacle grid from the camera (vision/range_scan.hpp).
//   1. Given bearings, used as they are.
//   2. Otherwise `rays` evenly spaced over a full ring starting at the heading (fov >= 2 pi),
//   3. or over fov centred on the heading with both ends included (one ray: the heading).
#pragma once

#include <numbers>
#include <vector>

namespace smbc::core {

// At most this many rays (checked before the bearings are made): 2D lidars have a few thousand.
inline constexpr int kMaxRays = 100000;

struct RayLayout {
  int rays = 16;                        // evenly spaced over fov
  double fov = 2.0 * std::numbers::pi;  // rad; full ring if >= 2 pi, else centred on the heading, ends included
  std::vector<double> bearings;         // rad, CCW from the heading; if non-empty, overrides rays / fov
  double max_range = 0.8;               // m, nothing farther is seen
};

// Throws InputError naming the quantity (rays, fov, bearings, max_range).
void validate(const RayLayout& layout);

// The bearings (rad, CCW from the heading, wrapped into (-pi, pi] unless given explicitly).
std::vector<double> ray_bearings(const RayLayout& layout);

}  // namespace smbc::core
