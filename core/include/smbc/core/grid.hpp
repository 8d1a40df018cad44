// Occupancy grid on the floor, and the project's one grid ray caster.
//
// cast_ray (Amanatides and Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing",
// Eurographics 1987):
//   1. Work in cell units: g = (p - origin) / resolution, so that cell (c, r) is [c, c+1) x [r, r+1).
//   2. Clip the ray to the grid's rectangle [0, width] x [0, height] (clip_ray_to_box); a ray that
//      misses it, or enters it beyond max_range, sees nothing.
//   3. Visit the cells the ray crosses in order: at each step move into the neighbour across the
//      nearer of the next vertical and the next horizontal cell boundary. The parameter of that
//      boundary is computed from the cell index each time (not accumulated), so long rays do
//      not drift.
//   4. The first occupied cell gives the distance at which the ray entered it: the boundary of
//      the cell, or 0 when the ray starts inside it.
// A point on the line between two cells belongs to the cell above / to the right (as for
// col_of / row_of), so a ray running exactly along a cell boundary sees only those cells;
// such grazing contacts have measure zero and are otherwise resolved either way.
//
// distance_to_occupied: rows are scanned outwards from the point's row, and inside each row the
// columns outwards from the point's column; in one row only the first occupied cell on each side
// can be the nearest, and the scan stops as soon as the gap to the next row or column alone is
// no smaller than the best distance found.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace smbc::core {

using Vec2 = Eigen::Vector2d;

struct OccupancyGrid {
  double origin_x = 0.0;            // m, floor position of the lower-left corner of cell (0, 0)
  double origin_y = 0.0;            // m
  double resolution = 0.05;         // m per cell (side of a square cell)
  int width = 0;                    // cells along x (columns)
  int height = 0;                   // cells along y (rows)
  std::vector<std::uint8_t> cells;  // row-major, row 0 = lowest y; 1 = occupied, 0 = free

  bool in_bounds(int col, int row) const { return col >= 0 && row >= 0 && col < width && row < height; }
  // Out of bounds = false (free).
  bool occupied(int col, int row) const {
    return in_bounds(col, row) &&
           cells[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)] != 0;
  }
  // Precondition: in_bounds(col, row).
  void set(int col, int row, bool occupied_cell) {
    cells[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)] =
        occupied_cell ? 1 : 0;
  }
  // The floor position of the lower-left corner of cell (col, row); col = width gives the right edge.
  Vec2 corner(int col, int row) const { return {origin_x + col * resolution, origin_y + row * resolution}; }
  // Index of the column / row holding floor coordinate x / y (may be out of bounds).
  int col_of(double x) const;
  int row_of(double y) const;
};

// A grid of width x height free cells.
OccupancyGrid make_grid(double origin_x, double origin_y, double resolution, int width, int height);

// The whole cells of `grid` that meet [lo, hi] (m), clipped to the grid, into `out` (its buffer
// reused): the same lattice, so that a ray inside the window reads what it reads in the grid. Empty
// (0 x 0) when the box misses the grid.
void crop(const OccupancyGrid& grid, Vec2 lo, Vec2 hi, OccupancyGrid& out);

// Throws InputError naming the quantity (grid.resolution, ...): resolution positive and finite, origin finite,
// width and height non-negative, cells.size() == width * height.
void validate(const OccupancyGrid& grid);

// The part [t_enter, t_exit] of the ray origin + t * dir, 0 <= t <= max_range, that lies in the
// closed axis-aligned box [box_min, box_max] (slab method); nullopt when they do not meet.
// dir need not be unit length (t is then in units of |dir|); a zero component is handled.
struct RayInterval {
  double t_enter = 0.0;
  double t_exit = 0.0;
};
std::optional<RayInterval> clip_ray_to_box(Vec2 box_min, Vec2 box_max, Vec2 origin, Vec2 dir, double max_range);

// Distance (m) along the ray from origin at angle (rad, CCW from +x) to the boundary of the first
// occupied cell; 0 when origin is inside an occupied cell; nullopt when no occupied cell is
// entered within max_range (m, may be +infinity). Throws std::invalid_argument for a NaN or
// negative max_range or a non-finite origin or angle.
std::optional<double> cast_ray(const OccupancyGrid& grid, Vec2 origin, double angle, double max_range);

// Exact Euclidean distance (m) from p to the nearest occupied cell, each cell a closed square
// (0 when p is inside one). Only cells within search_radius (m, may be +infinity) of p are
// considered: +infinity when there is none.
double distance_to_occupied(const OccupancyGrid& grid, Vec2 p, double search_radius);

}  // namespace smbc::core
