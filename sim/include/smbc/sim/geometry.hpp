// Exact 2-D shapes of the simulated world: circles, rotated boxes and simple polygons.
//
// Every shape is a closed set: its boundary belongs to it (contains is true there,
// signed_distance is 0, and a ray starting there reads 0).
//   1. Circle: rays by the quadratic |o + t u - c|^2 = r^2; distance |p - c| - r.
//   2. Box: the query is moved into the box's frame, where it is an axis-aligned box:
//      rays by the slab method (core::clip_ray_to_box, the same one the grid uses),
//      signed distance by the usual box formula (|max(q, 0)| + min(max(q.x, q.y), 0),
//      q = |p| - half size).
//   3. Polygon: rays by intersecting every edge; inside by the crossing-number test (good for
//      either winding); distance as the smallest distance to an edge, negative inside.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "smbc/control/types.hpp"

namespace smbc::sim {

using control::Vec2;

struct Circle {
  Vec2 center = Vec2::Zero();  // m
  double radius = 0.1;         // m
};

struct Box {
  Vec2 center = Vec2::Zero();  // m
  Vec2 size = Vec2(0.2, 0.2);  // m, full width along its own x, full height along its own y
  double yaw = 0.0;            // rad, CCW from the floor's +x to the box's x
};

struct Polygon {
  std::vector<Vec2> points;  // m; a simple polygon, either winding, closed implicitly
};

using Shape = std::variant<Circle, Box, Polygon>;

// Axis-aligned bounding box.
struct Aabb {
  Vec2 min = Vec2::Zero();
  Vec2 max = Vec2::Zero();
};

// A polygon has at most this many points: the simplicity check is quadratic in them.
inline constexpr std::size_t kMaxPolygonPoints = 10000;

// What makes `points` not a simple polygon (fewer than 3 or more than kMaxPolygonPoints points,
// a value not finite, no area, a repeated point, two edges that cross or touch), or nullopt.
std::optional<std::string> polygon_defect(const std::vector<Vec2>& points);

// Throws core::InputError naming the field: finite values, positive radius and size, a simple
// polygon (polygon_defect).
void validate(const Shape& shape);

// Distance along the ray origin + t * unit_dir (unit_dir of length 1) to the first boundary
// crossing, 0 when origin is inside (or on) the shape; nullopt when none within max_range (m).
std::optional<double> cast_ray(const Shape& shape, Vec2 origin, Vec2 unit_dir, double max_range);

// Exact signed distance from p to the shape's boundary: negative inside, 0 on it (m).
double signed_distance(const Shape& shape, Vec2 p);

// true when p is inside or on the boundary.
bool contains(const Shape& shape, Vec2 p);

Shape translated(const Shape& shape, Vec2 offset);

// Tight axis-aligned bounds.
Aabb bounds(const Shape& shape);

// Vertices of the outline, counter-clockwise for circles and boxes, as given for polygons;
// a circle gets circle_segments (>= 3) vertices on the circle.
std::vector<Vec2> outline(const Shape& shape, int circle_segments = 48);

// Aabb helpers, for culling.
// The entry distance of the ray into the box (0 if origin is inside), nullopt if it misses
// within max_range.
std::optional<double> cast_ray(const Aabb& box, Vec2 origin, Vec2 unit_dir, double max_range);
// Distance from p to the box, 0 inside: a lower bound on the distance to anything inside it.
double distance(const Aabb& box, Vec2 p);

}  // namespace smbc::sim
