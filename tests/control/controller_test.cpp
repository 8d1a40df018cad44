#include "smbc/control/controller.hpp"

#include <gtest/gtest.h>

#include "smbc/core/input_error.hpp"

#include <algorithm>
#include <array>
#include <span>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "smbc/control/plant.hpp"

using namespace smbc::control;

// Every allocation of this test program is counted (see StepDoesNotAllocate); nothing else changes.
// (The array and nothrow forms call these.) noinline: inlined into a caller, GCC 12 pairs the free
// with the caller's `new` and warns -Wmismatched-new-delete, a false positive.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

TEST(Controller, LostPoseGivesZeroCommand) {
  Controller c({}, {});
  ControlInput in;
  in.dt = 0.02;
  in.goal = {3, 0};
  for (int k = 0; k < 20; ++k) {
    in.t = k * 0.02;
    c.step(in);
  }
  in.pose_valid = false;
  const ControlOutput out = c.step(in);
  EXPECT_EQ(out.wheels.right, 0.0);
  EXPECT_EQ(out.wheels.left, 0.0);
}

TEST(Controller, StopsAtTheGoal) {
  Controller c({}, {});
  ControlInput in;
  in.dt = 0.02;
  in.pose = {1.0, 1.0, 0.0};
  in.goal = {1.02, 1.0};
  const ControlOutput out = c.step(in);
  EXPECT_TRUE(out.trace.goal_reached);
  EXPECT_EQ(out.wheels.right, 0.0);
}

TEST(Controller, ReachesAGoalInFreeSpace) {
  for (ControllerKind kind : {ControllerKind::Smc, ControllerKind::PaperLiteral, ControllerKind::PotentialField}) {
    ControllerParams p;
    p.kind = kind;
    const RobotConfig robot;
    Controller c(p, robot);
    Pose2 q{0, 0, 2.0};
    bool reached = false;
    for (int k = 0; k < 3000 && !reached; ++k) {
      const ControlOutput out = c.step({k * 0.02, 0.02, q, true, {2.0, -1.0}, {}});
      reached = out.trace.goal_reached;
      q = integrate_pose(q, body_velocity(out.wheels, robot.axle_length), 0.02);
    }
    EXPECT_TRUE(reached) << to_string(kind);
  }
}

TEST(Controller, NoNanOnRandomStates) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-5, 5), yaw(-10, 10), range(0.0, 1.0), u(0, 1);
  for (ControllerKind kind : {ControllerKind::Smc, ControllerKind::PaperLiteral, ControllerKind::PotentialField}) {
    ControllerParams p;
    p.kind = kind;
    const RobotConfig robot;
    Controller c(p, robot);
    for (int k = 0; k < 5000; ++k) {
      std::vector<RangeReading> rays(16);
      for (int i = 0; i < 16; ++i) rays[i] = {i * M_PI / 8, range(rng), u(rng) < 0.3};
      if (k % 97 == 0) rays.assign(16, {0.0, 0.0, true});  // touching on every ray
      ControlInput in{k * 0.02, 0.02, {pos(rng), pos(rng), yaw(rng)}, true, {pos(rng), pos(rng)}, rays};
      const ControlOutput out = c.step(in);
      ASSERT_TRUE(std::isfinite(out.wheels.right) && std::isfinite(out.wheels.left)) << to_string(kind) << " k=" << k;
      ASSERT_TRUE(std::isfinite(out.trace.phi_ref));
      ASSERT_LE(std::abs(out.wheels.right), robot.max_wheel_speed + 1e-12);
      ASSERT_LE(std::abs(out.wheels.left), robot.max_wheel_speed + 1e-12);
      if (k % 500 == 0) c.reset();
    }
  }
}

