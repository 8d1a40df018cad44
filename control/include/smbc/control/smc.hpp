// The discrete sliding-mode step shared by every loop of the paper (eq. 6-7, 15, 20).
//
// Plant of a sliding variable: sigma_dot = -b*u + d, d an unknown, slowly varying disturbance.
//   1. Ask for sigma_dot = -D*sigma (eq. 6: gamma_dot = -D*sigma^2 for gamma = sigma^2/2).
//   2. Estimate d from the last step: dt*d = sigma_k - sigma_{k-1} + b*dt*u_{k-1}.
//   3. Solve for u_k: u_k = u_{k-1} + (1/(b*dt)) * ((1 + dt*D)*sigma_k - sigma_{k-1}).
// With b = 1 this is eq. 7 as printed (and eq. 15, 20 of the behaviours). The print omits b;
// the low-level controller needs b = 1/2 for u1 and b = 1/L for u2 (eq. 5), else its gain is
// wrong by those factors.
#pragma once

namespace smbc::control {

// History of one channel. `u` must be the value actually applied (after saturation), so
// that the disturbance estimate of step 2 does not wind up while an actuator saturates.
struct SmcChannel {
  double u = 0.0;
  double sigma = 0.0;
};

inline double smc_step(const SmcChannel& prev, double sigma, double b, double D, double dt) {
  return prev.u + ((1.0 + dt * D) * sigma - prev.sigma) / (b * dt);
}

}  // namespace smbc::control
