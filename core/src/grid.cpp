// Occupancy grid ray casting and distance queries; the algorithms are described in grid.hpp.
#include "smbc/core/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "smbc/core/input_error.hpp"

namespace smbc::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// floor(v) as an int, saturated far outside any grid so that the cast is always defined.
int floor_to_int(double v) {
  constexpr double lim = 1e9;
  return static_cast<int>(std::floor(std::clamp(v, -lim, lim)));
}

// Gap between coordinate v and the closed interval [i, i + 1] (cell units).
double gap(int i, double v) { return std::max({static_cast<double>(i) - v, v - static_cast<double>(i + 1), 0.0}); }

}  // namespace

int OccupancyGrid::col_of(double x) const { return floor_to_int((x - origin_x) / resolution); }
int OccupancyGrid::row_of(double y) const { return floor_to_int((y - origin_y) / resolution); }

OccupancyGrid make_grid(double origin_x, double origin_y, double resolution, int width, int height) {
  OccupancyGrid g;
  g.origin_x = origin_x;
  g.origin_y = origin_y;
  g.resolution = resolution;
  g.width = width;
  g.height = height;
  g.cells.assign(static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0)), 0);
  validate(g);
  return g;
}

void crop(const OccupancyGrid& grid, Vec2 lo, Vec2 hi, OccupancyGrid& out) {
  const int c0 = std::clamp(grid.col_of(lo.x()), 0, grid.width), c1 = std::clamp(grid.col_of(hi.x()) + 1, c0, grid.width);
  const int r0 = std::clamp(grid.row_of(lo.y()), 0, grid.height), r1 = std::clamp(grid.row_of(hi.y()) + 1, r0, grid.height);
  out.origin_x = grid.origin_x + c0 * grid.resolution;
  out.origin_y = grid.origin_y + r0 * grid.resolution;
  out.resolution = grid.resolution;
  out.width = c1 - c0;
  out.height = r1 - r0;
  out.cells.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  for (int r = r0; r < r1; ++r) {
    const auto from = grid.cells.begin() + static_cast<std::ptrdiff_t>(r) * grid.width + c0;
    std::copy(from, from + out.width, out.cells.begin() + static_cast<std::ptrdiff_t>(r - r0) * out.width);
  }
}

void validate(const OccupancyGrid& grid) {
  if (!std::isfinite(grid.resolution) || grid.resolution <= 0.0)
    throw InputError::quantity("grid.resolution", "must be a positive number, got " + std::to_string(grid.resolution));
  if (!std::isfinite(grid.origin_x) || !std::isfinite(grid.origin_y))
    throw InputError::quantity("grid.origin", "must be finite");
  if (grid.width < 0)
    throw InputError::quantity("grid.width", "must not be negative, got " + std::to_string(grid.width));
  if (grid.height < 0)
    throw InputError::quantity("grid.height", "must not be negative, got " + std::to_string(grid.height));
  const std::size_t expected = static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height);
  if (grid.cells.size() != expected)
    throw InputError::quantity("grid.cells", "must hold width * height = " + std::to_string(expected) + " cells, got " +
                                                 std::to_string(grid.cells.size()));
}