// Issue 10: the body never runs faster than v_max. Closed loop over random scans, goals that jump
// and poses that jump back now and then (a tracker's glitch, which leaves the motion controller's
// reference point ahead); the wheels run through their acceleration limit as the plant runs them.
// The robot of BARN's headline run, wheels twice as fast as v_max: with the cap off the same loop
// drives the body faster (0.59 m/s), so the check can fail. (With wheels at 0.4 m/s and v_max 0.3
// the uncapped loop stays under v_max since the governor's braking rule was mended: its overspeed
// there was that rule's.)
TEST(Controller, TheBodyNeverRunsFasterThanVMax) {
  double fastest_uncapped = 0.0;
  for (const auto& [cap, nearest] : {std::pair{true, true}, {true, false}, {false, true}, {false, false}}) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> pos(-3, 3), range(0.05, 1.0), u(0, 1);
    ControllerParams p;
    p.velocity.cap = cap;
    p.nearest_obstacle = nearest;
    p.velocity.v_max = 0.5;
    RobotConfig robot;
    robot.max_wheel_speed = 1.0;
    Controller c(p, robot);
    WheelSpeeds applied;
    Pose2 pose{0.0, 0.0, 0.0};
    Vec2 goal{pos(rng), pos(rng)};
    double fastest = 0.0;
    for (int k = 0; k < 20000; ++k) {
      std::vector<RangeReading> rays(16);
      for (int i = 0; i < 16; ++i) rays[i] = {i * M_PI / 8, range(rng), u(rng) < 0.15};
      if (k % 400 == 0) goal = {pos(rng), pos(rng)};
      if (k % 50 == 25) pose = {pose.x - 0.05 * std::cos(pose.yaw), pose.y - 0.05 * std::sin(pose.yaw), pose.yaw};
      ControlInput in{k * 0.02, 0.02, pose, true, goal, rays};
      in.applied = applied;
      const ControlOutput out = c.step(in);
      if (cap) {
        ASSERT_LE(std::abs(0.5 * (out.wheels.right + out.wheels.left)), p.velocity.v_max + 1e-12) << k;
      }
      applied = limit_wheels(out.wheels, applied, robot, in.dt);
      const BodyVelocity v = body_velocity(applied, robot.axle_length);
      fastest = std::max(fastest, std::abs(v.v));
      pose = integrate_pose(pose, v, in.dt);
    }
    if (cap) {
      EXPECT_LE(fastest, p.velocity.v_max + 1e-12) << "nearest " << nearest;
    } else {
      fastest_uncapped = std::max(fastest_uncapped, fastest);
    }
  }
  EXPECT_GT(fastest_uncapped, 0.5 + 0.02);
}

TEST(Controller, ParseKinds) {
  for (ControllerKind kind : {ControllerKind::Smc, ControllerKind::PaperLiteral, ControllerKind::PotentialField})
    EXPECT_EQ(parse_controller_kind(to_string(kind)), kind);
  EXPECT_FALSE(parse_controller_kind("pid"));
}

TEST(Controller, ValidateNamesTheParameter) {
  ControllerParams p;
  p.velocity.v_max = -1;
  try {
    validate(p, {});
    FAIL();
  } catch (const smbc::core::InputError& e) {
    EXPECT_EQ(e.key(), "velocity.v_max");
    EXPECT_TRUE(e.file().empty());
  }
}

TEST(Controller, GoalMaskIgnoresObstaclesBeyondTheGoal) {
  // Heading +x at a goal 0.3 m ahead, a wall 0.6 m ahead (past the goal): with the mask (smc) OA
  // claims nothing and the robot keeps its heading; paper-literal gives the wall A = 1 (eq. 22).
  const std::vector<RangeReading> wall{{0.0, 0.6, true}, {0.2, 0.61, true}, {-0.2, 0.61, true}};
  ControlInput in{0.0, 0.02, {0.0, 0.0, 0.0}, true, {0.3, 0.0}, wall};
  ControllerParams smc;
  const ControlOutput masked = Controller(smc, {}).step(in);
  EXPECT_EQ(masked.trace.a, 0.0);
  EXPECT_NEAR(masked.trace.phi_ref, 0.0, 1e-12);
  ControllerParams lit;
  lit.kind = ControllerKind::PaperLiteral;
  const ControlOutput unmasked = Controller(lit, {}).step(in);
  EXPECT_NEAR(unmasked.trace.a, 1.0, 0.05);
  // The same wall 0.2 m ahead of a goal 0.6 m away is in the way for both.
  const std::vector<RangeReading> near{{0.0, 0.3, true}};
  ControlInput in2{0.0, 0.02, {0.0, 0.0, 0.0}, true, {0.6, 0.0}, near};
  EXPECT_GT(Controller(smc, {}).step(in2).trace.a, 0.9);
}

