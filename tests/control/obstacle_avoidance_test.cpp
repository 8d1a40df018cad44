#include "smbc/control/obstacle_avoidance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "smbc/control/controller.hpp"
#include "smbc/core/angle.hpp"
#include "scans.hpp"

using namespace smbc::control;
using smbc::test::fan;
namespace core = smbc::core;

namespace {

// One ray hitting at `bearing` (robot frame), range d.
Perception with_obstacle(double yaw, double bearing, double d, Vec2 goal = {10, 0}) {
  Perception p;
  p.dt = 0.02;
  p.pose = {0, 0, yaw};
  p.goal = goal;
  const RangeReading r{bearing, d, true};
  p.obstacles = obstacle_force(std::span<const RangeReading>(&r, 1), yaw, 1.0);
  return p;
}

ObstacleAvoidanceParams literal(double D) {
  ObstacleAvoidanceParams p;
  p.d_r = p.d_phi = D;
  p.distance_addition = false;
  return p;
}

}  // namespace

// SPEC-control.md: zero history, D_r = D_phi, s = +1: theta_OA = pi/4 + theta/2 (mod pi), so the
// step halves the distance of theta to pi/2 (obstacle abeam).
TEST(ObstacleAvoidance, FirstStepHalvesTheWayToAbeam) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> theta_u(0.3, M_PI - 0.3), D(0.0, 10.0);
  for (int i = 0; i < 300; ++i) {
    ObstacleAvoidance oa(literal(D(rng)));
    const double theta = theta_u(rng);  // sin(theta) > 0.29: s = +1
    // theta = phi - theta_obs; heading 0, obstacle seen at bearing -theta.
    const Perception p = with_obstacle(0.0, -theta, 0.5);
    const BehaviourOutput out = oa.step(p);
    EXPECT_EQ(oa.side(), 1);
    EXPECT_NEAR(out.dphi, (M_PI / 2 - theta) / 2.0, 1e-9) << "theta=" << theta;
  }
}

TEST(ObstacleAvoidance, SideFollowsTheObstacleAndTurnsAway) {
  // Obstacle ahead-left (bearing +30 deg): theta = -30 deg, s = -1, the robot turns right (dphi < 0).
  ObstacleAvoidance oa(literal(2.0));
  const BehaviourOutput out = oa.step(with_obstacle(0.0, 0.5, 0.5));
  EXPECT_EQ(oa.side(), -1);
  EXPECT_LT(out.dphi, 0.0);
  EXPECT_NEAR(out.dphi, (-M_PI / 2 - (-0.5)) / 2.0, 1e-9);
}

TEST(ObstacleAvoidance, DeadAheadTurnsTowardTheGoal) {
  // Obstacle dead ahead; goal up-left: the robot turns left (obstacle kept on its right, s = +1).
  ObstacleAvoidance left(literal(2.0));
  EXPECT_GT(left.step(with_obstacle(0.0, 0.0, 0.5, {5.0, 3.0})).dphi, 0.0);
  EXPECT_EQ(left.side(), 1);
  ObstacleAvoidance right(literal(2.0));
  EXPECT_LT(right.step(with_obstacle(0.0, 0.0, 0.5, {5.0, -3.0})).dphi, 0.0);
  EXPECT_EQ(right.side(), -1);
}

TEST(ObstacleAvoidance, SideHasHysteresis) {
  ObstacleAvoidance oa(literal(2.0));
  oa.step(with_obstacle(0.0, -1.0, 0.5));  // clearly on the right: s = +1
  ASSERT_EQ(oa.side(), 1);
  oa.step(with_obstacle(0.0, 0.1, 0.5));  // slightly left, inside the dead band: s kept
  EXPECT_EQ(oa.side(), 1);
  oa.step(with_obstacle(0.0, 0.6, 0.5));  // clearly left: s flips
  EXPECT_EQ(oa.side(), -1);
}

TEST(ObstacleAvoidance, NothingSensedClaimsNothingAndResets) {
  ObstacleAvoidance oa({});
  oa.step(with_obstacle(0.0, 0.3, 0.5));
  Perception empty;
  empty.dt = 0.02;
  const BehaviourOutput out = oa.step(empty);
  EXPECT_EQ(out.claim, 0.0);
  EXPECT_EQ(out.dphi, 0.0);
  EXPECT_EQ(oa.side(), 0);
}

