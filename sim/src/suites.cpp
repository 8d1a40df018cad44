#include "smbc/sim/suites.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "smbc/core/grid_search.hpp"

namespace smbc::sim {

namespace {

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
int uniform_int(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

// A scenario with the defaults (the paper's robot, sensor and controller), no robot yet.
Scenario base(const std::string& name, const Arena& arena, double duration) {
  Scenario s;
  s.name = name;
  s.description = "generated: " + name;
  s.world.arena = arena;
  s.duration = duration;
  return s;
}

RobotSpec robot(const std::string& name, Vec2 start, Vec2 goal) {
  RobotSpec r;
  r.name = name;
  const Vec2 d = goal - start;
  r.start = {start.x(), start.y(), std::atan2(d.y(), d.x())};
  r.goal = goal;
  return r;
}

// Whether the body at p keeps `margin` beyond its radius from every shape.
bool clear_at(const World& w, Vec2 p, double radius, double margin) { return clearance(w, 0.0, p) > radius + margin; }

Shape random_shape(Rng& rng, Vec2 at) {
  if (uniform(rng, 0.0, 1.0) < 0.5) return Circle{at, uniform(rng, 0.1, 0.3)};
  return Box{at, Vec2(uniform(rng, 0.15, 0.5), uniform(rng, 0.15, 0.5)), uniform(rng, 0.0, std::numbers::pi)};
}

Scenario random_field(Rng& rng, const std::string& name) {
  Scenario s = base(name, Arena{0, 0, 6, 6, true}, 90.0);
  const Vec2 start(0.5, uniform(rng, 1.0, 5.0)), goal(5.5, uniform(rng, 1.0, 5.0));
  s.robots = {robot("a", start, goal)};
  const int n = uniform_int(rng, 15, 30);
  while (static_cast<int>(s.world.obstacles.size()) < n) {
    const Shape shape = random_shape(rng, Vec2(uniform(rng, 1.2, 4.8), uniform(rng, 0.3, 5.7)));
    // Starts and goals keep 0.3 m beyond the body.
    if (signed_distance(shape, start) > 0.4 && signed_distance(shape, goal) > 0.4) s.world.obstacles.push_back(shape);
  }
  return s;
}

Scenario rooms(Rng& rng, const std::string& name) {
  Scenario s = base(name, Arena{0, 0, 6, 4, true}, 90.0);
  const Vec2 start(0.5, uniform(rng, 0.5, 3.5)), goal(5.5, uniform(rng, 0.5, 3.5));
  s.robots = {robot("a", start, goal)};
  for (const double x : {2.0, 4.0}) {
    const double width = uniform(rng, 0.5, 0.8);
    const double lo = uniform(rng, 0.2, 3.8 - width), hi = lo + width;  // the door: y in [lo, hi]
    s.world.obstacles.push_back(Box{Vec2(x, lo / 2.0), Vec2(0.1, lo), 0.0});
    s.world.obstacles.push_back(Box{Vec2(x, (hi + 4.0) / 2.0), Vec2(0.1, 4.0 - hi), 0.0});
  }
  // Up to two discs in each room, clear of the walls' doors, the start and the goal.
  for (const auto& [x0, x1] : {std::pair{0.9, 1.6}, std::pair{2.4, 3.6}, std::pair{4.4, 5.1}}) {
    const int n = uniform_int(rng, 0, 2);
    for (int i = 0; i < n; ++i) {
      const Circle c{Vec2(uniform(rng, x0, x1), uniform(rng, 0.4, 3.6)), uniform(rng, 0.1, 0.25)};
      if ((c.center - start).norm() > c.radius + 0.4 && (c.center - goal).norm() > c.radius + 0.4)
        s.world.obstacles.push_back(c);
    }
  }
  return s;
}

Scenario moving(Rng& rng, const std::string& name, double v_max) {
  Scenario s = base(name, Arena{0, 0, 6, 4, true}, 90.0);
  s.robots = {robot("a", Vec2(0.5, 2.0), Vec2(5.5, 2.0))};
  const int n = uniform_int(rng, 2, 4);
  for (int i = 0; i < n; ++i) {
    MovingObstacle m;
    const double x = 1.5 + 3.0 * (i + uniform(rng, 0.2, 0.8)) / n;
    m.shape = Circle{Vec2::Zero(), uniform(rng, 0.1, 0.2)};
    // Across the line, from one side or the other, so that it meets the robot on either side.
    m.path = {Vec2(x, 0.35), Vec2(x, 3.65)};
    if (uniform(rng, 0.0, 1.0) < 0.5) std::swap(m.path[0], m.path[1]);
    m.speed = uniform(rng, 0.3, 1.0) * v_max;
    m.start_time = uniform(rng, 0.0, 6.0);
    s.world.moving.push_back(m);
  }
  return s;
}

Scenario swaps(int k, Rng& rng, const std::string& name) {
  const int n = 2 + 2 * (k % 8);
  Scenario s = base(name, Arena{0, 0, 6, 6, true}, 90.0);
  const Vec2 centre(3.0, 3.0);
  if (k % 2 == 0) {
    const double phase = uniform(rng, 0.0, 2.0 * std::numbers::pi);
    for (int i = 0; i < n; ++i) {
      const double a = phase + 2.0 * std::numbers::pi * i / n;
      const Vec2 at = centre + 2.3 * Vec2(std::cos(a), std::sin(a));
      s.robots.push_back(robot("r" + std::to_string(i), at, 2.0 * centre - at));
    }
  } else {
    // Two rows of n/2 facing each other across the arena, each robot to the other row's place.
    const int half = n / 2;
    for (int i = 0; i < half; ++i) {
      const double y = 3.0 + (i - (half - 1) / 2.0) * 5.0 / std::max(half, 2) + uniform(rng, -0.05, 0.05);
      s.robots.push_back(robot("l" + std::to_string(i), Vec2(0.6, y), Vec2(5.4, 6.0 - y)));
      s.robots.push_back(robot("r" + std::to_string(i), Vec2(5.4, 6.0 - y), Vec2(0.6, y)));
    }
  }
  return s;
}

double mean_straight(const Scenario& s) {
  double sum = 0.0;
  for (const RobotSpec& r : s.robots) sum += (r.goal - r.start.position()).norm();
  return sum / static_cast<double>(s.robots.size());
}

}  // namespace

std::optional<double> shortest_path_length(const World& world, Vec2 start, Vec2 goal, double radius, double cell) {
  const Arena& a = world.arena;
  const int nx = static_cast<int>(std::ceil((a.xmax - a.xmin) / cell));
  const int ny = static_cast<int>(std::ceil((a.ymax - a.ymin) / cell));
  if (nx <= 0 || ny <= 0 || static_cast<double>(nx) * ny > 4e6)
    throw std::invalid_argument("shortest_path_length: the arena's grid is empty or above 4 million cells");
  World still = world;
  still.moving.clear();
  const auto centre = [&](int i, int j) { return Vec2(a.xmin + (i + 0.5) * cell, a.ymin + (j + 0.5) * cell); };
  const auto index_of = [&](Vec2 p) {
    const int i = std::clamp(static_cast<int>((p.x() - a.xmin) / cell), 0, nx - 1);
    const int j = std::clamp(static_cast<int>((p.y() - a.ymin) / cell), 0, ny - 1);
    return j * nx + i;
  };
  std::vector<signed char> free(static_cast<std::size_t>(nx) * ny, -1);  // -1 not yet known
  const auto is_free = [&](int id) {
    auto& f = free[static_cast<std::size_t>(id)];
    if (f < 0) f = clearance(still, 0.0, centre(id % nx, id / nx)) > radius ? 1 : 0;
    return f == 1;
  };
  const int from = index_of(start), to = index_of(goal);
  core::GridSearch search(nx, ny);
  search.run(from, cell, [&](int id) { return is_free(id) ? 1.0 : core::GridSearch::kInf; }, to);
  const double d = search.distance(to);
  if (!std::isfinite(d)) return std::nullopt;
  return d + (start - centre(from % nx, from / nx)).norm() + (goal - centre(to % nx, to / nx)).norm();
}

std::vector<SuiteEpisode> make_suite(Suite suite, int count, std::uint64_t seed) {
  std::vector<SuiteEpisode> out;
  const std::string prefix(kSuiteNames.name(suite));
  for (int k = 0; k < count; ++k) {
    std::seed_seq seq{seed, static_cast<std::uint64_t>(k)};
    Rng rng(seq);
    const std::string name = prefix + "-" + std::to_string(k);
    for (int attempt = 0;; ++attempt) {
      if (attempt == 1000) throw std::runtime_error("make_suite: no solvable episode " + name + " in 1000 draws");
      Scenario s = suite == Suite::Random  ? random_field(rng, name)
                   : suite == Suite::Rooms ? rooms(rng, name)
                   : suite == Suite::Moving
                       ? moving(rng, name, control::ControllerParams{}.velocity.v_max)
                       : swaps(k, rng, name);
      s.seed = seed + static_cast<std::uint64_t>(k);
      const double radius = s.robots.front().config.body_radius;
      if (suite == Suite::Random || suite == Suite::Rooms) {
        const RobotSpec& r = s.robots.front();
        if (!clear_at(s.world, r.start.position(), radius, 0.05) || !clear_at(s.world, r.goal, radius, 0.05)) continue;
        const auto shortest = shortest_path_length(s.world, r.start.position(), r.goal, radius + 0.02);
        if (!shortest) continue;
        out.push_back({std::move(s), *shortest});
      } else {
        const double straight = mean_straight(s);
        out.push_back({std::move(s), straight});
      }
      break;
    }
  }
  return out;
}

}  // namespace smbc::sim
