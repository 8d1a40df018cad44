#include "smbc/control/behaviour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "smbc/core/angle.hpp"

using namespace smbc::control;
namespace core = smbc::core;

namespace {
constexpr double kHalfPi = std::numbers::pi / 2.0;
}  // namespace

// Eq. 16 / 21 with u_phi = 0: theta = atan(-u_r/0) = atan(-+inf) = -+pi/2, and -pi/2, +pi/2 are
// one angle modulo pi; the function returns the representative +pi/2 of wrap_half's (-pi/2, pi/2].
TEST(Behaviour, ZeroUPhiGivesHalfPiForBothSignsOfUr) {
  EXPECT_EQ(heading_from_force_rates(1.0, 0.0, 0.3), kHalfPi);      // -1/+0 = -inf: -pi/2 = +pi/2 mod pi
  EXPECT_EQ(heading_from_force_rates(-1.0, 0.0, 0.3), kHalfPi);     // +1/+0 = +inf: +pi/2
  EXPECT_EQ(heading_from_force_rates(2.5, -0.0, 0.3), kHalfPi);     // -0.0 == 0.0: the same branch
  EXPECT_EQ(heading_from_force_rates(-1e-300, 0.0, 0.3), kHalfPi);  // tiny but not zero: not the fallback
}

TEST(Behaviour, ZeroUPhiIsTheLimitOfTinyUPhiModuloPi) {
  // atan(-u_r/u_phi) for u_phi -> +-0 tends to -+pi/2 (sign of -u_r/u_phi); modulo pi both limits
  // are +pi/2, the value at u_phi = 0. So Delta_phi = wrap_half(theta - theta') is continuous there.
  const double theta_prime = 0.4;
  for (double u_r : {1.0, -1.0, 1e-3, -7.0}) {
    const double at_zero = core::wrap_half(heading_from_force_rates(u_r, 0.0, 0.0) - theta_prime);
    for (double u_phi : {1e-300, -1e-300}) {
      const double near_zero = core::wrap_half(heading_from_force_rates(u_r, u_phi, 0.0) - theta_prime);
      EXPECT_NEAR(near_zero, at_zero, 1e-12) << "u_r=" << u_r << " u_phi=" << u_phi;
    }
    EXPECT_DOUBLE_EQ(at_zero, kHalfPi - theta_prime);  // pi/2 - 0.4 = 1.1708
  }
}

TEST(Behaviour, BothRatesZeroGiveTheFallback) {
  // No information: the caller's fallback (theta' itself, so that Delta_phi = 0), returned as is.
  EXPECT_EQ(heading_from_force_rates(0.0, 0.0, 0.7), 0.7);
  EXPECT_EQ(heading_from_force_rates(-0.0, 0.0, -1.2), -1.2);
  EXPECT_EQ(heading_from_force_rates(0.0, -0.0, 3.0), 3.0);
  EXPECT_EQ(core::wrap_half(heading_from_force_rates(0.0, 0.0, 0.7) - 0.7), 0.0);
  // Only both zero: u_r = 0 alone is atan(-0/u_phi) = atan(-+0) = 0, not the fallback.
  EXPECT_EQ(heading_from_force_rates(0.0, 2.0, 0.7), 0.0);
  EXPECT_EQ(heading_from_force_rates(0.0, -2.0, 0.7), 0.0);
}

TEST(Behaviour, NonZeroUPhiIsThePlainAtan) {
  // -u_r/u_phi = -1/1 = -1: atan(-1) = -pi/4; -(-3)/3 = 1: pi/4.
  EXPECT_DOUBLE_EQ(heading_from_force_rates(1.0, 1.0, 0.0), -std::numbers::pi / 4.0);
  EXPECT_DOUBLE_EQ(heading_from_force_rates(-3.0, 3.0, 0.0), std::numbers::pi / 4.0);
}
