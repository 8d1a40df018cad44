#include "smbc/core/grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

namespace smbc::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

OccupancyGrid random_grid(std::mt19937_64& rng, double fill) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  OccupancyGrid g = make_grid(-0.37, 0.21, 0.05, 23, 17);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) g.set(c, r, u(rng) < fill);
  return g;
}

bool occupied_at(const OccupancyGrid& g, Vec2 p) { return g.occupied(g.col_of(p.x()), g.row_of(p.y())); }

// First sample of origin + t d, t = 0, h, 2h, ... <= t_max, inside an occupied cell.
std::optional<double> march(const OccupancyGrid& g, Vec2 o, double angle, double t_max, double h) {
  const Vec2 d(std::cos(angle), std::sin(angle));
  for (double t = 0.0; t <= t_max; t += h)
    if (occupied_at(g, o + t * d)) return t;
  return std::nullopt;
}

TEST(OccupancyGrid, OutOfBoundsIsFree) {
  OccupancyGrid g = make_grid(0, 0, 0.1, 3, 2);
  g.set(0, 0, true);
  g.set(2, 1, true);
  EXPECT_TRUE(g.occupied(0, 0));
  EXPECT_TRUE(g.occupied(2, 1));
  EXPECT_FALSE(g.occupied(1, 0));
  EXPECT_FALSE(g.occupied(-1, 0));
  EXPECT_FALSE(g.occupied(3, 1));
  EXPECT_FALSE(g.occupied(0, 2));
  EXPECT_FALSE(g.occupied(0, -1));
  // Row-major with row 0 at the lowest y: cell (2, 1) is element 1 * 3 + 2.
  EXPECT_EQ(g.cells[5], 1);
}

TEST(OccupancyGrid, CellOfPoint) {
  const OccupancyGrid g = make_grid(-1.0, 2.0, 0.5, 4, 4);
  EXPECT_EQ(g.col_of(-1.0), 0);
  EXPECT_EQ(g.col_of(-0.51), 0);
  EXPECT_EQ(g.col_of(-0.5), 1);
  EXPECT_EQ(g.col_of(-1.01), -1);
  EXPECT_EQ(g.row_of(3.9), 3);  // (3.9 - 2) / 0.5 = 3.8
}

TEST(OccupancyGrid, ValidateNamesField) {
  OccupancyGrid g = make_grid(0, 0, 0.1, 3, 2);
  g.cells.pop_back();
  try {
    validate(g);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("grid.cells"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_grid(0, 0, 0.0, 3, 2), std::invalid_argument);
  EXPECT_THROW(make_grid(0, 0, 0.1, -1, 2), std::invalid_argument);
}

TEST(ClipRayToBox, IntervalAndMisses) {
  // From (-1, 0.5) along +x through [0, 2] x [0, 1]: enters at 1, leaves at 3.
  auto c = clip_ray_to_box({0, 0}, {2, 1}, {-1, 0.5}, {1, 0}, 10.0);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->t_enter, 1.0);
  EXPECT_DOUBLE_EQ(c->t_exit, 3.0);
  // Inside: enters at 0; max_range cuts the exit.
  c = clip_ray_to_box({0, 0}, {2, 1}, {0.5, 0.5}, {1, 0}, 0.7);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->t_enter, 0.0);
  EXPECT_DOUBLE_EQ(c->t_exit, 0.7);
  EXPECT_FALSE(clip_ray_to_box({0, 0}, {2, 1}, {-1, 0.5}, {1, 0}, 0.9));    // too short
  EXPECT_FALSE(clip_ray_to_box({0, 0}, {2, 1}, {-1, 0.5}, {-1, 0}, 10.0));  // behind
  EXPECT_FALSE(clip_ray_to_box({0, 0}, {2, 1}, {-1, 1.5}, {1, 0}, 10.0));   // parallel, above
}

