#include "smbc/control/escape.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "smbc/control/controller.hpp"
#include "smbc/core/angle.hpp"

using namespace smbc::control;
namespace core = smbc::core;

namespace {

constexpr double kFollow = 0.4, kStop = 0.15, kBody = 0.1;

// A robot at (x, y) heading `yaw`, the goal at `goal`, seeing `rays` (robot frame). Not copyable:
// p.ranges views this scene's own rays.
struct Scene {
  std::vector<RangeReading> rays;
  Perception p;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  Scene(double x, double y, double yaw, Vec2 goal, std::vector<RangeReading> r) : rays(std::move(r)) {
    p.dt = 0.02;
    p.pose = {x, y, yaw};
    p.goal = goal;
    p.ranges = rays;
    p.obstacles = obstacle_force(p.ranges, yaw, 1.0);
  }
};

// A straight wall along the robot's heading, `d` to its right (side +1) or left (-1), seen by rays
// every 2 degrees up to 3 m.
std::vector<RangeReading> wall_beside(double d, int side) {
  std::vector<RangeReading> rays;
  for (int k = -179; k <= 180; k += 2) {
    const double b = k * std::numbers::pi / 180.0;
    const double s = -side * std::sin(b);  // > 0 toward the wall
    if (s > 1e-9 && d / s <= 3.0) rays.push_back({b, d / s, true});
  }
  return rays;
}

}  // namespace

// Step 3, the hand rule along a wall: further than the disc's radius plus the look-ahead's reach
// it converges on the wall, just outside the radius it runs parallel, within the radius it turns
// away; on the other side the signs mirror.
TEST(Escape, FollowHeadingConvergesOnAWallThenRunsParallel) {
  for (int side : {1, -1}) {
    auto heading = [&](double d) {
      const Scene s(0, 0, 0.3, {5, 0}, wall_beside(d, side));
      const FollowHeading f = follow_heading(s.p, side, kStop, kFollow, 2.0 * kFollow);
      EXPECT_TRUE(f.found) << d;
      return core::wrap_angle(f.heading - 0.3);
    };
    EXPECT_LT(side * heading(0.3), -0.1);  // toward the wall
    EXPECT_NEAR(heading(kStop + 0.01), 0.0, 1e-9);
    EXPECT_GT(side * heading(kStop - 0.03), 0.1);  // away from it
    // Converging, the disc's path just clears the wall within the look-ahead: sin(a) <= (d - r) / L.
    const double a = std::abs(heading(0.3));
    EXPECT_LE(kFollow * std::sin(a), 0.3 - kStop + 1e-9);
    EXPECT_GT(kFollow * std::sin(a + 5.0 * std::numbers::pi / 180.0), 0.3 - kStop);
  }
}

// Nothing on the followed side within the sense range, or nowhere free to go: no heading.
TEST(Escape, FollowHeadingNeedsTheBoundaryOnItsSideAndAFreeHeading) {
  const Scene left_only(0, 0, 0, {5, 0}, wall_beside(0.3, -1));
  EXPECT_FALSE(follow_heading(left_only.p, 1, kStop, kFollow, 2.0 * kFollow).found);
  EXPECT_TRUE(follow_heading(left_only.p, -1, kStop, kFollow, 2.0 * kFollow).found);
  const Scene far(0, 0, 0, {5, 0}, wall_beside(1.0, 1));
  EXPECT_FALSE(follow_heading(far.p, 1, kStop, kFollow, 2.0 * kFollow).found);
  std::vector<RangeReading> ring;
  for (int k = 0; k < 360; k += 2) ring.push_back({k * std::numbers::pi / 180.0, 0.2, true});
  const Scene enclosed(0, 0, 0, {5, 0}, ring);
  EXPECT_FALSE(follow_heading(enclosed.p, 1, kStop, kFollow, 2.0 * kFollow).found);
}

TEST(Escape, PathFreeTestsABodyWideStraightPath) {
  const Scene one(0, 0, 0.5, {3, 0}, {{0.05, 0.8, true}});  // the hit almost dead ahead
  EXPECT_FALSE(path_free(one.p, 0.5, kStop, 1.0));
  EXPECT_TRUE(path_free(one.p, 0.5, kStop, 0.5));            // beyond the length
  EXPECT_TRUE(path_free(one.p, 0.5 + 0.5, kStop, 1.0));      // 0.35 m off that path
  EXPECT_FALSE(path_free(one.p, 0.5 + 0.1, kStop, 1.0));     // 0.04 m off it
}

