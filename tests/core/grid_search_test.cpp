#include "smbc/core/grid_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace smbc::core {
namespace {

constexpr double kInf = GridSearch::kInf;

// The octile distance: on free floor the 8-connected shortest path is max - min straight steps
// and min diagonal ones.
double octile(int dc, int dr) {
  const int a = std::abs(dc), b = std::abs(dr);
  return std::max(a, b) - std::min(a, b) + std::sqrt(2.0) * std::min(a, b);
}

TEST(GridSearch, OnFreeFloorEveryDistanceIsTheOctileDistanceTimesTheStep) {
  GridSearch g(23, 17);
  const int source = 5 * 23 + 7;
  g.run(source, 0.05, [](int) { return 1.0; });
  for (int r = 0; r < 17; ++r)
    for (int c = 0; c < 23; ++c) EXPECT_NEAR(g.distance(r * 23 + c), 0.05 * octile(c - 7, r - 5), 1e-12);
}

TEST(GridSearch, AWallIsGoneRoundThroughItsGapAndBlockedCellsAreNeverReached) {
  // A wall on column 10 of a 21 x 11 grid, open at row 9 only.
  const int w = 21, h = 11;
  const auto cost = [&](int id) { return id % w == 10 && id / w != 9 ? kInf : 1.0; };
  GridSearch g(w, h);
  g.run(2 * w + 2, 1.0, cost);
  EXPECT_EQ(g.distance(5 * w + 10), kInf);
  // Source (2, 2) to the gap (10, 9): octile; the gap to (18, 2): octile again.
  EXPECT_NEAR(g.distance(2 * w + 18), octile(8, 7) + octile(8, 7), 1e-12);
  // A cost of 3 on every cell entered triples every distance.
  GridSearch tripled(w, h);
  tripled.run(2 * w + 2, 1.0, [&](int id) { return 3.0 * cost(id); });
  for (int id = 0; id < w * h; ++id) {
    if (std::isfinite(g.distance(id))) {
      EXPECT_NEAR(tripled.distance(id), 3.0 * g.distance(id), 1e-9);
    }
  }
}

TEST(GridSearch, AWindowConfinesTheSearchAndATargetStopsItWithItsOwnDistanceRight) {
  const int w = 30, h = 30;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> costs(w * h);
  for (double& c : costs) c = u(rng) < 0.25 ? kInf : 1.0 + 3.0 * u(rng);
  const auto cost = [&](int id) { return costs[static_cast<std::size_t>(id)]; };
  GridSearch full(w, h);
  full.run(15 * w + 15, 1.0, cost);
  // The same object, reused: a target's distance is the full run's; cells not yet settled read inf.
  GridSearch g(w, h);
  int checked = 0;
  for (int target = 0; target < w * h; target += 37) {
    g.run(15 * w + 15, 1.0, cost, target);
    EXPECT_EQ(g.distance(target), full.distance(target)) << target;
    checked += std::isfinite(full.distance(target)) ? 1 : 0;
  }
  EXPECT_GT(checked, 10);
  // A window: nothing outside it, and inside it no distance shorter than without it.
  g.run(15 * w + 15, 1.0, cost, CellWindow{10, 10, 20, 20});
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int id = r * w + c;
      if (c < 10 || c >= 20 || r < 10 || r >= 20) {
        EXPECT_EQ(g.distance(id), kInf);
      } else if (std::isfinite(g.distance(id))) {
        EXPECT_GE(g.distance(id), full.distance(id) - 1e-12);
      }
    }
  // A source outside the window reaches nothing.
  g.run(0, 1.0, cost, CellWindow{10, 10, 20, 20});
  EXPECT_EQ(g.distance(15 * w + 15), kInf);
}

}  // namespace
}  // namespace smbc::core