TEST(GridCastRay, HandCases) {
  // 10 x 10 cells of 0.1 m from (0, 0); cell (5, 2) occupied: x in [0.5, 0.6], y in [0.2, 0.3].
  OccupancyGrid g = make_grid(0, 0, 0.1, 10, 10);
  g.set(5, 2, true);
  // From (0.05, 0.25) along +x: reaches x = 0.5 after 0.45 m.
  auto r = cast_ray(g, {0.05, 0.25}, 0.0, 1.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 0.45, 1e-12);
  // Along -x from the right, outside the grid at x = 1.5: reaches x = 0.6 after 0.9 m.
  r = cast_ray(g, {1.5, 0.25}, kPi, 2.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 0.9, 1e-12);
  // From below, outside the grid, along +y: reaches y = 0.2 after 0.2 + 0.5 = 0.7 m.
  r = cast_ray(g, {0.55, -0.5}, kPi / 2, 1.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 0.7, 1e-12);
  // Inside the occupied cell: 0.
  r = cast_ray(g, {0.57, 0.22}, 1.0, 1.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, 0.0);
  // Too short, wrong way, and passing beside it.
  EXPECT_FALSE(cast_ray(g, {0.05, 0.25}, 0.0, 0.44));
  EXPECT_FALSE(cast_ray(g, {0.05, 0.25}, kPi, 10.0));
  EXPECT_FALSE(cast_ray(g, {0.05, 0.35}, 0.0, 10.0));
  // From (0.45, 0.0) at atan2(0.2, 0.1): meets the bottom edge y = 0.2 at x = 0.55, after
  // hypot(0.1, 0.2) m.
  r = cast_ray(g, {0.45, 0.0}, std::atan2(0.2, 0.1), 1.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, std::hypot(0.1, 0.2), 1e-12);
  // Exactly at max_range still counts.
  r = cast_ray(g, {0.05, 0.25}, 0.0, 0.45);
  ASSERT_TRUE(r);
  EXPECT_THROW(cast_ray(g, {0.05, 0.25}, 0.0, -1.0), std::invalid_argument);
  EXPECT_FALSE(cast_ray(OccupancyGrid{}, {0, 0}, 0.0, 1.0));
}

TEST(GridCastRay, AgreesWithBruteForceMarch) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-0.8, 1.6), uy(-0.3, 1.4), ua(-kPi, kPi);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const OccupancyGrid g = random_grid(rng, trial % 2 ? 0.03 : 0.15);
    for (int k = 0; k < 50; ++k) {
      const Vec2 o(ux(rng), uy(rng));
      const double a = ua(rng);
      const double max_range = 1.5;
      const double h = 5e-5;
      const auto r = cast_ray(g, o, a, max_range);
      const Vec2 d(std::cos(a), std::sin(a));
      if (r) {
        ++hits;
        ASSERT_GE(*r, 0.0);
        ASSERT_LE(*r, max_range);
        // Nothing occupied before the hit ...
        ASSERT_FALSE(march(g, o, a, *r - 1e-9, h)) << "trial " << trial << " ray " << k;
        // ... and just past it the ray is inside an occupied cell.
        ASSERT_TRUE(occupied_at(g, o + (*r + 1e-9) * d)) << "trial " << trial << " ray " << k;
        // The march finds it within one step (unless the ray only clips a corner).
        const auto m = march(g, o, a, max_range, h);
        ASSERT_TRUE(m);
        EXPECT_NEAR(*m, *r, h + 1e-9);
      } else {
        ++misses;
        ASSERT_FALSE(march(g, o, a, max_range, h)) << "trial " << trial << " ray " << k;
      }
    }
  }
  EXPECT_GT(hits, 200);
  EXPECT_GT(misses, 100);
}

TEST(GridCastRay, RayAlongARowBoundarySeesTheRowAbove) {
  // y = 0.2 is the boundary between rows 1 and 2; like row_of, the ray counts it in row 2.
  OccupancyGrid g = make_grid(0, 0, 0.1, 10, 10);
  g.set(6, 2, true);  // [0.6, 0.7] x [0.2, 0.3]
  const auto r = cast_ray(g, {0.05, 0.2}, 0.0, 2.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 0.55, 1e-12);  // 0.6 - 0.05
}

double brute_distance(const OccupancyGrid& g, Vec2 p, double radius) {
  double best = kInf;
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      if (!g.occupied(c, r)) continue;
      const Vec2 lo = g.corner(c, r), hi = g.corner(c + 1, r + 1);
      const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
      const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
      const double d = std::hypot(dx, dy);
      if (d <= radius) best = std::min(best, d);
    }
  return best;
}

