// Nearest-hit ray casting and clearance over the whole world; see world.hpp.
#include "smbc/sim/world.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace smbc::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <class F>
void with_prefix(const std::string& prefix, F&& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    throw e.prefixed(prefix);
  }
}

Aabb shifted(Aabb box, const Vec2& offset) { return {box.min + offset, box.max + offset}; }

}  // namespace

void validate(const World& world) {
  const Arena& a = world.arena;
  if (!std::isfinite(a.xmin) || !std::isfinite(a.xmax) || !(a.xmin < a.xmax))
    throw core::InputError::quantity("arena", "xmin must be less than xmax, got " + core::format_number(a.xmin) +
                                                  " and " + core::format_number(a.xmax));
  if (!std::isfinite(a.ymin) || !std::isfinite(a.ymax) || !(a.ymin < a.ymax))
    throw core::InputError::quantity("arena", "ymin must be less than ymax, got " + core::format_number(a.ymin) +
                                                  " and " + core::format_number(a.ymax));
  auto within = [](const Vec2& p) { return p.cwiseAbs().maxCoeff() <= kMaxCoordinate; };
  const std::string limit = "must lie within +-" + core::format_number(kMaxCoordinate) + " m of the origin";
  if (!within({a.xmin, a.ymin}) || !within({a.xmax, a.ymax})) throw core::InputError::quantity("arena", limit);
  for (std::size_t i = 0; i < world.obstacles.size(); ++i)
    with_prefix("obstacles[" + std::to_string(i) + "].", [&] {
      validate(world.obstacles[i]);
      const Aabb b = bounds(world.obstacles[i]);
      if (!within(b.min) || !within(b.max)) throw core::InputError::quantity("shape", limit);
    });
  for (std::size_t i = 0; i < world.moving.size(); ++i)
    with_prefix("moving_obstacles[" + std::to_string(i) + "].", [&] {
      validate(world.moving[i]);
      for (const auto& p : world.moving[i].path)
        if (!within(p)) throw core::InputError::quantity("path", limit);
    });
  for (std::size_t i = 0; i < world.grids.size(); ++i)
    with_prefix("maps[" + std::to_string(i) + "].", [&] {
      const core::OccupancyGrid& g = world.grids[i];
      core::validate(g);
      if (!within(g.corner(0, 0)) || !within(g.corner(g.width, g.height))) throw core::InputError::quantity("extent", limit);
    });
}

WorldSnapshot::WorldSnapshot(const World& world, double t, std::span<const Circle> extra) : world_(&world) {
  items_.reserve(world.obstacles.size() + world.moving.size() + extra.size());
  for (const auto& s : world.obstacles) items_.push_back({&s, Circle{}, Vec2::Zero(), bounds(s)});
  for (const auto& m : world.moving) {
    const Vec2 at = position_at(m, t);
    items_.push_back({&m.shape, Circle{}, at, shifted(bounds(m.shape), at)});
  }
  for (const auto& c : extra) items_.push_back({nullptr, c, Vec2::Zero(), bounds(Shape{c})});
}

std::optional<double> WorldSnapshot::cast_ray(Vec2 origin, double angle, double max_range) const {
  if (std::isnan(max_range) || max_range < 0.0)
    throw core::InputError::quantity("cast_ray",
                                     "max_range must not be negative, got " + core::format_number(max_range));
  if (!origin.allFinite() || !std::isfinite(angle))
    throw core::InputError::quantity("cast_ray", "origin and angle must be finite");
  const Vec2 dir(std::cos(angle), std::sin(angle));
  double best = max_range;
  bool found = false;

  const Arena& a = world_->arena;
  if (a.walls) {
    // The walls are everything outside the open arena.
    if (!(origin.x() > a.xmin && origin.x() < a.xmax && origin.y() > a.ymin && origin.y() < a.ymax)) return 0.0;
    const auto clip = core::clip_ray_to_box(Vec2(a.xmin, a.ymin), Vec2(a.xmax, a.ymax), origin, dir, kInf);
    if (clip && clip->t_exit <= best) {
      best = clip->t_exit;
      found = true;
    }
  }

  for (const Item& item : items_) {
    if (!sim::cast_ray(item.box, origin, dir, best)) continue;  // misses the bounds, or farther than best
    const auto hit = item.shape ? sim::cast_ray(*item.shape, origin - item.offset, dir, best)
                                : sim::cast_ray(Shape{item.circle}, origin, dir, best);
    if (hit) {
      best = *hit;
      found = true;
      if (best == 0.0) return 0.0;
    }
  }

  for (const auto& grid : world_->grids) {
    if (const auto hit = core::cast_ray(grid, origin, angle, best)) {
      best = *hit;
      found = true;
    }
  }
  if (found) return best;
  return std::nullopt;
}

double WorldSnapshot::clearance(Vec2 p) const {
  if (!p.allFinite()) throw core::InputError::quantity("clearance", "point must be finite");
  double best = kInf;
  const Arena& a = world_->arena;
  if (a.walls) {
    // Minus the arena's signed distance: the distance to the nearest wall inside, negative outside.
    const Box arena{Vec2(0.5 * (a.xmin + a.xmax), 0.5 * (a.ymin + a.ymax)), Vec2(a.xmax - a.xmin, a.ymax - a.ymin), 0.0};
    best = -signed_distance(Shape{arena}, p);
  }
  for (const Item& item : items_) {
    // Outside its bounds, a shape is at least as far as the bounds.
    const double lower = distance(item.box, p);
    if (lower > 0.0 && lower >= best) continue;
    const double d = item.shape ? signed_distance(*item.shape, p - item.offset) : signed_distance(Shape{item.circle}, p);
    best = std::min(best, d);
  }
  // Grid distances are >= 0: they matter only while best is positive, and only up to best.
  for (const auto& grid : world_->grids) {
    if (!(best > 0.0)) break;
    best = std::min(best, core::distance_to_occupied(grid, p, std::min(best, kGridSearchRadius)));
  }
  if (!world_->grids.empty()) best = std::min(best, kGridSearchRadius);
  return best;
}

std::optional<double> cast_ray(const World& world, double t, Vec2 origin, double angle, double max_range,
                               std::span<const Circle> extra) {
  return WorldSnapshot(world, t, extra).cast_ray(origin, angle, max_range);
}

double clearance(const World& world, double t, Vec2 p, std::span<const Circle> extra) {
  return WorldSnapshot(world, t, extra).clearance(p);
}

}  // namespace smbc::sim
