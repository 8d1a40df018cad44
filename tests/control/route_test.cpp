#include "smbc/control/route.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "smbc/core/grid.hpp"
#include "scans.hpp"

using namespace smbc::control;
namespace core = smbc::core;

namespace {

constexpr double kRadius = 0.1, kStop = 0.15;

// What a ring of `rays` rays of `range` m sees from `pose` in `grid`.
std::vector<RangeReading> scan(const core::OccupancyGrid& grid, const Pose2& pose, int rays, double range) {
  std::vector<RangeReading> out;
  for (int k = 0; k < rays; ++k) {
    const double b = 2.0 * std::numbers::pi * k / rays;
    const auto d = core::cast_ray(grid, pose.position(), pose.yaw + b, range);
    out.push_back({b, d.value_or(0.0), d.has_value()});
  }
  return out;
}

struct Tick {
  std::vector<RangeReading> rays;
  Perception p;
  Tick(double t, const Pose2& pose, Vec2 goal, std::vector<RangeReading> r) : rays(std::move(r)) {
    p.t = t;
    p.dt = 0.02;
    p.pose = pose;
    p.goal = goal;
    p.ranges = rays;
  }
};

// A wall across the straight line from (0, 0) to the goal (3, 0): x in [1, 1.1], y in [-1, 0.6].
core::OccupancyGrid wall() {
  core::OccupancyGrid g = core::make_grid(-2.0, -2.0, 0.01, 600, 400);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const Vec2 p = g.corner(c, r) + Vec2::Constant(0.005);
      g.set(c, r, p.x() > 1.0 && p.x() < 1.1 && p.y() > -1.0 && p.y() < 0.6);
    }
  return g;
}

// The wall's face x = 1 may fall on a memory cell's edge: either cell beside it.
bool wall_marked(const Route& route, double y) { return route.marked({0.98, y}) || route.marked({1.02, y}); }

}  // namespace

// Step 4 on free floor: the waypoint lies on the straight line (not on the grid's staircase),
// `lookahead` of path ahead, and is the goal itself once the goal is nearer than that.
TEST(Route, OnFreeFloorTheWaypointLiesAheadOnTheLineToTheGoal) {
  Route route({.enabled = true}, kRadius, kStop);
  const Tick far(0.0, {0.0, 0.0, 0.0}, {3.0, 1.0}, {});
  const Vec2 w = route.update(far.p);
  const Vec2 dir = Vec2(3.0, 1.0).normalized();
  EXPECT_NEAR((w - dir * w.dot(dir)).norm(), 0.0, 0.06) << w.transpose();  // on the line, within a cell
  EXPECT_GT(w.norm(), 1.2);
  EXPECT_LT(w.norm(), 1.56);
  const Tick near(0.1, {2.0, 0.7, 0.0}, {3.0, 1.0}, {});
  EXPECT_EQ(route.update(near.p), Vec2(3.0, 1.0));
}

// Steps 1-4 with a wall across the line, seen by 16 rays: the hits, 0.2-0.4 m apart on the wall,
// join into one wall (the route does not slip between them), the waypoint turns toward the wall's
// nearer end (y = 0.6, the upper one), and the wall is remembered once it is out of the rays' reach.
TEST(Route, ASparseRingsHitsOnAWallJoinAndTheRouteGoesRoundItsNearerEnd) {
  const core::OccupancyGrid g = wall();
  Route route({.enabled = true, .replan_period = 0.0}, kRadius, kStop);
  const Pose2 pose{0.4, 0.0, 0.0};
  const Vec2 goal{3.0, 0.0};
  const Tick seen(0.0, pose, goal, scan(g, pose, 16, 0.8));
  int hits = 0;
  for (const RangeReading& r : seen.rays) hits += r.hit ? 1 : 0;
  ASSERT_GE(hits, 3);
  const Vec2 w = route.update(seen.p);
  EXPECT_GT(w.y(), pose.y + 0.15) << w.transpose();  // up, toward the end at y = 0.6
  // The joined wall: every cell centre on the face between the outer hits is marked.
  for (double y = -0.24; y <= 0.24; y += 0.04) EXPECT_TRUE(wall_marked(route, y)) << y;
  // Straight through would be 2.6 m; round the end is longer.
  EXPECT_GT(route.route_distance(pose.position()), 2.9);
  // The robot turned back, seeing nothing: the wall stays.
  const Pose2 back{0.2, 0.0, std::numbers::pi};
  const Tick blind(1.0, back, goal, {});
  const Vec2 w2 = route.update(blind.p);
  EXPECT_GT(w2.y(), 0.1) << w2.transpose();
  EXPECT_TRUE(wall_marked(route, 0.0));
}