TEST(DistanceToOccupied, AgreesWithBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-1.0, 1.8), uy(-0.6, 1.6), ur(0.0, 1.2);
  int finite = 0, infinite = 0, zero = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const OccupancyGrid g = random_grid(rng, trial % 3 == 0 ? 0.01 : 0.08);
    for (int k = 0; k < 100; ++k) {
      const Vec2 p(ux(rng), uy(rng));
      const double radius = k % 10 == 0 ? kInf : ur(rng);
      const double expected = brute_distance(g, p, radius);
      const double got = distance_to_occupied(g, p, radius);
      if (std::isinf(expected)) {
        ++infinite;
        EXPECT_TRUE(std::isinf(got)) << got;
      } else {
        ++finite;
        if (expected == 0.0) ++zero;
        EXPECT_NEAR(got, expected, 1e-12) << "trial " << trial << " point " << k;
      }
    }
  }
  EXPECT_GT(finite, 1000);
  EXPECT_GT(infinite, 50);
  EXPECT_GT(zero, 20);
}

TEST(DistanceToOccupied, HandCases) {
  OccupancyGrid g = make_grid(0, 0, 0.1, 10, 10);
  g.set(5, 2, true);                                                     // [0.5, 0.6] x [0.2, 0.3]
  EXPECT_EQ(distance_to_occupied(g, {0.55, 0.25}, 1.0), 0.0);            // inside
  EXPECT_EQ(distance_to_occupied(g, {0.55, 0.25}, 0.0), 0.0);            // inside, zero radius
  EXPECT_NEAR(distance_to_occupied(g, {0.2, 0.25}, 1.0), 0.3, 1e-12);    // left of it
  EXPECT_NEAR(distance_to_occupied(g, {0.9, 0.7}, 1.0), 0.5, 1e-12);     // corner (0.6, 0.3): hypot(0.3, 0.4)
  EXPECT_TRUE(std::isinf(distance_to_occupied(g, {0.9, 0.7}, 0.49)));    // outside the search radius
  EXPECT_NEAR(distance_to_occupied(g, {-2.0, 0.25}, kInf), 2.5, 1e-12);  // from outside the grid
  EXPECT_TRUE(std::isinf(distance_to_occupied(make_grid(0, 0, 0.1, 4, 4), {0.1, 0.1}, kInf)));
  EXPECT_THROW(distance_to_occupied(g, {0, 0}, -1.0), std::invalid_argument);
}


TEST(GridCrop, AWindowReadsAsTheGridDoesAndIsClippedToIt) {
  OccupancyGrid g = make_grid(-1.0, 0.5, 0.1, 30, 20);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) g.set(c, r, (c * 7 + r * 3) % 5 == 0);
  OccupancyGrid w;
  crop(g, {0.05, 1.02}, {0.61, 1.38}, w);  // columns 10..16, rows 5..8
  EXPECT_EQ(w.width, 7);
  EXPECT_EQ(w.height, 4);
  EXPECT_NEAR(w.origin_x, 0.0, 1e-12);
  EXPECT_NEAR(w.origin_y, 1.0, 1e-12);
  for (int r = 0; r < w.height; ++r)
    for (int c = 0; c < w.width; ++c) EXPECT_EQ(w.occupied(c, r), g.occupied(c + 10, r + 5)) << c << ", " << r;
  // Rays that stay inside read the same distance.
  for (double a = 0.0; a < 6.28; a += 0.3) {
    const auto in_grid = cast_ray(g, {0.33, 1.19}, a, 0.15), in_window = cast_ray(w, {0.33, 1.19}, a, 0.15);
    ASSERT_EQ(in_grid.has_value(), in_window.has_value()) << a;
    if (in_grid) {
      EXPECT_NEAR(*in_grid, *in_window, 1e-12) << a;
    }
  }
  // Clipped at the grid's edge; a box off the grid gives an empty window.
  crop(g, {-5.0, -5.0}, {-0.95, 0.55}, w);
  EXPECT_EQ(w.width, 1);
  EXPECT_EQ(w.height, 1);
  EXPECT_EQ(w.occupied(0, 0), g.occupied(0, 0));
  crop(g, {10.0, 10.0}, {11.0, 11.0}, w);
  EXPECT_EQ(w.width, 0);
  EXPECT_EQ(w.height, 0);
  EXPECT_TRUE(w.cells.empty());
}

}  // namespace
}  // namespace smbc::core
