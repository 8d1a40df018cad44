#include "smbc/control/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "smbc/control/plant.hpp"

using namespace smbc::control;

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
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller.v_max"), std::string::npos);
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
