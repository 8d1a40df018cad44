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

// The behaviours' channels (eq. 15, 20; b = 1 by eq. 13). Their u only sets a direction, the ratio
// of two channels stepped together, and the step telescopes to dt_k u_k = sigma_k + D sum_j dt_j
// sigma_j, but only while the period is fixed. A live camera's is not (`smbc run` on the door
// scenario's stream: frames 18-45 ms apart): unscaled, every change of period leaves a step of old
// history in u, and the direction drifts away from the geometry (DTG asked for 0 where half of a
// 1.2 rad heading error was due, and the robot circled a corner for 50 s). So the history is carried
// in the current period's units, u_{k-1} dt_{k-1} / dt_k. At a fixed period that factor is exactly 1
// and this is smc_step bit for bit.
struct BehaviourChannel {
  double u = 0.0;
  double sigma = 0.0;
  double dt = 0.0;  // s, the period u was computed for; 0 before the first step
};

inline double behaviour_smc_step(const BehaviourChannel& prev, double sigma, double D, double dt) {
  const double carried = prev.dt > 0.0 ? prev.u * (prev.dt / dt) : prev.u;
  return carried + ((1.0 + dt * D) * sigma - prev.sigma) / dt;
}

}  // namespace smbc::control
