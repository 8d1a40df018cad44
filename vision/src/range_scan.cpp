#include "smbc/vision/range_scan.hpp"

namespace smbc::vision {

void scan_grid(const core::OccupancyGrid& grid, const control::Pose2& pose, std::span<const double> bearings,
               double max_range, std::vector<control::RangeReading>& out) {
  out.resize(bearings.size());
  for (std::size_t i = 0; i < bearings.size(); ++i) {
    const auto d = core::cast_ray(grid, pose.position(), pose.yaw + bearings[i], max_range);
    out[i] = {bearings[i], d.value_or(0.0), d.has_value()};
  }
}

}  // namespace smbc::vision
