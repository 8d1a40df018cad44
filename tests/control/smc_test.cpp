#include "smbc/control/smc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using smbc::control::smc_step;
using smbc::control::SmcChannel;

namespace {

// Runs the ideal plant sigma_dot = -b*u + d for `steps` and returns sigma at the end.
double run_plant(double b_plant, double b_ctrl, double D, double dt, double d, int steps, double sigma0) {
  double sigma = sigma0;
  SmcChannel ch;
  ch.sigma = sigma0;  // history as if the error had been there: no first-step kick
  for (int k = 0; k < steps; ++k) {
    const double u = smc_step(ch, sigma, b_ctrl, D, dt);
    ch = {u, sigma};
    sigma += dt * (-b_plant * u + d);
  }
  return sigma;
}

}  // namespace

// Eq. 6-7: with the right b, sigma decays like exp(-D t) even under a constant disturbance.
TEST(SmcStep, DecaysLikeExpMinusDtWithTheRightB) {
  for (double b : {1.0, 0.5, 5.0}) {
    for (double D : {1.0, 4.0, 8.0}) {
      const double dt = 0.001, T = 0.5, sigma0 = 0.3;
      const int steps = static_cast<int>(T / dt);
      // After the first step the disturbance is known, so from then on sigma_{k+1} = (1 - D dt) sigma_k.
      const double got = run_plant(b, b, D, dt, /*d=*/0.7, steps, sigma0);
      const double expected = sigma0 * std::exp(-D * T);
      EXPECT_NEAR(got, expected, 0.02 * sigma0 + 2.0 * dt * 0.7) << "b=" << b << " D=" << D;
    }
  }
}

TEST(SmcStep, WrongBDoesNotGiveTheRequestedRate) {
  // With b mis-stated by a factor of 5 (the print's b = 1 for the u2 loop, L = 0.2 m), the
  // decay is not exp(-D t): the disturbance estimate absorbs the error only slowly.
  const double dt = 0.02, D = 8.0, sigma0 = 0.3;
  const int n = 12;
  const double right = run_plant(5.0, 5.0, D, dt, 0.0, n, sigma0);
  const double wrong = run_plant(5.0, 1.0, D, dt, 0.0, n, sigma0);
  EXPECT_NEAR(right, sigma0 * std::pow(1.0 - D * dt, n), 1e-9);
  EXPECT_GT(std::abs(wrong - right), 0.05);
}

TEST(SmcStep, IsEquationSevenWhenBIsOne) {
  // u_k = u_{k-1} + (1/dt)((1 + dt D) sigma_k - sigma_{k-1}): 0.2 + (1/0.01)(1.02*0.5 - 0.4) = 11.2
  EXPECT_NEAR(smc_step({0.2, 0.4}, 0.5, 1.0, 2.0, 0.01), 11.2, 1e-12);
}

// The behaviours' step is smc_step exactly at a fixed period (bit for bit: the stack's results at
// a fixed period do not change), and its history is a time integral at any period: halving the
// period and doubling the steps over a constant sigma gives the same dt u.
TEST(BehaviourSmcStep, IsSmcStepAtAFixedPeriodAndAnIntegralOverTime) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> sig(-2.0, 2.0);
  smbc::control::BehaviourChannel b;
  SmcChannel c;
  for (int i = 0; i < 200; ++i) {
    const double sigma = sig(rng);
    const double ub = smbc::control::behaviour_smc_step(b, sigma, 0.5, 0.02);
    const double uc = smc_step(c, sigma, 1.0, 0.5, 0.02);
    ASSERT_EQ(ub, uc) << "step " << i;
    b = {ub, sigma, 0.02};
    c = {uc, sigma};
  }
  auto run = [](double dt, int steps) {
    smbc::control::BehaviourChannel ch;
    double u = 0.0;
    for (int i = 0; i < steps; ++i) {
      u = smbc::control::behaviour_smc_step(ch, 0.3, 0.5, dt);
      ch = {u, 0.3, dt};
    }
    return u * dt;  // = sigma + D * sigma * (total time)
  };
  EXPECT_NEAR(run(0.02, 50), 0.3 + 0.5 * 0.3 * 1.0, 1e-12);
  EXPECT_NEAR(run(0.01, 100), 0.3 + 0.5 * 0.3 * 1.0, 1e-12);
}

