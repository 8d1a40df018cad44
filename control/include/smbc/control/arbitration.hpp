// Behaviour arbitration (paper section III.C, eq. 22-23).
//   1. theta_BA = angle between the robot's velocity and F_obs, in [0, pi].
//   2. A = 1 at theta_BA = pi (driving straight at the obstacle), 0 for theta_BA <= pi/2
//      (eq. 22). The print does not say how A goes between; the default is -cos(theta_BA),
//      a linear ramp is the alternative. B = 1 - A.
//   3. phi_ref = phi + A^2 dphi_OA + B^2 dphi_DTG (eq. 23).
// Generalised to a stack of layers in priority order: layer i gets the weight
// w_i = claim_i * (1 - sum of the weights above it). With OA (claim A) over DTG (claim 1)
// this is w = (A, 1 - A) = (A, B), eq. 22-23 exactly.
#pragma once

#include <span>

#include "smbc/control/behaviour.hpp"
#include "smbc/core/names.hpp"

namespace smbc::control {

enum class WeightShape { Cosine, Linear };
inline constexpr core::Names<WeightShape, 2> kWeightShapeNames({{{WeightShape::Cosine, "cosine"},
                                                                 {WeightShape::Linear, "linear"}}});

// Eq. 22: the weight of obstacle avoidance for theta_BA in [0, pi].
double avoidance_weight(double theta_ba, WeightShape shape);

// Step 1: theta_BA for a robot heading `heading` (rad) that drives forward.
double velocity_force_angle(double heading, const Vec2& f_obs);

// Weights of the stack, in order (eq. 22 generalised, see above).
void arbitration_weights(std::span<const BehaviourOutput> outputs, std::span<double> weights);

// Eq. 23 generalised: phi + sum_i w_i^2 dphi_i.
double arbitrate(double heading, std::span<const BehaviourOutput> outputs, std::span<const double> weights);

}  // namespace smbc::control