namespace {

// Checks the per-layer trace of one tick against the legacy columns and the arbitration.
void expect_consistent(const ControlOutput& out, ControllerKind kind, double yaw) {
  const ControlTrace& t = out.trace;
  const auto layers = t.layers();
  if (kind == ControllerKind::PotentialField) {
    ASSERT_EQ(layers.size(), 1u);
    EXPECT_EQ(layers[0].name, "potential-field");
    // No "oa" or "dtg" layer: the legacy columns stay 0, as before the per-layer trace.
    EXPECT_EQ(t.a, 0.0);
    EXPECT_EQ(t.b, 0.0);
    EXPECT_EQ(t.dphi_oa, 0.0);
    EXPECT_EQ(t.dphi_dtg, 0.0);
  } else {
    // Priority order: time to collision and the escape (smc only, each when enabled), OA, DTG.
    std::size_t oa = 0;
    if (oa < layers.size() && layers[oa].name == "ttc") ++oa;
    if (oa < layers.size() && layers[oa].name == "escape") ++oa;
    if (oa > 0) {
      EXPECT_EQ(kind, ControllerKind::Smc);
    }
    ASSERT_EQ(layers.size(), oa + 2);
    EXPECT_EQ(layers[oa].name, "oa");
    EXPECT_EQ(layers[oa + 1].name, "dtg");
    EXPECT_EQ(t.a, layers[oa].weight);
    EXPECT_EQ(t.dphi_oa, layers[oa].dphi);
    EXPECT_EQ(t.b, layers[oa + 1].weight);
    EXPECT_EQ(t.dphi_dtg, layers[oa + 1].dphi);
  }
  double sum = 0.0, phi_ref = yaw, used = 0.0;
  for (const LayerTrace& l : layers) {
    // w_i = claim_i * (1 - sum of the weights above), arbitration.hpp.
    EXPECT_DOUBLE_EQ(l.weight, std::clamp(l.claim, 0.0, 1.0) * (1.0 - used));
    used += l.weight;
    sum += l.weight;
    phi_ref += l.weight * l.weight * l.dphi;  // eq. 23
  }
  if (t.goal_reached) {
    for (const LayerTrace& l : layers) {
      EXPECT_EQ(l.weight, 0.0);
      EXPECT_EQ(l.claim, 0.0);
      EXPECT_EQ(l.dphi, 0.0);
    }
  } else {
    // The lowest layer claims 1 (DTG, the potential field), so the weights share out all of it.
    EXPECT_NEAR(sum, 1.0, 1e-15);
    EXPECT_NEAR(std::remainder(phi_ref - t.phi_ref, 2 * M_PI), 0.0, 1e-12);
  }
}

}  // namespace

