#include "smbc/control/arbitration.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

using namespace smbc::control;

TEST(Arbitration, Eq22Endpoints) {
  for (WeightShape s : {WeightShape::Cosine, WeightShape::Linear}) {
    EXPECT_DOUBLE_EQ(avoidance_weight(M_PI, s), 1.0);
    EXPECT_DOUBLE_EQ(avoidance_weight(M_PI / 2, s), 0.0);
    EXPECT_DOUBLE_EQ(avoidance_weight(0.3, s), 0.0);
  }
  EXPECT_NEAR(avoidance_weight(3 * M_PI / 4, WeightShape::Linear), 0.5, 1e-12);
  EXPECT_NEAR(avoidance_weight(3 * M_PI / 4, WeightShape::Cosine), std::sqrt(0.5), 1e-12);
}

TEST(Arbitration, Eq22IsMonotoneBetween) {
  for (WeightShape s : {WeightShape::Cosine, WeightShape::Linear}) {
    double last = -1.0;
    for (double t = M_PI / 2; t <= M_PI; t += 0.01) {
      const double a = avoidance_weight(t, s);
      EXPECT_GE(a, last);
      last = a;
    }
  }
}

TEST(Arbitration, DrivingAtTheObstacleIsThetaPi) {
  // Heading +x, obstacle ahead: F_obs points back (-x): theta_BA = pi.
  EXPECT_NEAR(velocity_force_angle(0.0, Vec2(-1, 0)), M_PI, 1e-12);
  EXPECT_NEAR(velocity_force_angle(0.0, Vec2(0, 1)), M_PI / 2, 1e-12);
}

TEST(Arbitration, TwoLayersGiveAAndOneMinusA) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0), d(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const double a = u(rng);
    const std::array<BehaviourOutput, 2> outs{{{d(rng), a}, {d(rng), 1.0}}};
    std::array<double, 2> w{};
    arbitration_weights(outs, w);
    EXPECT_NEAR(w[0], a, 1e-12);
    EXPECT_NEAR(w[1], 1.0 - a, 1e-12);  // B = 1 - A (eq. 22)
    // Eq. 23: phi_ref = phi + A^2 dphi_OA + B^2 dphi_DTG.
    const double phi = 0.2;
    EXPECT_NEAR(arbitrate(phi, outs, w), phi + a * a * outs[0].dphi + (1 - a) * (1 - a) * outs[1].dphi, 1e-12);
  }
}

TEST(Arbitration, AThirdLayerOnlyGetsWhatIsLeft) {
  const std::array<BehaviourOutput, 3> outs{{{0.1, 0.25}, {0.2, 0.5}, {0.3, 1.0}}};
  std::array<double, 3> w{};
  arbitration_weights(outs, w);
  EXPECT_NEAR(w[0], 0.25, 1e-12);
  EXPECT_NEAR(w[1], 0.375, 1e-12);  // 0.5 * (1 - 0.25)
  EXPECT_NEAR(w[2], 0.375, 1e-12);  // 1.0 * (1 - 0.625)
  EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-12);
}
