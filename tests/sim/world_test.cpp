#include "smbc/sim/world.hpp"

#include <gtest/gtest.h>

#include "smbc/core/angle.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

namespace smbc::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(World, WallsOfTheArena) {
  const World w;  // 5 x 5 m arena from (0, 0), walled
  auto r = cast_ray(w, 0.0, {1, 1}, 0.0, 10.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 4.0, 1e-12);
  r = cast_ray(w, 0.0, {1, 1}, kPi, 10.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 1.0, 1e-12);
  r = cast_ray(w, 0.0, {1, 1}, kPi / 4, 10.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 4.0 * std::sqrt(2.0), 1e-12);  // to the corner (5, 5)
  EXPECT_FALSE(cast_ray(w, 0.0, {1, 1}, 0.0, 3.9));
  // Outside the arena, or on its boundary, is inside the wall.
  EXPECT_EQ(*cast_ray(w, 0.0, {-1, 1}, 0.0, 10.0), 0.0);
  EXPECT_EQ(*cast_ray(w, 0.0, {0, 1}, 0.0, 10.0), 0.0);

  EXPECT_NEAR(clearance(w, 0.0, {2.5, 2.5}), 2.5, 1e-12);
  EXPECT_NEAR(clearance(w, 0.0, {1, 4.5}), 0.5, 1e-12);
  EXPECT_NEAR(clearance(w, 0.0, {-3, 1}), -3.0, 1e-12);
  EXPECT_NEAR(clearance(w, 0.0, {8, 9}), -5.0, 1e-12);  // corner (5, 5): hypot(3, 4)

  World open = w;
  open.arena.walls = false;
  EXPECT_FALSE(cast_ray(open, 0.0, {1, 1}, 0.0, 10.0));
  EXPECT_TRUE(std::isinf(clearance(open, 0.0, {1, 1})));
}

TEST(World, NearestOfEverything) {
  World w;
  w.obstacles.emplace_back(Circle{{4, 1}, 0.5});                // ray along y = 1 reaches x = 3.5
  w.obstacles.emplace_back(Box{{3, 1}, {0.2, 0.2}, 0.0});       // reaches x = 2.9
  w.obstacles.emplace_back(Polygon{{{2, 3}, {3, 3}, {2.5, 4}}});  // off the ray
  auto r = cast_ray(w, 0.0, {1, 1}, 0.0, 10.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 1.9, 1e-12);
  // An extra circle (another robot) in front of them.
  const Circle robot{{2, 1}, 0.1};
  r = cast_ray(w, 0.0, {1, 1}, 0.0, 10.0, std::span<const Circle>(&robot, 1));
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 0.9, 1e-12);
  EXPECT_NEAR(clearance(w, 0.0, {1, 1}, std::span<const Circle>(&robot, 1)), 0.9, 1e-12);
  EXPECT_NEAR(clearance(w, 0.0, {2, 1}, std::span<const Circle>(&robot, 1)), -0.1, 1e-12);
  EXPECT_NEAR(clearance(w, 0.0, {4, 1}), -0.5, 1e-12);
}

TEST(World, MovingObstaclesAtTimeT) {
  World w;
  MovingObstacle m;
  m.shape = Circle{{0, 0}, 0.25};
  m.path = {{2, 0.5}, {2, 4.5}};
  m.speed = 1.0;
  w.moving.push_back(m);
  // At t = 0 it is at (2, 0.5), off the ray y = 2; at t = 1.5 at (2, 2), on it.
  auto r = cast_ray(w, 0.0, {1, 2}, 0.0, 10.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 4.0, 1e-12);  // the wall
  r = cast_ray(w, 1.5, {1, 2}, 0.0, 10.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 0.75, 1e-12);
  EXPECT_NEAR(clearance(w, 1.5, {1, 2}), 0.75, 1e-12);
  EXPECT_NEAR(clearance(w, 1.5, {2, 2}), -0.25, 1e-12);
}