// The distance addition: theta* = s (pi/2 + gamma_max p); the first step still asks for half of
// (theta* - theta), and the claim is at least p.
TEST(ObstacleAvoidance, DistanceAdditionTurnsAwayWhenClose) {
  ObstacleAvoidanceParams prm;
  prm.d_r = prm.d_phi = 3.0;
  prm.stop_margin = 0.02;
  Perception p = with_obstacle(0.0, -1.2, 0.16);  // d_stop = 0.1 + 0.02 = 0.12, d_safe = 0.4
  p.robot.body_radius = 0.1;
  const double prox = proximity(0.16, prm.d_safe, 0.12);
  EXPECT_NEAR(prox, (0.4 - 0.16) / (0.4 - 0.12), 1e-12);
  ObstacleAvoidance oa(prm);
  const BehaviourOutput out = oa.step(p);
  const double target = M_PI / 2 + prm.gamma_max * prox;
  EXPECT_NEAR(out.dphi, core::wrap_half((target - 1.2) / 2.0), 1e-9);
  EXPECT_GE(out.claim, prox);
  // Far away the addition is inert: same as the literal reading.
  ObstacleAvoidance far(prm), lit(literal(3.0));
  Perception q = with_obstacle(0.0, -1.2, 0.7);
  EXPECT_NEAR(far.step(q).dphi, lit.step(q).dphi, 1e-12);
}

// release_behind (ours): the distance addition's claim p is kept while the obstacle is at or ahead
// of theta*, falls linearly beyond it and is 0 dead behind, leaving eq. 22's A (0 behind the robot).
TEST(ObstacleAvoidance, ReleaseBehindDropsTheProximityClaimForAnObstacleBehind) {
  ObstacleAvoidanceParams prm;
  prm.stop_margin = 0.02;
  const double d = 0.12;  // at d_stop: p = 1, theta* = 150 degrees
  const double target = M_PI / 2 + prm.gamma_max;
  auto claim = [&](bool release, double theta) {
    prm.release_behind = release;
    ObstacleAvoidance oa(prm);
    Perception p = with_obstacle(0.0, -theta, d);
    p.robot.body_radius = 0.1;
    return oa.step(p).claim;
  };
  for (const double theta : {1.0, 2.0, target - 0.01}) EXPECT_EQ(claim(true, theta), claim(false, theta)) << theta;
  for (const double theta : {2.8, 3.0, M_PI - 0.01}) {
    EXPECT_EQ(claim(false, theta), 1.0);
    EXPECT_NEAR(claim(true, theta), (M_PI - theta) / (M_PI - target), 1e-9) << theta;
  }
}

TEST(ObstacleAvoidance, Proximity) {
  EXPECT_DOUBLE_EQ(proximity(0.5, 0.4, 0.12), 0.0);
  EXPECT_DOUBLE_EQ(proximity(0.1, 0.4, 0.12), 1.0);
  EXPECT_NEAR(proximity(0.26, 0.4, 0.12), 0.5, 1e-12);
}

TEST(ObstacleForce, Eq9PointsAwayAndFallsWithDistanceSquared) {
  const std::vector<RangeReading> r{{0.0, 0.5, true}, {M_PI / 2, 0.8, false}};
  const ObstacleForce f = obstacle_force(r, 0.0, 2.0);
  // One hit ahead at 0.5 m: F = -2 / 0.25 * (1, 0) = (-8, 0).
  EXPECT_NEAR(f.force.x(), -8.0, 1e-12);
  EXPECT_NEAR(f.force.y(), 0.0, 1e-12);
  EXPECT_EQ(f.hits, 1);
  EXPECT_DOUBLE_EQ(f.min_range, 0.5);
  const std::vector<RangeReading> r2{{0.0, 1.0, true}};
  EXPECT_NEAR(obstacle_force(r2, 0.0, 2.0).force.norm(), 8.0 / 4.0, 1e-12);
}

// A full ring of rays, evenly spaced, at the given ranges (0 = no hit).
std::vector<RangeReading> ring(const std::vector<double>& ranges) {
  std::vector<RangeReading> r;
  for (std::size_t i = 0; i < ranges.size(); ++i)
    r.push_back({2.0 * M_PI * static_cast<double>(i) / static_cast<double>(ranges.size()), ranges[i], ranges[i] > 0.0});
  return r;
}

