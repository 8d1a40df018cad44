// Loader for ROS map_server maps (a YAML file next to a PGM or PNG image).
//   1. Read the YAML keys: image (relative to the YAML's folder unless absolute), resolution
//      (m/cell), origin [x, y, yaw] (the floor position of the lower-left pixel's lower-left
//      corner; yaw must be 0), and the optional negate (0), occupied_thresh (0.65),
//      free_thresh (0.196) and mode (trinary or scale).
//   2. Read the image and reduce each pixel to one value as map_server does: the mean of its
//      colour channels (alpha ignored).
//   3. Occupancy p = (255 - value) / 255, or value / 255 when negate; occupied when
//      p > occupied_thresh. Everything else, unknown cells included, is free: the simulator
//      senses and collides with known obstacles only.
//   4. The image's row 0 is the top of the map (highest y); the grid's row 0 is the lowest y,
//      so rows are flipped.
#pragma once

#include <filesystem>

#include "smbc/core/grid.hpp"

namespace smbc::sim {

// Throws core::InputError naming the file, the key and what is wrong, e.g.
// "maps/a.yaml: key 'resolution': must be a positive number, got -1".
core::OccupancyGrid load_ros_map(const std::filesystem::path& yaml_file);

}  // namespace smbc::sim
