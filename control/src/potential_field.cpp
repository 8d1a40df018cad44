#include "smbc/control/potential_field.hpp"

#include <cmath>

#include "smbc/core/angle.hpp"

namespace smbc::control {

double potential_field_dphi(double heading, const Vec2& f_atr, const Vec2& f_obs) {
  const Vec2 f = f_atr + f_obs;
  if (f.squaredNorm() == 0.0) return 0.0;
  return core::wrap_angle(std::atan2(f.y(), f.x()) - heading);
}

BehaviourOutput PotentialField::step(const Perception& in) {
  const Vec2 f_atr = attractive_force(in.pose.position(), in.goal, k_att_);
  return {potential_field_dphi(in.pose.yaw, f_atr, in.obstacles.force), 1.0};
}

}  // namespace smbc::control