// The nearest-obstacle filter (ours): hits next to the nearest one belong to it while their hit
// points are closer than the gap; another obstacle counts only within keep_within. Eq. 9 on the
// kept hits alone is what comes out.
TEST(ObstacleForce, NearestObstacleKeepsItsClusterOnly) {
  // Rays 15, 0, 1: one post ahead at 0.5 m; rays 7, 8: another behind at 0.6 m (a gap of nothing
  // between). Ray 15 is the cluster's wrap-around neighbour of ray 0.
  std::vector<double> d(16, 0.0);
  d[15] = 0.52, d[0] = 0.5, d[1] = 0.52, d[7] = 0.6, d[8] = 0.6;
  const auto r = ring(d);
  ObstacleFilter near;
  near.cluster_gap = 0.3;
  const ObstacleForce kept = obstacle_force(r, 0.0, 1.0, near);
  EXPECT_EQ(kept.hits, 3);
  EXPECT_DOUBLE_EQ(kept.min_range, 0.5);
  const std::vector<RangeReading> post{r[15], r[0], r[1]};
  EXPECT_NEAR((kept.force - obstacle_force(post, 0.0, 1.0).force).norm(), 0.0, 1e-12);
  // All of them without the filter; the far post too once it is within keep_within.
  EXPECT_EQ(obstacle_force(r, 0.0, 1.0).hits, 5);
  near.keep_within = 0.6;
  EXPECT_EQ(obstacle_force(r, 0.0, 1.0, near).hits, 5);
  // A wall: neighbouring hit points closer than the gap chain into one obstacle, however long.
  std::vector<double> wall(16, 0.0);
  for (int i = 2; i <= 6; ++i) wall[i] = 0.4 / std::sin(2.0 * M_PI * i / 16.0);  // the line y = 0.4
  near.keep_within = 0.0;
  near.cluster_gap = 10.0;
  EXPECT_EQ(obstacle_force(ring(wall), 0.0, 1.0, near).hits, 5);
  near.cluster_gap = 0.05;  // narrower than the rays' spacing on it: the nearest hit alone
  EXPECT_EQ(obstacle_force(ring(wall), 0.0, 1.0, near).hits, 1);
}

// Only a full ring's seam joins neighbours: a partial fan's end rays face its blind sector, and
// hits on them close together are two obstacles as far as the filter knows.
TEST(ObstacleForce, APartialFansEndsAreNotNeighbours) {
  EXPECT_TRUE(scan_is_ring(ring(std::vector<double>(16, 0.5))));
  EXPECT_FALSE(scan_is_ring(fan(std::vector<double>(13, 0.5))));
  EXPECT_FALSE(scan_is_ring(ring({0.5, 0.5})));
  // The fan's end hits, at -135 and +135 degrees and 0.3 m, lie 0.42 m apart: within the gap.
  std::vector<double> ends(13, 0.0);
  ends.front() = 0.3, ends.back() = 0.31;
  ObstacleFilter near;
  near.cluster_gap = 0.5;
  EXPECT_EQ(obstacle_force(fan(ends), 0.0, 1.0, near).hits, 1);
  // On a ring the same seam joins: rays 15 and 0, 0.12 m apart.
  std::vector<double> seam(16, 0.0);
  seam.front() = 0.3, seam.back() = 0.31;
  EXPECT_EQ(obstacle_force(ring(seam), 0.0, 1.0, near).hits, 2);
}