// 16 rays (22.5 degrees apart) from a robot at the origin heading +x, reading `hit` at the given
// bearings (degrees) and nothing elsewhere.
std::vector<RangeReading> sparse_ring(std::vector<std::pair<double, double>> hits) {
  std::vector<RangeReading> rays;
  for (int k = 0; k < 16; ++k) {
    const double deg = k * 22.5 - (k > 8 ? 360.0 : 0.0);
    RangeReading r{deg * std::numbers::pi / 180.0, 0.8, false};
    for (const auto& [b, range] : hits)
      if (std::abs(b - deg) < 1e-9) r = {r.bearing, range, true};
    rays.push_back(r);
  }
  return rays;
}

// The range along bearing `deg` to the line through a and b (robot frame), or 0.8 (a miss).
double to_line(double deg, const Vec2& a, const Vec2& b) {
  const Vec2 d(std::cos(deg * std::numbers::pi / 180.0), std::sin(deg * std::numbers::pi / 180.0)), e = b - a;
  const double den = d.x() * e.y() - d.y() * e.x();
  const double t = (a.x() * e.y() - a.y() * e.x()) / den;
  return t > 0.0 ? t : 0.8;
}

// Corners between rays: two hits 0.145 m away at 45 and 67.5 degrees leave a body of 0.1 m a straight
// path ahead, yet a right-angled corner through both can stand at 0.114 m on their bisector, 0.095 m
// off the path (the spiral's camera run hit one so, in the escape). Such a gap blocks the path; a
// straight wall read by the same two rays and the next does not; the same scan's rays 1 degree
// apart are left as they were.
TEST(Escape, PathFreeSeesACornerThatCouldStandBetweenTwoRays) {
  const Scene gap(0, 0, 0, {3, 0}, sparse_ring({{45.0, 0.145}, {67.5, 0.145}}));
  EXPECT_FALSE(path_free(gap.p, 0.0, 0.1, 0.3));
  EXPECT_TRUE(path_free(gap.p, 0.0, 0.09, 0.3));  // the corner 0.095 m off: a thinner body passes

  // The corner itself, with a further hit on each face: the faces' lines meet there.
  const Vec2 c = 0.114 * Vec2(std::cos(56.25 * std::numbers::pi / 180.0), std::sin(56.25 * std::numbers::pi / 180.0));
  const Vec2 p1 = 0.145 * Vec2(std::cos(std::numbers::pi / 4.0), std::sin(std::numbers::pi / 4.0));
  const Vec2 p2 = 0.145 * Vec2(std::cos(3.0 * std::numbers::pi / 8.0), std::sin(3.0 * std::numbers::pi / 8.0));
  const Scene corner(0, 0, 0, {3, 0},
                     sparse_ring({{22.5, to_line(22.5, c, p1)}, {45.0, 0.145}, {67.5, 0.145}, {90.0, to_line(90.0, c, p2)}}));
  EXPECT_FALSE(path_free(corner.p, 0.0, 0.1, 0.3));

  // A wall along the path 0.105 m to the left, read by every ray that meets it: free.
  std::vector<std::pair<double, double>> wall;
  for (double deg = 22.5; deg < 180.0; deg += 22.5) wall.push_back({deg, 0.105 / std::sin(deg * std::numbers::pi / 180.0)});
  const Scene flat(0, 0, 0, {3, 0}, sparse_ring(wall));
  EXPECT_TRUE(path_free(flat.p, 0.0, 0.1, 0.3));

  std::vector<RangeReading> dense;
  for (int k = 0; k < 360; ++k) dense.push_back({k * std::numbers::pi / 180.0, 0.8, false});
  dense[45] = {dense[45].bearing, 0.145, true};
  dense[46] = {dense[46].bearing, 0.145, true};
  const Scene fine(0, 0, 0, {3, 0}, dense);
  EXPECT_TRUE(path_free(fine.p, 0.0, 0.1, 0.3));
}

TEST(Escape, GoalPathFreeLooksTowardTheGoal) {
  // The robot heads +x; the goal to its left: a hit ahead is beside that path, one to the left on it.
  const Scene ahead(0, 0, 0, {0, 3}, {{0.0, 0.5, true}});
  EXPECT_TRUE(goal_path_free(ahead.p, kStop, 1.0));
  const Scene left(0, 0, 0, {0, 3}, {{std::numbers::pi / 2.0, 0.5, true}});
  EXPECT_FALSE(goal_path_free(left.p, kStop, 1.0));
  EXPECT_TRUE(goal_path_free(left.p, kStop, 0.3));
  // The goal nearer than `clear`: only the way to it counts.
  const Scene short_way(0, 0, 0, {0, 0.3}, {{std::numbers::pi / 2.0, 0.5, true}});
  EXPECT_TRUE(goal_path_free(short_way.p, kStop, 1.0));
}

