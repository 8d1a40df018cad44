#include "smbc/control/velocity_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace smbc::control;

TEST(VelocityProfile, Eq24Trapezoid) {
  VelocityProfileParams p;
  p.v_max = 0.3;
  p.accel = 0.5;
  EXPECT_NEAR(velocity_reference(p, 0.2, 10.0), 0.1, 1e-12);    // ramp a t = 0.5 * 0.2
  EXPECT_NEAR(velocity_reference(p, 5.0, 10.0), 0.3, 1e-12);    // cruise
  EXPECT_NEAR(velocity_reference(p, 5.0, 0.04), 0.2, 1e-12);    // brake sqrt(2 * 0.5 * 0.04)
  EXPECT_DOUBLE_EQ(velocity_reference(p, 5.0, 0.0), 0.0);
}

TEST(VelocityProfile, BrakingStopsAtTheGoalWithinTheAcceleration) {
  // Following v = sqrt(2 a d) the distance reaches zero and the deceleration never exceeds a.
  VelocityProfileParams p;
  double d = 1.0, v = p.v_max;
  const double dt = 1e-3;
  double worst = 0.0;
  for (int k = 0; k < 100000 && d > 1e-6; ++k) {
    const double nv = velocity_reference(p, 100.0, d);
    if (d > 0.01) worst = std::max(worst, (v - nv) / dt);  // the last millimetres are discretisation
    v = nv;
    d -= v * dt;
  }
  EXPECT_LT(d, 1e-3);
  EXPECT_LE(worst, p.accel * 1.05);
}

// The turn slowdown: 1 straight on, turn_min_scale from turn_full on, never increasing with the
// heading error, symmetric in its sign; off at turn_min_scale = 1.
TEST(VelocityProfile, TurnScaleSlowsHardTurns) {
  VelocityProfileParams p;
  EXPECT_DOUBLE_EQ(turn_scale(p, 2.0), 1.0);  // off by default
  p.turn_min_scale = 0.2;
  EXPECT_DOUBLE_EQ(turn_scale(p, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(turn_scale(p, p.turn_full), 0.2);
  EXPECT_DOUBLE_EQ(turn_scale(p, 3.0), 0.2);
  EXPECT_NEAR(turn_scale(p, p.turn_full / 2), 0.6, 1e-12);
  for (double e = 0.0; e < 3.1; e += 0.01) {
    EXPECT_GE(turn_scale(p, e), turn_scale(p, e + 0.01));
    EXPECT_DOUBLE_EQ(turn_scale(p, e), turn_scale(p, -e));
  }
}
