// Low-level motion control (paper section II.A.1, eq. 2-8).
//
//   1. A reference point moves with (v_ref, phi_ref) (eq. 2); it starts at the robot and is
//      pulled back toward it whenever it runs further away than max_ref_error.
//   2. Its position error is projected on the robot's axes: e_r, e_phi (eq. 3).
//   3. Eq. 4 (the corrected errors) is lost from the print. Our reading: sigma_r = e_r, and the
//      lateral error bends the heading reference, phi_corr = phi_ref + atan2(e_phi, lookahead),
//      sigma_phi = wrap(phi_corr - phi).
//   4. One sliding-mode step per channel (eq. 7 with b = 1/2 for u1, b = 1/L for u2, eq. 5).
//   5. Wheel references from u1, u2 (eq. 8, sign erratum corrected), saturated to the robot's
//      wheel speed and acceleration limits, turning first, and the forward speed to v_cap; the
//      applied u feeds the next step.
#pragma once

#include <limits>
#include <optional>

#include "smbc/control/plant.hpp"
#include "smbc/control/smc.hpp"
#include "smbc/control/types.hpp"

namespace smbc::control {

struct MotionControllerParams {
  double d_r = 8.0;            // 1/s, convergence rate D of the distance error
  // 1/s, convergence rate D of the heading error. 8 asks for turns that a robot with 2 m/s^2 wheel
  // acceleration cannot reverse in time, and the heading loop rings; 4 does not (README table).
  double d_phi = 4.0;
  double lookahead = 0.2;      // m, l of the lateral correction (about a robot length)
  double max_ref_error = 0.1;  // m, how far the reference point may run ahead of the robot
  // m/s, the forward speed |u1| / 2 is saturated at (with the wheel limits, step 5), so that the
  // distance loop's catching up with a lagging reference point never drives the body faster;
  // +inf: none. The Controller sets it to v_max (velocity.cap).
  double v_cap = std::numeric_limits<double>::infinity();
};

class MotionController {
 public:
  MotionController(const MotionControllerParams& params, const RobotConfig& robot);

  // One control period. Returns wheel speed references within the robot's limits. applied: the
  // wheel speeds the robot really ran at since the last step, when measured; else the last
  // returned ones (eq. 7 continues from the applied u).
  WheelSpeeds step(const Pose2& pose, double v_ref, double phi_ref, double dt,
                   const std::optional<WheelSpeeds>& applied = std::nullopt);

  // Forget the reference point and the history (after a stop or a lost pose).
  void reset();

  Vec2 reference_point() const { return ref_; }

 private:
  MotionControllerParams params_;
  RobotConfig robot_;
  bool started_ = false;
  Vec2 ref_ = Vec2::Zero();
  SmcChannel u1_, u2_;
  WheelSpeeds last_;
};

// Saturates wheel controls to |v_R|, |v_L| <= max_speed, keeping u2 (turning) first, and the
// forward speed |u1| / 2 to v_cap, then limits the change from `last` to max_accel*dt per wheel.
// The acceleration limit is the same odd clamp per wheel, so it moves the body's speed only between
// last's and the saturated command's: with v_cap, the body never runs faster than v_cap.
WheelSpeeds saturate_wheels(const WheelControls& u, const WheelSpeeds& last, const RobotConfig& robot, double dt,
                            double v_cap = std::numeric_limits<double>::infinity());

}  // namespace smbc::control
