#include "smbc/control/time_to_collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "smbc/control/controller.hpp"
#include "smbc/core/angle.hpp"

using namespace smbc::control;
namespace core = smbc::core;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCruise = 0.3, kLook = 0.4, kStop = 0.15;

// A robot at the origin heading +x at `speed`, the goal 5 m ahead, the movers given, seeing `rays`.
// Not copyable: p views this scene's own vectors.
struct Scene {
  std::vector<MovingDisc> movers;
  std::vector<RangeReading> rays;
  Perception p;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  Scene(std::vector<MovingDisc> m, double speed = kCruise, std::vector<RangeReading> r = {})
      : movers(std::move(m)), rays(std::move(r)) {
    p.dt = 0.02;
    p.goal = {5, 0};
    p.velocity = {speed, 0};
    p.ranges = rays;
    p.movers = movers;
  }
};

TimeToCollision layer() { return TimeToCollision({.enabled = true}, kCruise, kLook, kStop); }

}  // namespace

// Step 1 by cases: head-on, a miss, parting, standing still, overlapping.
TEST(TimeToCollision, MeetsAtTheRadiusAndNeverWhenPartingOrMissing) {
  EXPECT_DOUBLE_EQ(time_to_collision({1, 0}, {-1, 0}, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(time_to_collision({3, 4}, {-3, -4}, 1.0), 0.8);  // |p| = 5 closes at 5 m/s
  EXPECT_EQ(time_to_collision({1, 0.6}, {-1, 0}, 0.5), kInf);       // passes 0.6 off: a miss
  EXPECT_EQ(time_to_collision({1, 0}, {1, 0}, 0.5), kInf);          // parting
  EXPECT_EQ(time_to_collision({1, 0}, {0, 0}, 0.5), kInf);          // neither moves
  EXPECT_EQ(time_to_collision({0.3, 0}, {-1, 0}, 0.5), 0.0);        // within and closing: now
  EXPECT_EQ(time_to_collision({0.3, 0}, {0, 1}, 0.5), kInf);        // within, sliding off: parting
}

// Step 1's property: at the time returned the distance is the radius, and before it always more;
// with no time, the closest approach ahead is not within the radius.
TEST(TimeToCollision, IsTheFirstTimeTheDistanceReachesTheRadius) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  int met = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p(u(rng), u(rng)), v(u(rng), u(rng));
    const double radius = 0.1 + std::abs(u(rng)) / 4.0;
    if (p.norm() <= radius) continue;
    const double t = time_to_collision(p, v, radius);
    if (std::isfinite(t)) {
      ++met;
      EXPECT_NEAR((p + v * t).norm(), radius, 1e-9);
      for (int k = 0; k < 20; ++k) EXPECT_GT((p + v * (t * k / 20.0)).norm(), radius - 1e-12);
    } else {
      const double s = std::max(0.0, -p.dot(v) / std::max(v.squaredNorm(), 1e-300));  // closest approach
      EXPECT_GT((p + v * s).norm(), radius - 1e-9);
    }
  }
  EXPECT_GT(met, 100);  // not vacuous
}

TEST(TimeToCollision, MinOverMoversIsTheSoonest) {
  const Scene s({{{2, 0}, {-0.3, 0}, 0.1}, {{1, 0}, {-0.3, 0}, 0.1}, {{0, 2}, {0, 1}, 0.1}});
  // The second, 1 m ahead, closing at 0.6 m/s: |1 - 0.6 t| = 0.25.
  EXPECT_NEAR(min_time_to_collision(s.p, s.p.velocity, kStop), 0.75 / 0.6, 1e-12);
  const Scene none({});
  EXPECT_EQ(min_time_to_collision(none.p, none.p.velocity, kStop), kInf);
}