// Steps 1, 2 and 4 over time: a robot held still before a wall between it and the goal.
TEST(Escape, StartsAfterTheStallFlipsSideByDoublingSweepsAndLeavesOnProgress) {
  EscapeParams params;
  params.enabled = true;
  params.stall_time = 5.0;
  params.sweep_time = 2.0;
  Escape esc(params, kFollow, kStop, kBody);
  // The wall dead ahead, the goal ahead and a little to the left: the side that turns toward the
  // goal is +1 (turn left, the wall on the right).
  const std::vector<RangeReading> wall{{0.0, 0.35, true}, {-0.4, 0.38, true}, {0.4, 0.38, true}};
  std::vector<std::pair<double, int>> sides;  // (t, side) at every change
  int last = 0;
  for (int k = 0; k <= 1000; ++k) {  // 20 s
    Scene s(0, 0, 0, {3, 0.2}, wall);
    s.p.t = 0.02 * k;
    const BehaviourOutput out = esc.step(s.p);
    EXPECT_EQ(out.claim, esc.side() != 0 ? 1.0 : 0.0);
    if (esc.side() != last) sides.emplace_back(s.p.t, last = esc.side());
  }
  ASSERT_EQ(sides.size(), 4u);
  EXPECT_NEAR(sides[0].first, 5.0, 0.021);
  EXPECT_EQ(sides[0].second, 1);
  EXPECT_NEAR(sides[1].first, 7.0, 0.021);  // after sweep_time
  EXPECT_EQ(sides[1].second, -1);
  EXPECT_NEAR(sides[2].first, 11.0, 0.021);  // after twice that
  EXPECT_EQ(sides[2].second, 1);
  EXPECT_NEAR(sides[3].first, 19.0, 0.021);  // and four times
  EXPECT_EQ(sides[3].second, -1);

  // Closer by more than `progress` and nothing in the way: the escape ends, and the next stall
  // needs stall_time again.
  Scene through(2.0, 0.2, 0, {3, 0.2}, {{-std::numbers::pi / 2.0, 0.4, true}});
  through.p.t = 20.02;
  EXPECT_EQ(esc.step(through.p).claim, 0.0);
  EXPECT_EQ(esc.side(), 0);
  through.p.t = 24.0;  // held there, 3.98 s later
  EXPECT_EQ(esc.step(through.p).claim, 0.0);
}

// Step 4's leave_progress: 0.1 m closer than where the escape began, with a free path toward the
// goal, ends it only when leave_progress is below 0.1 m (0: any closer).
TEST(Escape, LeavesOnceCloserByLeaveProgress) {
  auto claim_closer = [](double leave_progress) {
    EscapeParams params;
    params.stall_time = 1.0;
    params.return_radius = 0.0;
    params.leave_progress = leave_progress;
    Escape esc(params, kFollow, kStop, kBody);
    const std::vector<RangeReading> wall{{0.0, 0.35, true}, {-0.4, 0.38, true}, {0.4, 0.38, true}};
    for (int k = 0; k <= 60; ++k) {  // 1.2 s held before the wall: the escape starts at 1 s
      Scene s(0, 0, 0, {3, 0.2}, wall);
      s.p.t = 0.02 * k;
      esc.step(s.p);
    }
    EXPECT_NE(esc.side(), 0);
    Scene closer(0.1, 0.0, 0, {3, 0.2}, {{-std::numbers::pi / 2.0, 0.4, true}});
    closer.p.t = 1.22;
    return esc.step(closer.p).claim;
  };
  EXPECT_EQ(claim_closer(0.2), 1.0);
  EXPECT_EQ(claim_closer(0.05), 0.0);
  EXPECT_EQ(claim_closer(0.0), 0.0);
}

TEST(Escape, ClaimsNothingWhileTheRobotProgresses) {
  EscapeParams params;
  params.enabled = true;
  params.stall_time = 1.0;
  Escape esc(params, kFollow, kStop, kBody);
  for (int k = 0; k < 2000; ++k) {  // 40 s toward a goal 10 m away, a wall beside
    Scene s(0.005 * k, 0, 0, {10, 0}, {{-std::numbers::pi / 2.0, 0.3, true}});
    s.p.t = 0.02 * k;
    EXPECT_EQ(esc.step(s.p).claim, 0.0);
  }
}

