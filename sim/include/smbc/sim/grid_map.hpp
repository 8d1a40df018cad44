// Loader for ROS map_server maps (a YAML file next to a PGM or PNG image).
//   1. Read the YAML keys: image (relative to the YAML's folder unless absolute), resolution
//      (m/cell), origin [x, y, yaw] (the floor pose of the lower-left pixel's lower-left corner),
//      and the optional negate (0), occupied_thresh (0.65), free_thresh (0.196) and mode
//      (trinary, scale or raw).
//   2. Read the image (a regular file of at most core::kMaxImageFileBytes whose header says at most
//      core::kMaxInputImagePixels, checked before it is decoded) and reduce each pixel to one value
//      as map_server does: the mean of its colour channels (alpha ignored).
//   3. Occupancy p = (255 - value) / 255, or value / 255 when negate; in raw mode p = value / 100
//      for values up to 100 (above: unknown), negate ignored. Occupied when p > occupied_thresh.
//      Everything else, unknown cells included, is free: the simulator senses and collides with
//      known obstacles only.
//   4. The image's row 0 is the top of the map (highest y); the grid's row 0 is the lowest y,
//      so rows are flipped.
//   5. A non-zero yaw turns the map about its origin: it is resampled onto an axis-aligned grid of
//      the same resolution covering the turned map (at most twice kMaxInputImagePixels cells), each
//      occupied cell marking the cells under its centre, corners and edge midpoints.
#pragma once

#include <filesystem>

#include "smbc/core/grid.hpp"

namespace smbc::sim {

// Throws core::InputError naming the file, the key and what is wrong, e.g.
// "maps/a.yaml: key 'resolution': must be a positive number, got -1".
core::OccupancyGrid load_ros_map(const std::filesystem::path& yaml_file);

}  // namespace smbc::sim