// Steps 2-4: nothing moving, or a mover that will not meet the robot, claims nothing; a mover
// head-on claims the robot, which turns right (the passing rule), onto a heading that meets nothing
// within the horizon.
TEST(TimeToCollision, HeadOnTurnsRightOntoASafeHeadingAndClaims) {
  TimeToCollision l = layer();
  const Scene none({});
  EXPECT_EQ(l.step(none.p).claim, 0.0);
  const Scene parting({{{1, 0}, {0.5, 0}, 0.1}, {{0, 1}, {0, 0.3}, 0.1}});
  EXPECT_EQ(l.step(parting.p).claim, 0.0);
  const Scene far({{{5, 0}, {-0.3, 0}, 0.1}});  // due in about 7.9 s, beyond the 4 s horizon
  EXPECT_EQ(l.step(far.p).claim, 0.0);

  const Scene head_on({{{1.0, 0}, {-0.3, 0}, 0.1}});  // due in 1.25 s: within half the horizon
  l.reset();
  const BehaviourOutput out = l.step(head_on.p);
  EXPECT_EQ(out.claim, 1.0);
  EXPECT_LT(out.dphi, 0.0);
  const Vec2 v = kCruise * Vec2(std::cos(out.dphi), std::sin(out.dphi));
  EXPECT_GE(min_time_to_collision(head_on.p, v, kStop), TimeToCollisionParams{}.horizon);
  // The least turn that is safe: 5 degrees less is not.
  const double less = out.dphi + std::numbers::pi / 36.0;
  EXPECT_LT(min_time_to_collision(head_on.p, kCruise * Vec2(std::cos(less), std::sin(less)), kStop),
            TimeToCollisionParams{}.horizon);
}

// Step 3's scan test: with a wall on the right, the head-on robot passes on the left instead.
TEST(TimeToCollision, TakesTheLeftWhenTheScanBlocksTheRight) {
  std::vector<RangeReading> wall;  // y = -0.2 seen by rays every 2 degrees up to 3 m
  for (int k = -179; k <= 180; k += 2) {
    const double b = k * std::numbers::pi / 180.0;
    if (std::sin(b) < -1e-9 && 0.2 / -std::sin(b) <= 3.0) wall.push_back({b, 0.2 / -std::sin(b), true});
  }
  TimeToCollision l = layer();
  const Scene s({{{1.0, 0}, {-0.3, 0}, 0.1}}, kCruise, wall);
  const BehaviourOutput out = l.step(s.p);
  EXPECT_EQ(out.claim, 1.0);
  EXPECT_GT(out.dphi, 0.0);
  EXPECT_TRUE(path_free(s.p, out.dphi, kStop, kLook));
}

// Caught from behind by a faster mover on its own path: the robot leaves the path sideways instead
// of fleeing ahead of it.
TEST(TimeToCollision, SteersOutOfTheWayOfAMoverFromBehind) {
  TimeToCollision l = layer();
  const Scene s({{{-0.8, 0}, {0.6, 0}, 0.1}});
  const BehaviourOutput out = l.step(s.p);
  EXPECT_EQ(out.claim, 1.0);
  EXPECT_NE(out.dphi, 0.0);
  const Vec2 v = kCruise * Vec2(std::cos(out.dphi), std::sin(out.dphi));
  EXPECT_GE(min_time_to_collision(s.p, v, kStop), TimeToCollisionParams{}.horizon);
}

// Step 3's hysteresis: once on the left, the robot stays there when the right is only a little
// cheaper (a mover slightly left of the line would otherwise send it right).
TEST(TimeToCollision, KeepsItsSideAgainstASmallAdvantage) {
  TimeToCollision l = layer();
  const Scene left_first({{{1.0, -0.2}, {-0.3, 0}, 0.1}}, kCruise, {});
  const Scene right_first({{{1.0, 0.05}, {-0.3, 0}, 0.1}}, kCruise, {});
  EXPECT_LT(l.step(right_first.p).dphi, 0.0);  // mover a little left: right is cheaper
  l.reset();
  EXPECT_GT(l.step(left_first.p).dphi, 0.0);   // well right: left, despite the passing rule
  EXPECT_GT(l.step(right_first.p).dphi, 0.0);  // stays left
}

TEST(TimeToCollision, IsStackedFirstInSmcOnly) {
  ControllerParams p;
  p.ttc.enabled = true;
  for (ControllerKind kind : {ControllerKind::Smc, ControllerKind::PaperLiteral, ControllerKind::PotentialField}) {
    p.kind = kind;
    Controller c(p, RobotConfig{});
    const std::vector<RangeReading> none;
    const ControlOutput out = c.step({0.0, 0.02, Pose2{}, true, {1, 0}, none});
    EXPECT_EQ(out.trace.layers().front().name == "ttc", kind == ControllerKind::Smc);
  }
}