// Step 3's fallback: three hits 120 degrees apart between the body (0.10 m) and the stop range
// (0.15 m), as in BARN world 282. Every heading has one of them ahead within the stop range, so no
// path that wide is free, but the body fits between two of them. Without the fallback (body
// radius = stop range) the escape finds nothing and never claims.
TEST(Escape, PinnedWithinTheStopMarginFollowsOnABodyWidePath) {
  std::vector<RangeReading> pinned;
  for (int k = -1; k <= 1; ++k) pinned.push_back({k * 2.0 * std::numbers::pi / 3.0, 0.13, true});
  const Scene s(0, 0, 0, {5, 0.5}, pinned);
  for (int side : {1, -1}) {
    EXPECT_FALSE(follow_heading(s.p, side, kStop, kFollow, 2.0 * kFollow).found);
    const FollowHeading f = follow_heading(s.p, side, kBody, kFollow, 2.0 * kFollow);
    ASSERT_TRUE(f.found);
    EXPECT_TRUE(path_free(s.p, f.heading, kBody, kFollow));
  }
  EscapeParams params;
  params.stall_time = 1.0;
  params.return_radius = 0.0;
  auto claims = [&](double body) {
    Escape esc(params, kFollow, kStop, body);
    double claimed = 0.0;
    for (int k = 0; k <= 100; ++k) {  // 2 s held still
      Scene held(0, 0, 0, {5, 0.5}, pinned);
      held.p.t = 0.02 * k;
      claimed = std::max(claimed, esc.step(held.p).claim);
    }
    return claimed;
  };
  EXPECT_EQ(claims(kBody), 1.0);
  EXPECT_EQ(claims(kStop), 0.0);
}

// Step 1's return test, on robots that make no progress toward a goal far behind a wall: one held
// still (pinned) and one on a loop start to follow; one that drives down a corridor and back, and
// one on a long straight detour, do not.
TEST(Escape, StartsOnlyOnceTheRobotHasComeBackTheSameWay) {
  EscapeParams params;  // stall 15 s, return radius 0.25 m
  ASSERT_GT(params.return_radius, 0.0);
  // Walls on both sides, so that either side has a boundary to follow.
  const std::vector<RangeReading> wall{{std::numbers::pi / 2.0, 0.3, true}, {-std::numbers::pi / 2.0, 0.3, true}};
  const Vec2 goal{0.0, 50.0};  // 50 m away: any of these paths keeps about the same distance
  // The time (s) the escape first claims for a robot at pose(t) over 60 s; -1: never.
  auto first_claim = [&](auto pose) {
    Escape esc(params, kFollow, kStop, kBody);
    for (int k = 0; k <= 3000; ++k) {
      const double t = 0.02 * k;
      const Pose2 q = pose(t);
      Scene s(q.x, q.y, q.yaw, goal, wall);
      s.p.t = t;
      if (esc.step(s.p).claim > 0.0) return t;
    }
    return -1.0;
  };
  // Pinned, its heading chattering: claimed at the stall.
  EXPECT_NEAR(first_claim([](double t) { return Pose2{0.0, 0.0, std::fmod(t, 0.4) < 0.2 ? 0.5 : -2.5}; }), 15.0, 0.021);
  // A loop of radius 1 m once every 12 s (not within 0.25 m of itself sooner): claimed at the first
  // return the same way after the stall, 24 s (its passes at 12 s come sooner than stall_time).
  const double w = 2.0 * std::numbers::pi / 12.0;
  const double loop = first_claim([&](double t) {
    return Pose2{std::cos(w * t) - 1.0, std::sin(w * t), w * t + std::numbers::pi / 2.0};
  });
  EXPECT_GT(loop, 15.0);
  EXPECT_LT(loop, 24.6);
  // Down a 4 m corridor (at 0.3 m/s, 13.3 s) and back past the start the other way: no claim.
  EXPECT_EQ(first_claim([](double t) {
              const double s = 0.3 * t, x = s < 4.0 ? s : 8.0 - s;
              return Pose2{x, 0.0, s < 4.0 ? 0.0 : std::numbers::pi};
            }),
            -1.0);
  // A straight detour across the goal's line of sight: no progress, no return.
  EXPECT_EQ(first_claim([](double t) { return Pose2{0.3 * t - 9.0, 0.0, 0.0}; }), -1.0);
  // Without the return test (return_radius 0) no progress alone starts it: the detour is claimed.
  params.return_radius = 0.0;
  EXPECT_GT(first_claim([](double t) { return Pose2{0.3 * t - 9.0, 0.0, 0.0}; }), 0.0);
}

// Only smc stacks it, and only when enabled: escape, OA, DTG in that order.
TEST(Escape, StackedAboveOaInSmcOnly) {
  const RobotConfig robot;
  for (ControllerKind kind : {ControllerKind::Smc, ControllerKind::PaperLiteral}) {
    ControllerParams p;
    p.kind = kind;
    p.escape.enabled = true;
    Controller c(p, robot);
    ControlInput in;
    in.dt = 0.02;
    in.goal = {1, 0};
    const ControlOutput out = c.step(in);
    if (kind == ControllerKind::Smc) {
      ASSERT_EQ(out.trace.layers().size(), 4u);
      EXPECT_EQ(out.trace.layers()[0].name, "ttc");
      EXPECT_EQ(out.trace.layers()[1].name, "escape");
      EXPECT_EQ(out.trace.layers()[2].name, "oa");
    } else {
      EXPECT_EQ(out.trace.layers().size(), 2u);
    }
  }
}