std::optional<RayInterval> clip_ray_to_box(Vec2 box_min, Vec2 box_max, Vec2 origin, Vec2 dir, double max_range) {
  double t0 = 0.0;
  double t1 = max_range;
  for (int i = 0; i < 2; ++i) {
    if (dir[i] == 0.0) {
      if (origin[i] < box_min[i] || origin[i] > box_max[i]) return std::nullopt;
      continue;
    }
    const double inv = 1.0 / dir[i];
    double ta = (box_min[i] - origin[i]) * inv;
    double tb = (box_max[i] - origin[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return RayInterval{t0, t1};
}

std::optional<double> cast_ray(const OccupancyGrid& grid, Vec2 origin, double angle, double max_range) {
  if (std::isnan(max_range) || max_range < 0.0)
    throw std::invalid_argument("cast_ray: max_range must not be negative, got " + std::to_string(max_range));
  if (!std::isfinite(angle) || !origin.allFinite())
    throw std::invalid_argument("cast_ray: origin and angle must be finite");
  if (grid.width <= 0 || grid.height <= 0) return std::nullopt;

  // 1. Cell units.
  const double inv_res = 1.0 / grid.resolution;
  const Vec2 d(std::cos(angle), std::sin(angle));
  const Vec2 g0((origin.x() - grid.origin_x) * inv_res, (origin.y() - grid.origin_y) * inv_res);

  // 2. Clip to the grid.
  const auto clip = clip_ray_to_box(Vec2(0.0, 0.0), Vec2(grid.width, grid.height), g0, d, max_range * inv_res);
  if (!clip) return std::nullopt;

  // 3. Traverse. The entry point may lie on the grid's edge: clamp its cell into the grid.
  double t = clip->t_enter;
  const Vec2 entry = g0 + t * d;
  int col = std::clamp(floor_to_int(entry.x()), 0, grid.width - 1);
  int row = std::clamp(floor_to_int(entry.y()), 0, grid.height - 1);
  const int step_col = d.x() > 0.0 ? 1 : -1;
  const int step_row = d.y() > 0.0 ? 1 : -1;
  const double inv_dx = d.x() != 0.0 ? 1.0 / d.x() : 0.0;
  const double inv_dy = d.y() != 0.0 ? 1.0 / d.y() : 0.0;
  const int next_col_offset = d.x() > 0.0 ? 1 : 0;  // the boundary ahead of column c is c + 1 or c
  const int next_row_offset = d.y() > 0.0 ? 1 : 0;
  const std::uint8_t* cells = grid.cells.data();
  const std::size_t w = static_cast<std::size_t>(grid.width);

  for (;;) {
    // 4. First occupied cell: the ray entered it at t.
    if (cells[static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col)] != 0) return t * grid.resolution;
    const double tx = d.x() != 0.0 ? (static_cast<double>(col + next_col_offset) - g0.x()) * inv_dx : kInf;
    const double ty = d.y() != 0.0 ? (static_cast<double>(row + next_row_offset) - g0.y()) * inv_dy : kInf;
    if (tx < ty) {
      col += step_col;
      t = std::max(t, tx);
    } else {
      row += step_row;
      t = std::max(t, ty);
    }
    if (t > clip->t_exit || col < 0 || row < 0 || col >= grid.width || row >= grid.height) return std::nullopt;
  }
}

double distance_to_occupied(const OccupancyGrid& grid, Vec2 p, double search_radius) {
  if (std::isnan(search_radius) || search_radius < 0.0)
    throw std::invalid_argument("distance_to_occupied: search_radius must not be negative, got " +
                                std::to_string(search_radius));
  if (!p.allFinite()) throw std::invalid_argument("distance_to_occupied: point must be finite");
  if (grid.width <= 0 || grid.height <= 0) return kInf;

  const double inv_res = 1.0 / grid.resolution;
  const double gx = (p.x() - grid.origin_x) * inv_res;
  const double gy = (p.y() - grid.origin_y) * inv_res;
  const double gr = search_radius * inv_res;

  // Cells [i, i+1] that meet [v - gr, v + gr]: ceil(v - gr) - 1 <= i <= floor(v + gr).
  const int col_lo = std::max(0, floor_to_int(std::ceil(std::max(gx - gr, -1e9))) - 1);
  const int col_hi = std::min(grid.width - 1, floor_to_int(gx + gr));
  const int row_lo = std::max(0, floor_to_int(std::ceil(std::max(gy - gr, -1e9))) - 1);
  const int row_hi = std::min(grid.height - 1, floor_to_int(gy + gr));
  if (col_lo > col_hi || row_lo > row_hi) return kInf;

  double best2 = gr * gr;  // squared, cell units; candidates must not be farther than the radius
  bool found = false;
  const int col0 = std::clamp(floor_to_int(gx), col_lo, col_hi);
  const int row0 = std::clamp(floor_to_int(gy), row_lo, row_hi);
  const std::size_t w = static_cast<std::size_t>(grid.width);

  // Returns false once the rows in this direction cannot hold anything nearer.
  auto scan_row = [&](int row) {
    const double gap_y = gap(row, gy);
    const double gy2 = gap_y * gap_y;
    if (gy2 > best2) return false;
    const std::uint8_t* cells = grid.cells.data() + static_cast<std::size_t>(row) * w;
    // Outward from col0 in one direction: the first occupied cell is the nearest of the row there.
    auto scan = [&](int from, int to, int step) {
      for (int c = from; c != to + step; c += step) {
        const double gap_x = gap(c, gx);
        const double d2 = gap_x * gap_x + gy2;
        if (d2 > best2) return;
        if (cells[c] != 0) {
          best2 = d2;
          found = true;
          return;
        }
      }
    };
    if (col0 <= col_hi) scan(col0, col_hi, +1);
    if (col0 - 1 >= col_lo) scan(col0 - 1, col_lo, -1);
    return true;
  };

  auto done = [&] { return found && best2 == 0.0; };  // inside an occupied cell
  for (int r = row0; r <= row_hi && !done(); ++r)
    if (!scan_row(r)) break;
  for (int r = row0 - 1; r >= row_lo && !done(); --r)
    if (!scan_row(r)) break;
  return found ? std::sqrt(best2) * grid.resolution : kInf;
}

}  // namespace smbc::core