// Step 1: hits on a mover are not remembered; the goal moved beyond the memory centres it again,
// which forgets.
TEST(Route, MoversAreNotRememberedAndACentredAgainMemoryForgets) {
  const core::OccupancyGrid g = wall();
  Route route({.enabled = true, .extent = 6.0, .replan_period = 0.0}, kRadius, kStop);
  const Pose2 pose{0.4, 0.0, 0.0};
  Tick seen(0.0, pose, {3.0, 0.0}, scan(g, pose, 16, 0.8));
  // The middle ray's hit (1, 0) lies on the mover; the two beside it, at y = +-0.25, do not.
  const std::vector<MovingDisc> mover{{{1.1, 0.0}, {0.0, 0.0}, 0.15}};
  seen.p.movers = mover;
  route.update(seen.p);
  EXPECT_FALSE(wall_marked(route, 0.0));
  EXPECT_TRUE(wall_marked(route, -0.248));
  EXPECT_FALSE(wall_marked(route, -0.12));  // nor is the segment through the mover
  const Tick moved(0.1, pose, {9.0, 0.0}, {});
  route.update(moved.p);
  EXPECT_FALSE(wall_marked(route, -0.248));
  const Tick again(0.2, pose, {3.0, 0.0}, scan(g, pose, 16, 0.8));
  route.update(again.p);
  EXPECT_TRUE(wall_marked(route, 0.0));
}

// Step 1 joins neighbouring hits only: a partial fan's two end rays face its blind sector, so their
// hits are not joined across it, however close together.
TEST(Route, APartialFansEndsAreNotJoinedAcrossItsBlindSector) {
  Route route({.enabled = true, .replan_period = 0.0}, kRadius, kStop);
  // 13 rays from -135 to +135 degrees; the end ones hit at 0.2 m, (-0.141, -+0.141), 0.28 m apart.
  std::vector<double> ends(13, 0.0);
  ends.front() = ends.back() = 0.2;
  Tick tick(0.0, Pose2{0.0, 0.0, 0.0}, {3.0, 0.0}, smbc::test::fan(ends));
  route.update(tick.p);
  EXPECT_TRUE(route.marked({-0.1414, -0.1414}));
  EXPECT_TRUE(route.marked({-0.1414, 0.1414}));
  EXPECT_FALSE(route.marked({-0.1414, 0.0}));
}

// Step 2: a robot inside the body's reach of a remembered hit still has a route out (finite
// distance), and a robot walled in on every side gets the goal itself.
TEST(Route, ARobotTooNearAHitStillHasARouteAndAnEnclosedOneGetsTheGoal) {
  Route route({.enabled = true, .replan_period = 0.0}, kRadius, kStop);
  std::vector<RangeReading> ring;
  for (int k = 0; k < 72; ++k) ring.push_back({2.0 * std::numbers::pi * k / 72, 0.3, true});
  const Tick boxed(0.0, {0.0, 0.0, 0.0}, {2.0, 0.0}, ring);
  EXPECT_EQ(route.update(boxed.p), Vec2(2.0, 0.0));
  Route near({.enabled = true, .replan_period = 0.0}, kRadius, kStop);
  const Tick close(0.0, {0.0, 0.0, 0.0}, {2.0, 0.0}, {{std::numbers::pi / 2.0, 0.06, true}});
  const Vec2 w = near.update(close.p);
  EXPECT_TRUE(std::isfinite(near.route_distance({0.0, 0.0})));
  EXPECT_GT(w.x(), 0.2);
  EXPECT_LT(w.y(), 0.05);  // not into the hit's row
}
