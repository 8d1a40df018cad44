// Constant-speed motion along waypoints; the algorithm is described in moving_obstacle.hpp.
#include "smbc/sim/moving_obstacle.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace smbc::sim {
namespace {

struct State {
  Vec2 position;
  Vec2 velocity;
};

State state_at(const MovingObstacle& ob, double t) {
  const auto& path = ob.path;
  if (path.empty()) throw core::InputError::quantity("moving_obstacle.path", "must have at least 2 waypoints, got 0");
  const State still{path.front(), Vec2::Zero()};
  if (path.size() == 1 || !(t > ob.start_time) || !(ob.speed > 0.0)) return still;

  const bool loop = ob.mode == MovingObstacle::Mode::Loop;
  const std::size_t n = path.size();
  const std::size_t segments = loop ? n : n - 1;
  auto seg_start = [&](std::size_t k) { return path[k]; };
  auto seg_end = [&](std::size_t k) { return path[(k + 1) % n]; };
  double length = 0.0;
  for (std::size_t k = 0; k < segments; ++k) length += (seg_end(k) - seg_start(k)).norm();
  if (!(length > 0.0)) return still;

  // 2. Arc length along the (closed or out-and-back) path.
  double s = ob.speed * (t - ob.start_time);
  bool backwards = false;
  if (loop) {
    s = std::fmod(s, length);
  } else {
    s = std::fmod(s, 2.0 * length);
    if (s >= length) {
      s = 2.0 * length - s;
      backwards = true;
    }
  }

  // 3. The segment being left: forwards the one starting at or before s, backwards the one
  // ending at or after s.
  double before = 0.0;
  std::size_t last_nonzero = 0;
  for (std::size_t k = 0; k < segments; ++k) {
    const Vec2 a = seg_start(k);
    const Vec2 e = seg_end(k) - a;
    const double len = e.norm();
    if (len <= 0.0) continue;
    last_nonzero = k;
    const double after = before + len;
    if (backwards ? s <= after : s < after) {
      const double f = std::clamp((s - before) / len, 0.0, 1.0);
      return {a + f * e, (backwards ? -ob.speed : ob.speed) / len * e};
    }
    before = after;
  }
  // Rounding put s at the very end: the end of the last segment.
  const Vec2 a = seg_start(last_nonzero);
  const Vec2 e = seg_end(last_nonzero) - a;
  return {a + e, (backwards ? -ob.speed : ob.speed) / e.norm() * e};
}

}  // namespace

void validate(const MovingObstacle& ob) {
  if (ob.path.size() < 2)
    throw core::InputError::quantity("moving_obstacle.path",
                                     "must have at least 2 waypoints, got " + std::to_string(ob.path.size()));
  for (const auto& p : ob.path)
    if (!p.allFinite()) throw core::InputError::quantity("moving_obstacle.path", "waypoints must be finite");
  if (!std::isfinite(ob.speed) || ob.speed < 0.0)
    throw core::InputError::quantity("moving_obstacle.speed",
                                     "must be a non-negative number, got " + core::format_number(ob.speed));
  if (!std::isfinite(ob.start_time))
    throw core::InputError::quantity("moving_obstacle.start_time",
                                     "must be finite, got " + core::format_number(ob.start_time));
  try {
    validate(ob.shape);
  } catch (const core::InputError& e) {
    throw e.prefixed("moving_obstacle.shape.");
  }
}

Vec2 position_at(const MovingObstacle& ob, double t) { return state_at(ob, t).position; }

Vec2 velocity_at(const MovingObstacle& ob, double t) { return state_at(ob, t).velocity; }

Shape shape_at(const MovingObstacle& ob, double t) { return translated(ob.shape, position_at(ob, t)); }

}  // namespace smbc::sim
