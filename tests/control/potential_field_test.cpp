#include "smbc/control/potential_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "smbc/control/controller.hpp"
#include "smbc/control/plant.hpp"

using namespace smbc::control;

namespace {

// The stall of the summed field. A wall segment x = 1, |y| <= 0.4, stands straight between the
// robot on the x axis and the goal (1.5, 0); k_att = 1, k_rep = 0.25. The sensor reports the wall's
// nearest point, (1, clamp(y)), as one reading. On the axis both forces lie along x:
//   F_atr = k_att d_g^2 = (1.5 - x)^2 toward +x (eq. 10), F_obs = k_rep / d_o^2 = 0.25 / (1 - x)^2
//   toward -x (eq. 9). They cancel at x* = 0.5: d_g = 1, d_o = 0.5, 1 * 1^2 = 0.25 / 0.5^2 = 1.
// Off the axis (|y| < 0.4) F_obs stays along -x while F_atr pulls back toward y = 0, and along x
// the repulsion grows toward the wall while the attraction shrinks: x* is a local minimum.
constexpr double kWallX = 1.0, kWallHalf = 0.4, kKRep = 0.25;
const Vec2 kGoal{1.5, 0.0};
const Vec2 kBalance{0.5, 0.0};

std::vector<RangeReading> sense_wall(const Pose2& q) {
  const Vec2 nearest{kWallX, std::clamp(q.y, -kWallHalf, kWallHalf)};
  const Vec2 d = nearest - q.position();
  return {{std::atan2(d.y(), d.x()) - q.yaw, d.norm(), true}};
}

ControllerParams params(ControllerKind kind) {
  ControllerParams p;
  p.kind = kind;
  p.k_rep = kKRep;
  p.dtg.k_att = 1.0;
  return p;
}

}  // namespace

TEST(PotentialField, BalancedForcesAskForNoChangeWhateverTheHeading) {
  // F_atr + F_obs = (1, 0) + (-1, 0) = 0: no direction, no change (potential_field.hpp).
  for (double heading : {0.0, 0.7, -2.0, std::numbers::pi})
    EXPECT_EQ(potential_field_dphi(heading, {1.0, 0.0}, {-1.0, 0.0}), 0.0);
  // Unbalanced: the heading of the sum. (1, 0) + (-1, 1) = (0, 1): pi/2 from heading 0.
  EXPECT_DOUBLE_EQ(potential_field_dphi(0.0, {1.0, 0.0}, {-1.0, 1.0}), std::numbers::pi / 2.0);
}

TEST(PotentialField, ObstacleBetweenRobotAndGoalBalancesAtXStar) {
  // At x* exactly: F_atr = 1 * |(1, 0)| * (1, 0) = (1, 0); F_obs = -0.25 / 0.5^2 * (1, 0) = (-1, 0).
  {
    const Pose2 q{kBalance.x(), kBalance.y(), 0.0};
    const std::vector<RangeReading> rays = sense_wall(q);
    const ControlOutput out =
        Controller(params(ControllerKind::PotentialField), {}).step({0.0, 0.02, q, true, kGoal, rays});
    ASSERT_EQ(out.trace.layers().size(), 1u);
    EXPECT_EQ(out.trace.layers()[0].dphi, 0.0);
    EXPECT_EQ(out.trace.phi_ref, 0.0);
    EXPECT_DOUBLE_EQ(out.trace.f_obs, 1.0);  // 0.25 / 0.5^2
    const Vec2 f_atr = attractive_force(q.position(), kGoal, 1.0);
    const ObstacleForce f_obs = obstacle_force(rays, q.yaw, kKRep);
    EXPECT_EQ((f_atr + f_obs.force).norm(), 0.0);
  }
  // Short of x*, x = 0.45: F_atr = 1.05^2 = 1.1025 > F_obs = 0.25 / 0.55^2 = 0.8264: drive on (0).
  // Past it, x = 0.55: F_atr = 0.95^2 = 0.9025 < F_obs = 0.25 / 0.45^2 = 1.2346: turn back (pi).
  const double dphi_short = potential_field_dphi(0.0, attractive_force({0.45, 0.0}, kGoal, 1.0),
                                                 obstacle_force(sense_wall({0.45, 0.0, 0.0}), 0.0, kKRep).force);
  const double dphi_past = potential_field_dphi(0.0, attractive_force({0.55, 0.0}, kGoal, 1.0),
                                                obstacle_force(sense_wall({0.55, 0.0, 0.0}), 0.0, kKRep).force);
  EXPECT_EQ(dphi_short, 0.0);
  EXPECT_DOUBLE_EQ(std::abs(dphi_past), std::numbers::pi);
}

TEST(PotentialField, StallsAtTheBalanceAndNeverReachesTheGoal) {
  // From (0, 0) heading at the goal, 30 s on the ideal unicycle (plant.hpp). Measured: the robot
  // drives to x* in about 2 s and then dithers within about 6 cm of it (it turns back past x*,
  // forward short of it), 1 m from the goal; its x never exceeds 0.56, 0.44 m short of the wall.
  const RobotConfig robot;
  Controller c(params(ControllerKind::PotentialField), robot);
  Pose2 q{0.0, 0.0, 0.0};
  double max_x = 0.0, worst_after_settling = 0.0;
  for (int k = 0; k < 1500; ++k) {
    const double t = k * 0.02;
    const std::vector<RangeReading> rays = sense_wall(q);
    const ControlOutput out = c.step({t, 0.02, q, true, kGoal, rays});
    ASSERT_FALSE(out.trace.goal_reached) << "t=" << t;
    ASSERT_TRUE(std::isfinite(out.wheels.right) && std::isfinite(out.wheels.left));
    q = integrate_pose(q, body_velocity(out.wheels, robot.axle_length), 0.02);
    max_x = std::max(max_x, q.x);
    if (t >= 3.0) worst_after_settling = std::max(worst_after_settling, (q.position() - kBalance).norm());
  }
  EXPECT_LT(worst_after_settling, 0.1);
  EXPECT_LT(max_x, 0.65);  // x* + 0.15: never near the wall (x = 1) nor the goal (x = 1.5)
  EXPECT_GT((q.position() - kGoal).norm(), 0.9);

  // The same loop without the wall reaches the goal (in about 5 s), so the wall is what stops it;
  // and the paper's controller, with the same sensor, gets around the wall (its end is 0.4 m off
  // the axis) without touching it (centre further than the body radius from it).
  for (ControllerKind kind : {ControllerKind::PotentialField, ControllerKind::Smc}) {
    const bool wall = kind == ControllerKind::Smc;
    Controller free(params(kind), robot);
    Pose2 p{0.0, 0.0, 0.0};
    bool reached = false;
    double clearance = 1e9;
    for (int k = 0; k < 1500 && !reached; ++k) {
      const std::vector<RangeReading> rays = wall ? sense_wall(p) : std::vector<RangeReading>{};
      if (wall) clearance = std::min(clearance, rays[0].range);
      const ControlOutput out = free.step({k * 0.02, 0.02, p, true, kGoal, rays});
      reached = out.trace.goal_reached;
      p = integrate_pose(p, body_velocity(out.wheels, robot.axle_length), 0.02);
    }
    EXPECT_TRUE(reached) << to_string(kind);
    if (wall) {
      EXPECT_GT(clearance, robot.body_radius);
    }
  }
}