TEST(World, Grids) {
  World w;
  core::OccupancyGrid g = core::make_grid(2.0, 0.0, 0.1, 10, 10);  // x in [2, 3], y in [0, 1]
  g.set(5, 3, true);  // [2.5, 2.6] x [0.3, 0.4]
  w.grids.push_back(g);
  auto r = cast_ray(w, 0.0, {1, 0.35}, 0.0, 10.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 1.5, 1e-12);
  // Clearance: the cell is 0.3 m away, nearer than the wall below (0.35 m).
  EXPECT_NEAR(clearance(w, 0.0, {2.2, 0.35}), 0.3, 1e-12);
  EXPECT_EQ(clearance(w, 0.0, {2.55, 0.35}), 0.0);
  // Farther than kGridSearchRadius, with no walls: the radius, a lower bound (not infinity, which
  // a summary could not write as a number).
  w.arena.walls = false;
  EXPECT_EQ(clearance(w, 0.0, {-1.0, 0.35}), kGridSearchRadius);
  EXPECT_NEAR(clearance(w, 0.0, {1.0, 0.35}), 1.5, 1e-12);
}

// Culling must not change anything: compare with testing every shape.
TEST(World, ManyObstaclesAgreeWithBruteForce) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 5.0), us(0.03, 0.2), ua(-kPi, kPi);
  World w;
  for (int i = 0; i < 300; ++i) {
    const Vec2 c(u(rng), u(rng));
    switch (i % 3) {
      case 0: w.obstacles.emplace_back(Circle{c, us(rng)}); break;
      case 1: w.obstacles.emplace_back(Box{c, {us(rng), us(rng)}, ua(rng)}); break;
      default: {
        const double s = us(rng);
        w.obstacles.emplace_back(Polygon{{c, c + Vec2(s, 0), c + Vec2(0, s), c + Vec2(-s, 0.5 * s)}});
      }
    }
  }
  MovingObstacle m;
  m.shape = Box{{0, 0}, {0.3, 0.1}, 0.2};
  m.path = {{0.5, 0.5}, {4.5, 4.5}, {0.5, 4.5}};
  m.mode = MovingObstacle::Mode::Loop;
  w.moving.push_back(m);
  const std::vector<Circle> robots = {{{1, 1}, 0.1}, {{3, 2}, 0.1}};
  const double t = 7.3;
  validate(w);

  std::vector<Shape> all = w.obstacles;
  all.push_back(shape_at(m, t));
  for (const auto& c : robots) all.push_back(c);

  const WorldSnapshot snap(w, t, robots);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p(u(rng), u(rng));
    const double a = ua(rng);
    const double max_range = 0.8;
    std::optional<double> expected;
    const Vec2 d(std::cos(a), std::sin(a));
    for (const auto& s : all)
      if (const auto r = cast_ray(s, p, d, max_range); r && (!expected || *r < *expected)) expected = r;
    const auto wall = core::clip_ray_to_box({0, 0}, {5, 5}, p, d, kInf);
    if (wall->t_exit <= max_range && (!expected || wall->t_exit < *expected)) expected = wall->t_exit;

    const auto got = snap.cast_ray(p, a, max_range);
    ASSERT_EQ(got.has_value(), expected.has_value()) << k;
    if (got) {
      EXPECT_NEAR(*got, *expected, 1e-12) << k;
      ++hits;
    }
    EXPECT_EQ(got, cast_ray(w, t, p, a, max_range, robots));

    double clear = std::min({p.x(), p.y(), 5 - p.x(), 5 - p.y()});
    for (const auto& s : all) clear = std::min(clear, signed_distance(s, p));
    EXPECT_NEAR(snap.clearance(p), clear, 1e-12) << k;
  }
  EXPECT_GT(hits, 500);
}

TEST(World, ValidateNamesField) {
  World w;
  w.obstacles.emplace_back(Circle{{1, 1}, 0.2});
  w.obstacles.emplace_back(Circle{{1, 1}, 0.0});
  try {
    validate(w);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "obstacles[1].circle.radius: must be positive, got 0");
  }
  w.obstacles.pop_back();
  w.arena.xmax = -1;
  EXPECT_THROW(validate(w), std::invalid_argument);
}

}  // namespace
}  // namespace smbc::sim
