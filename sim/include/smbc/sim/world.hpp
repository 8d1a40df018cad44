// The simulated world: an arena, static shapes, moving obstacles and occupancy grids, with the
// exact range and clearance queries that the sensors and the collision check use.
//   1. A WorldSnapshot freezes the world at one time t: moving obstacles are placed, every
//      shape gets its axis-aligned bounds, and the extra circles (the other robots) are added.
//      It only refers to the world's shapes (it copies no polygon), so build it once per tick
//      and cast every ray of every sensor against it.
//   2. Rays: the nearest hit over the arena walls, the shapes and the grids. A shape is tested
//      exactly only when the ray meets its bounds nearer than the best hit so far.
//   3. Clearance: the smallest signed distance over the walls and the shapes (a shape is tested
//      only when its bounds are nearer than the best so far), then the grids, searched only as
//      far as that best distance (and kGridSearchRadius at most, which caps the clearance).
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "smbc/calibration/floor_pose.hpp"
#include "smbc/core/grid.hpp"
#include "smbc/sim/appearance.hpp"
#include "smbc/sim/geometry.hpp"
#include "smbc/sim/moving_obstacle.hpp"

namespace smbc::sim {

// Every coordinate of a world lies within +-kMaxCoordinate (m): beyond, squared distances lose
// the precision that contact tests need, and near 1e154 they overflow.
inline constexpr double kMaxCoordinate = 1e6;

struct Arena {
  double xmin = 0.0, ymin = 0.0, xmax = 5.0, ymax = 5.0;  // m
  bool walls = true;  // the arena boundary is a wall for sensing and collision
};

struct World {
  Arena arena;
  std::vector<Shape> obstacles;                 // static
  std::vector<MovingObstacle> moving;
  std::vector<core::OccupancyGrid> grids;
  // For the renderer only; entries missing at the end take ObstacleLook's defaults.
  std::vector<ObstacleLook> obstacle_looks;     // per static obstacle
  std::vector<ObstacleLook> moving_looks;       // per moving obstacle
  std::vector<ObstacleLook> grid_looks;         // per grid (every occupied cell is a block)
  calibration::FloorTags floor_tags;            // drawn flat on the floor; not obstacles
};

// Grid cells are searched this far from a point for clearance (m): in a world with a grid, a
// clearance above it is reported as this (a lower bound).
inline constexpr double kGridSearchRadius = 2.0;

// Throws std::invalid_argument naming the field (arena extents finite with xmin < xmax and
// ymin < ymax, every shape, moving obstacle and grid valid).
void validate(const World& world);

class WorldSnapshot {
 public:
  // Refers to world and extra: both must outlive the snapshot.
  WorldSnapshot(const World& world, double t, std::span<const Circle> extra = {});

  // See cast_ray(const World&, ...).
  std::optional<double> cast_ray(Vec2 origin, double angle, double max_range) const;
  // See clearance(const World&, ...).
  double clearance(Vec2 p) const;

 private:
  struct Item {
    const Shape* shape = nullptr;  // null: circle stands for itself
    Circle circle;                 // used when shape is null
    Vec2 offset = Vec2::Zero();    // where the shape is placed (moving obstacles)
    Aabb box;                      // bounds, placed
  };
  const World* world_;
  std::vector<Item> items_;
};

// Distance (m) along the ray from origin at angle (rad, CCW from +x) to the nearest surface:
// arena walls, static shapes, moving obstacles at time t (s), grids, and extra circles (the
// other robots). 0 when origin is inside any of them (or outside a walled arena); nullopt when
// nothing within max_range (m).
std::optional<double> cast_ray(const World& world, double t, Vec2 origin, double angle, double max_range,
                               std::span<const Circle> extra = {});

// Distance (m) from p to the nearest obstacle surface, walls included; negative when p is
// inside a shape or outside a walled arena. Inside an occupied grid cell it is 0 (grids give
// no depth). In a world with a grid map at most kGridSearchRadius (nothing nearer: at least that
// far); +infinity only when there is nothing at all (no walls, no shapes, no grid).
double clearance(const World& world, double t, Vec2 p, std::span<const Circle> extra = {});

}  // namespace smbc::sim
