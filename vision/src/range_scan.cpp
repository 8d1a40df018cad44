#include "smbc/vision/range_scan.hpp"

#include <cmath>

namespace smbc::vision {

void scan_grid(const core::OccupancyGrid& grid, bool walls, const control::Pose2& pose,
               std::span<const double> bearings, double max_range, std::vector<control::RangeReading>& out) {
  out.resize(bearings.size());
  const core::Vec2 lo = grid.corner(0, 0), hi = grid.corner(grid.width, grid.height);
  const core::Vec2 origin = pose.position();
  const bool inside = (origin.array() >= lo.array()).all() && (origin.array() <= hi.array()).all();
  for (std::size_t i = 0; i < bearings.size(); ++i) {
    const double angle = pose.yaw + bearings[i];
    std::optional<double> d = core::cast_ray(grid, origin, angle, max_range);
    if (walls && !d) {
      if (!inside) {
        d = 0.0;
      } else if (const auto span = core::clip_ray_to_box(lo, hi, origin, {std::cos(angle), std::sin(angle)}, max_range);
                 span && span->t_exit < max_range) {
        d = span->t_exit;
      }
    }
    out[i] = {bearings[i], d.value_or(0.0), d.has_value()};
  }
}

}  // namespace smbc::vision