TEST(Controller, TraceListsTheLayersInPriorityOrder) {
  // One obstacle at bearing 0.5 rad, 0.5 m (beyond d_safe = 0.4: proximity p = 0), goal 3 m ahead.
  // F_obs points away from it, at 0.5 - pi; heading 0: theta_BA = pi - 0.5, so
  // A = -cos(pi - 0.5) = cos(0.5) = 0.8776 (eq. 22), B = 1 - A = 0.1224.
  const std::vector<RangeReading> one{{0.5, 0.5, true}};
  const ControlInput in{0.0, 0.02, {0.0, 0.0, 0.0}, true, {3.0, 0.0}, one};
  ControllerParams paper_pair;  // OA over DTG alone
  paper_pair.ttc.enabled = false;
  paper_pair.escape.enabled = false;
  Controller c(paper_pair, {});
  const ControlOutput out = c.step(in);
  ASSERT_EQ(out.trace.layers().size(), 2u);
  EXPECT_NEAR(out.trace.layers()[0].claim, std::cos(0.5), 1e-12);
  EXPECT_NEAR(out.trace.layers()[0].weight, std::cos(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(out.trace.layers()[1].claim, 1.0);
  EXPECT_NEAR(out.trace.layers()[1].weight, 1.0 - std::cos(0.5), 1e-12);
  EXPECT_NE(out.trace.layers()[0].dphi, 0.0);
  // With the escape (escape.hpp) on top: it claims nothing before the robot has stalled.
  ControllerParams with_escape = paper_pair;
  with_escape.escape.enabled = true;
  const ControlOutput esc = Controller(with_escape, {}).step(in);
  ASSERT_EQ(esc.trace.layers().size(), 3u);
  EXPECT_EQ(esc.trace.layers()[0].name, "escape");
  EXPECT_EQ(esc.trace.layers()[0].weight, 0.0);
  EXPECT_EQ(esc.trace.layers()[1].weight, out.trace.layers()[0].weight);
  expect_consistent(esc, ControllerKind::Smc, 0.0);
  expect_consistent(out, ControllerKind::Smc, 0.0);
  // The default stack: time to collision (time_to_collision.hpp) on top, claiming nothing without
  // movers, then the escape, claiming nothing before a stall.
  const ControlOutput def = Controller({}, {}).step(in);
  ASSERT_EQ(def.trace.layers().size(), 4u);
  EXPECT_EQ(def.trace.layers()[0].name, "ttc");
  EXPECT_EQ(def.trace.layers()[1].name, "escape");
  EXPECT_EQ(def.trace.layers()[0].weight + def.trace.layers()[1].weight, 0.0);
  EXPECT_EQ(def.trace.layers()[2].weight, out.trace.layers()[0].weight);
  EXPECT_EQ(def.trace.phi_ref, out.trace.phi_ref);
  expect_consistent(def, ControllerKind::Smc, 0.0);

  // Closed loop past a disc of radius 0.3 m, every tick, for every controller; then the goal.
  for (ControllerKind kind : {ControllerKind::Smc, ControllerKind::PaperLiteral, ControllerKind::PotentialField}) {
    ControllerParams p;
    p.kind = kind;
    const RobotConfig robot;
    Controller ctl(p, robot);
    Pose2 q{0, 0, 0.1};
    const Vec2 goal{2.0, 0.0}, disc{1.0, 0.05};
    bool reached = false, avoided = false;
    for (int k = 0; k < 3000 && !reached; ++k) {
      std::vector<RangeReading> rays(16);
      for (int i = 0; i < 16; ++i) {
        const double bearing = i * M_PI / 8, a = q.yaw + bearing;
        const Vec2 d(std::cos(a), std::sin(a)), o = disc - q.position();
        const double along = o.dot(d), h2 = o.squaredNorm() - along * along;
        const double range = h2 < 0.09 && along > 0 ? along - std::sqrt(0.09 - h2) : 0.0;
        rays[i] = {bearing, range, range > 0.0 && range < 0.8};
      }
      const ControlOutput o = ctl.step({k * 0.02, 0.02, q, true, goal, rays});
      SCOPED_TRACE(std::string(to_string(kind)) + " k=" + std::to_string(k));
      expect_consistent(o, kind, q.yaw);
      if (::testing::Test::HasFailure()) return;
      avoided |= kind != ControllerKind::PotentialField && o.trace.a > 0.1;
      reached = o.trace.goal_reached;
      q = integrate_pose(q, body_velocity(o.wheels, robot.axle_length), 0.02);
    }
    EXPECT_TRUE(reached) << to_string(kind);
    if (kind != ControllerKind::PotentialField) {
      EXPECT_TRUE(avoided) << to_string(kind);
    }
    // At the goal the layers are still listed, with nothing claimed.
    const ControlOutput at_goal = ctl.step({60.0, 0.02, q, true, goal, {}});
    ASSERT_TRUE(at_goal.trace.goal_reached);
    expect_consistent(at_goal, kind, q.yaw);
  }
}

TEST(Controller, TraceOfALostPoseListsTheLayersWithZeros) {
  Controller c({}, {});
  const ControlOutput out = c.step({0.0, 0.02, {0.0, 0.0, 0.0}, false, {3.0, 0.0}, {}});
  ASSERT_EQ(out.trace.layers().size(), 4u);
  EXPECT_EQ(out.trace.layers()[0].name, "ttc");
  EXPECT_EQ(out.trace.layers()[1].name, "escape");
  EXPECT_EQ(out.trace.layers()[2].name, "oa");
  EXPECT_EQ(out.trace.layers()[3].name, "dtg");
  for (const LayerTrace& l : out.trace.layers()) EXPECT_EQ(l.weight, 0.0);
  EXPECT_EQ(out.trace.b, 0.0);
}

// step runs at about 0.5 us: it must not allocate, nor must copying its result.
static_assert(std::is_trivially_copyable_v<ControlOutput>);

TEST(Controller, StepDoesNotAllocate) {
  // The last case: smc with the nearest-obstacle layer, which needs per-ray scratch.
  const std::array kinds{ControllerKind::Smc, ControllerKind::PaperLiteral, ControllerKind::PotentialField,
                         ControllerKind::Smc};
  for (std::size_t run = 0; run < kinds.size(); ++run) {
    const ControllerKind kind = kinds[run];
    ControllerParams p;
    p.kind = kind;
    p.nearest_obstacle = run == 3;
    p.nearest_fade = 0.1;
    p.escape.enabled = true;  // smc only
    p.route.enabled = true;   // smc only: its memory is allocated here, not per step
    Controller c(p, {});
    std::vector<RangeReading> rays(16);
    for (int i = 0; i < 16; ++i) rays[i] = {i * M_PI / 8, 0.2 + 0.03 * i, i % 3 != 0};
    ControlInput in{0.0, 0.02, {0.0, 0.0, 0.3}, true, {5.0, 1.0}, rays};
    const std::array<MovingDisc, 1> mover{{{{1.0, 0.3}, {-0.3, 0.0}, 0.1}}};  // due in about 2 s
    std::vector<ControlOutput> kept;
    kept.reserve(400);
    const long before = g_allocations.load();
    bool escaped = false, dodged = false;
    for (int k = 0; k < 400; ++k) {
      in.movers = k % 4 == 0 ? std::span<const MovingDisc>(mover) : std::span<const MovingDisc>();
      in.t = k * 0.4;  // 40 s between lost poses: the robot, held still, stalls and smc escapes
      in.pose.yaw = std::fmod(0.3 + 0.01 * k, 3.0);
      in.pose_valid = k % 100 != 50;                                  // a lost pose now and then
      in.goal = k % 100 == 99 ? in.pose.position() : Vec2{5.0, 1.0};  // and an arrival
      kept.push_back(c.step(in));
      for (const LayerTrace& l : kept.back().trace.layers()) {
        escaped |= l.name == "escape" && l.weight > 0.0;
        dodged |= l.name == "ttc" && l.weight > 0.0;
      }
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << to_string(kind) << (p.nearest_obstacle ? " + nearest" : "");
    const std::size_t layers = kind == ControllerKind::PotentialField ? 1u : kind == ControllerKind::Smc ? 4u : 2u;
    EXPECT_EQ(kept.back().trace.layers().size(), layers);
    EXPECT_EQ(escaped, kind == ControllerKind::Smc);
    EXPECT_EQ(dodged, kind == ControllerKind::Smc);
  }
}
