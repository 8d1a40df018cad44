// The baseline the paper argues against: the summed potential field (Khatib, the paper's
// ref. 19). The robot heads along F_atr + F_obs (eq. 9 + eq. 10 with the same gains), with the
// same velocity profile and low-level controller as the paper's controller, so that the
// comparison isolates the behaviour layers and their arbitration.
#pragma once

#include "smbc/control/behaviour.hpp"

namespace smbc::control {

// Heading change toward F_atr + F_obs; zero when the sum vanishes (the stall of a balanced field).
double potential_field_dphi(double heading, const Vec2& f_atr, const Vec2& f_obs);

class PotentialField final : public Behaviour {
 public:
  explicit PotentialField(double k_att) : k_att_(k_att) {}
  std::string_view name() const override { return "potential-field"; }
  BehaviourOutput step(const Perception& in) override;
  void reset() override {}

 private:
  double k_att_;
};

}  // namespace smbc::control
