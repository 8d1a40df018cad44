#include "smbc/sim/diff_drive.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace smbc;

TEST(DiffDrive, WheelSpeedAndAccelerationLimits) {
  control::RobotConfig r;
  r.max_wheel_speed = 0.4;
  r.max_wheel_accel = 2.0;
  sim::DiffDrive d(r, {});
  std::mt19937_64 rng(1);
  // Asked for 1 m/s at once: 2 m/s^2 * 0.02 s = 0.04 m/s per step, then capped at 0.4 m/s.
  d.step({1.0, 1.0}, 0.02, rng);
  EXPECT_NEAR(d.wheels().right, 0.04, 1e-12);
  for (int i = 0; i < 50; ++i) d.step({1.0, -1.0}, 0.02, rng);
  EXPECT_NEAR(d.wheels().right, 0.4, 1e-12);
  EXPECT_NEAR(d.wheels().left, -0.4, 1e-12);
}

TEST(DiffDrive, NoiseFreeIsExactKinematics) {
  control::RobotConfig r;
  r.max_wheel_accel = 1e6;
  sim::DiffDrive d(r, {0, 0, 0});
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) d.step({0.3, 0.3}, 0.01, rng);
  EXPECT_NEAR(d.pose().x, 0.3, 1e-12);  // 0.3 m/s for 1 s
  EXPECT_NEAR(d.pose().y, 0.0, 1e-12);
}

TEST(DiffDrive, SlipNoiseDisturbsTheRun) {
  control::RobotConfig r;
  r.max_wheel_accel = 1e6;
  sim::DiffDrive d(r, {0, 0, 0}, {0.1, 0.0});
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) d.step({0.3, 0.3}, 0.01, rng);
  EXPECT_GT(std::abs(d.pose().y) + std::abs(d.pose().x - 0.3), 1e-4);
  EXPECT_NEAR(d.pose().x, 0.3, 0.05);
}
