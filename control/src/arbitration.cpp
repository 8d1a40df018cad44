#include "smbc/control/arbitration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "smbc/core/angle.hpp"

namespace smbc::control {

double avoidance_weight(double theta_ba, WeightShape shape) {
  constexpr double pi = std::numbers::pi;
  switch (shape) {
    case WeightShape::Linear:
      return std::clamp((theta_ba - pi / 2.0) / (pi / 2.0), 0.0, 1.0);
    case WeightShape::Cosine:
      break;
  }
  return std::max(0.0, -std::cos(theta_ba));
}

double velocity_force_angle(double heading, const Vec2& f_obs) {
  return std::abs(core::wrap_angle(std::atan2(f_obs.y(), f_obs.x()) - heading));
}

void arbitration_weights(std::span<const BehaviourOutput> outputs, std::span<double> weights) {
  double used = 0.0;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    weights[i] = std::clamp(outputs[i].claim, 0.0, 1.0) * (1.0 - used);
    used += weights[i];
  }
}

double arbitrate(double heading, std::span<const BehaviourOutput> outputs, std::span<const double> weights) {
  double phi_ref = heading;
  for (std::size_t i = 0; i < outputs.size(); ++i) phi_ref += weights[i] * weights[i] * outputs[i].dphi;
  return core::wrap_angle(phi_ref);
}

}  // namespace smbc::control