// With a fade, the pick is continuous: as two posts swap which is nearer, F_obs moves by as little
// as the ranges do (the hard pick jumps from one post to the other); a post beyond the fade, and
// beyond keep_within + fade, is still left out.
TEST(ObstacleForce, FadedPickIsContinuousWhereTheNearestObstacleChanges) {
  auto posts = [](double right) {
    std::vector<double> d(16, 0.0);
    d[0] = 0.5, d[4] = right;  // ahead and to the left, rays 90 degrees apart: two obstacles
    return ring(d);
  };
  ObstacleFilter f;
  f.cluster_gap = 0.3;
  const double eps = 1e-6;
  auto jump = [&](const ObstacleFilter& filter) {
    return (obstacle_force(posts(0.5 + eps), 0.0, 1.0, filter).force -
            obstacle_force(posts(0.5 - eps), 0.0, 1.0, filter).force).norm();
  };
  EXPECT_GT(jump(f), 1.0);  // hard: one post, then the other (|F| = 1/0.25 = 4)
  f.fade = 0.1;
  EXPECT_LT(jump(f), 1e-3);
  EXPECT_EQ(obstacle_force(posts(0.55), 0.0, 1.0, f).hits, 2);
  EXPECT_EQ(obstacle_force(posts(0.65), 0.0, 1.0, f).hits, 1);
  // Halfway into the fade, the far post weighs a half.
  const ObstacleForce half = obstacle_force(posts(0.55), 0.0, 1.0, f);
  EXPECT_NEAR(half.force.y(), -0.5 / (0.55 * 0.55), 1e-12);
  f.keep_within = 0.6;
  EXPECT_NEAR(obstacle_force(posts(0.65), 0.0, 1.0, f).force.y(), -0.5 / (0.65 * 0.65), 1e-12);
  // Neighbouring hit points about the gap apart (a wall seen by sparse rays): the further one's
  // link to the nearest fades instead of breaking.
  auto pair = [](double second) {
    std::vector<double> d(16, 0.0);
    d[0] = 0.5, d[1] = second;
    return ring(d);
  };
  const auto r = pair(0.7);
  ObstacleFilter g;
  g.cluster_gap = (0.7 * Vec2(std::cos(r[1].bearing), std::sin(r[1].bearing)) - Vec2(0.5, 0.0)).norm();
  auto link_jump = [&](const ObstacleFilter& filter) {
    return (obstacle_force(pair(0.7 + eps), 0.0, 1.0, filter).force -
            obstacle_force(pair(0.7 - eps), 0.0, 1.0, filter).force).norm();
  };
  EXPECT_GT(link_jump(g), 1.0);  // hard: ray 1 (|F| = 1/0.49) is in, then out
  g.fade = 0.1;
  EXPECT_LT(link_jump(g), 1e-3);
}

// The filter is smc's; paper-literal and the baseline sum every hit, as printed.
TEST(ObstacleForce, FilterIsSmcOnly) {
  ControllerParams p;
  p.nearest_obstacle = true;
  p.nearest_fade = 0.2;
  RobotConfig robot;
  const ObstacleFilter f = obstacle_filter(p, robot, 2.0);
  EXPECT_DOUBLE_EQ(f.cluster_gap, 2.0 * (robot.body_radius + p.oa.stop_margin));
  EXPECT_DOUBLE_EQ(f.keep_within, p.oa.d_safe);
  EXPECT_DOUBLE_EQ(f.fade, p.nearest_fade);
  EXPECT_DOUBLE_EQ(f.ignore_beyond, 2.0 + robot.body_radius + p.oa.stop_margin);
  for (ControllerKind k : {ControllerKind::PaperLiteral, ControllerKind::PotentialField}) {
    p.kind = k;
    const ObstacleFilter all = obstacle_filter(p, robot, 2.0);
    EXPECT_TRUE(std::isinf(all.cluster_gap) && std::isinf(all.ignore_beyond) && all.keep_within == 0.0);
  }
}

// The nearness fade (issue 10: with 3 m rays OA took the robot from DTG with nothing within 1.5 m):
// full claim up to d_safe, none from d_far on, never increasing with distance; off at d_far = 0.
TEST(ObstacleAvoidance, NearnessFadesTheClaimWithDistance) {
  EXPECT_DOUBLE_EQ(nearness(0.3, 0.4, 1.5), 1.0);
  EXPECT_DOUBLE_EQ(nearness(1.6, 0.4, 1.5), 0.0);
  EXPECT_NEAR(nearness(0.95, 0.4, 1.5), 0.5, 1e-12);
  for (double d = 0.0; d < 3.0; d += 0.01) {
    EXPECT_GE(nearness(d, 0.4, 1.5), nearness(d + 0.01, 0.4, 1.5));
    EXPECT_DOUBLE_EQ(nearness(d, 0.4, 0.0), 1.0);  // off
  }
  // In the layer: the same obstacle claims A near, A * nearness farther, nothing beyond d_far; the
  // heading it asks for does not change.
  ObstacleAvoidanceParams faded;
  faded.d_far = 1.5;
  for (double d : {0.5, 1.0, 1.4, 2.0}) {
    ObstacleAvoidance with(faded), without(ObstacleAvoidanceParams{});
    const Perception p = with_obstacle(0.0, 0.3, d);  // nearly dead ahead: A near 1
    const BehaviourOutput a = with.step(p), b = without.step(p);
    EXPECT_NEAR(a.claim, b.claim * nearness(d, faded.d_safe, faded.d_far), 1e-12) << d;
    EXPECT_DOUBLE_EQ(a.dphi, b.dphi);
  }
}
