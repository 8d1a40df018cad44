#include "smbc/sim/visibility.hpp"

#include <algorithm>
#include <cmath>

#include "smbc/core/format.hpp"

namespace smbc::sim {

namespace {

constexpr int kLattice = 7;

const ObstacleLook& look_of(const std::vector<ObstacleLook>& looks, std::size_t i) {
  static const ObstacleLook fallback{};
  return i < looks.size() ? looks[i] : fallback;
}

bool in_image(const calibration::Intrinsics& k, const Eigen::Vector2d& px) {
  return px.allFinite() && px.x() >= -0.5 && px.y() >= -0.5 && px.x() <= k.width - 0.5 && px.y() <= k.height - 0.5;
}

// Step 2 for one prism of `height`: p seen from the camera c is hidden when the segment's height
// where it last leaves the prism is below the top. cast(d, len): the distance from p along the
// floor direction d (length len) to the prism's boundary, nullopt when it misses within len.
template <class Cast>
bool hides(const Cast& cast, double height, const Eigen::Vector3d& p, const Eigen::Vector3d& c) {
  const Vec2 d = c.head<2>() - p.head<2>();
  const double len = d.norm();
  const auto hit = cast(d, len);
  return hit && p.z() + (c.z() - p.z()) * (len > 0.0 ? *hit / len : 0.0) < height;
}

bool shape_hides(const Shape& shape, double height, const Eigen::Vector3d& p, const Eigen::Vector3d& c) {
  const Vec2 q = p.head<2>();
  return hides(
      [&](const Vec2& d, double len) -> std::optional<double> {
        if (len < 1e-12) return contains(shape, q) ? std::optional<double>(0.0) : std::nullopt;  // straight below
        return cast_ray(shape, q, d / len, len);
      },
      height, p, c);
}

bool grid_hides(const core::OccupancyGrid& grid, double height, const Eigen::Vector3d& p, const Eigen::Vector3d& c) {
  return hides([&](const Vec2& d, double len) { return core::cast_ray(grid, p.head<2>(), std::atan2(d.y(), d.x()), len); },
               height, p, c);
}

}  // namespace

double tag_visible_fraction(const calibration::CameraModel& camera, const World& world, double t,
                            std::span<const RobotState> robots, std::size_t robot) {
  const RobotState& r = robots[robot];
  const auto corners = tag_corners(r);  // lb, rb, rt, lt
  const Eigen::Vector3d c = camera.position();
  const auto& k = camera.intrinsics();
  int seen = 0;
  for (int a = 0; a < kLattice; ++a)
    for (int b = 0; b < kLattice; ++b) {
      const double s = (a + 0.5) / kLattice, q = (b + 0.5) / kLattice;
      const Eigen::Vector3d p = corners[0] + s * (corners[1] - corners[0]) + q * (corners[3] - corners[0]);
      const auto px = camera.project(p);
      if (!px || !in_image(k, *px)) continue;
      bool hidden = false;
      for (std::size_t i = 0; i < world.obstacles.size() && !hidden; ++i)
        hidden = shape_hides(world.obstacles[i], look_of(world.obstacle_looks, i).height, p, c);
      for (std::size_t i = 0; i < world.moving.size() && !hidden; ++i)
        hidden = shape_hides(shape_at(world.moving[i], t), look_of(world.moving_looks, i).height, p, c);
      for (std::size_t i = 0; i < world.grids.size() && !hidden; ++i)
        hidden = grid_hides(world.grids[i], look_of(world.grid_looks, i).height, p, c);
      for (std::size_t j = 0; j < robots.size() && !hidden; ++j)
        if (j != robot)
          hidden = shape_hides(Circle{robots[j].pose.position(), robots[j].radius}, robots[j].look.height, p, c);
      if (!hidden) ++seen;
    }
  return static_cast<double>(seen) / (kLattice * kLattice);
}

std::optional<std::string> camera_coverage_problem(const Scenario& s, const calibration::CameraModel& camera) {
  double z = 0.0;
  for (const auto& r : s.robots) z = std::max(z, r.look.height);
  const Arena& a = s.world.arena;
  const std::array<Vec2, 4> corners{Vec2(a.xmin, a.ymin), Vec2(a.xmax, a.ymin), Vec2(a.xmax, a.ymax), Vec2(a.xmin, a.ymax)};
  constexpr int kSteps = 16;
  const auto& k = camera.intrinsics();
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i < kSteps; ++i) {
      const Vec2 p = corners[c] + (corners[(c + 1) % 4] - corners[c]) * (static_cast<double>(i) / kSteps);
      const auto px = camera.project({p.x(), p.y(), z});
      if (px && in_image(k, *px)) continue;
      using core::format_number;
      std::string where = i == 0 ? "corner" : "edge at";
      std::string text = "the camera does not see the arena's " + where + " (" + format_number(p.x(), 4) + ", " +
                         format_number(p.y(), 4) + ") at the tags' height " + format_number(z, 4) + " m";
      if (px)
        text += " (pixel (" + format_number(px->x(), 5) + ", " + format_number(px->y(), 5) + ") of " +
                std::to_string(k.width) + "x" + std::to_string(k.height) + ")";
      return text;
    }
  return std::nullopt;
}

}  // namespace smbc::sim
