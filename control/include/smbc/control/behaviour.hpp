// The interface every behaviour layer implements (paper Fig. 2, section III).
// A behaviour turns perception into "a desired change of the current orientation" and says
// how strongly it claims the robot; the arbitration (arbitration.hpp) fuses the claims.
// Adding a layer is a new class implementing this interface plus one add_layer line in the
// Controller's constructor; the trace lists every layer by name (ControlTrace::layers()).
#pragma once

#include <cmath>
#include <numbers>
#include <string_view>

#include "smbc/control/perception.hpp"

namespace smbc::control {

struct BehaviourOutput {
  double dphi = 0.0;   // rad, desired change of heading
  double claim = 0.0;  // [0, 1], how much of the robot this layer asks for
};

// Eq. 16 / 21: from F_r_dot / F_phi_dot = -sin(theta)/cos(theta), theta = atan(-u_r/u_phi), an
// angle modulo pi. `fallback` when both rates are zero (no information: no change).
inline double heading_from_force_rates(double u_r, double u_phi, double fallback) {
  if (u_r == 0.0 && u_phi == 0.0) return fallback;
  if (u_phi == 0.0) return std::numbers::pi / 2.0;  // atan(+-inf): +-pi/2 are one angle mod pi
  return std::atan(-u_r / u_phi);
}

class Behaviour {
 public:
  virtual ~Behaviour() = default;
  // A short, stable name for logs ("oa", "dtg"). Must view static storage (a string literal):
  // traces keep the view and may outlive the layer.
  virtual std::string_view name() const = 0;
  virtual BehaviourOutput step(const Perception& in) = 0;
  virtual void reset() = 0;
};

}  // namespace smbc::control
