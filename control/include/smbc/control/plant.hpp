// Kinematics of the differential-drive agent (paper section II.A).
//   1. Wheels to body velocity: v = (v_R + v_L)/2, omega = (v_R - v_L)/L (eq. 1).
//   2. Controls u1 = v_R + v_L, u2 = v_R - v_L, so r_dot = u1/2, phi_dot = u2/L (eq. 5).
//   3. Back to wheels (eq. 8, sign erratum corrected, see below).
//   4. Exact integration of a constant (v, omega) over one step (arc of a circle), its inverse
//      (the motion between two observed poses) and its Jacobians (for the vision tracker's EKF).
#pragma once

#include <Eigen/Core>

#include "smbc/control/types.hpp"

namespace smbc::control {

struct BodyVelocity {
  double v = 0.0;      // m/s
  double omega = 0.0;  // rad/s
};

// Eq. 1.
BodyVelocity body_velocity(const WheelSpeeds& w, double axle_length);

// Eq. 5: u1 = v_R + v_L, u2 = v_R - v_L.
struct WheelControls {
  double u1 = 0.0;  // m/s
  double u2 = 0.0;  // m/s
};
WheelControls controls_from_wheels(const WheelSpeeds& w);

// Eq. 8 prints v_L = (u2 - u1)/2, which inverts the sign of the left wheel; the inverse of
// the definitions of eq. 5 is v_R = (u1 + u2)/2, v_L = (u1 - u2)/2.
WheelSpeeds wheels_from_controls(const WheelControls& u);

// The wheel speeds a robot reaches from `now` over dt when commanded `command`: each wheel moves
// toward its command by at most max_wheel_accel * dt, and stays within max_wheel_speed.
WheelSpeeds limit_wheels(const WheelSpeeds& command, const WheelSpeeds& now, const RobotConfig& robot, double dt);

// Integrates eq. 1 over dt with (v, omega) constant: an arc, exact, no drift for straight runs.
Pose2 integrate_pose(const Pose2& q, const BodyVelocity& vel, double dt);

// The inverse of integrate_pose: the constant (v, omega) of the arc from a to b in dt > 0, as
// wheel speeds (eq. 1 inverted: v_R,L = v +- omega L / 2). The chord is projected on the arc's
// mid-heading, so a sideways pose error does not count as speed; exact for a true arc whose turn
// is under pi. For the motion of a robot seen in two frames.
WheelSpeeds wheel_speeds_between(const Pose2& a, const Pose2& b, double dt, const RobotConfig& robot);

// The Jacobians of integrate_pose(q, vel, dt), exact for every omega including 0.
struct ArcJacobians {
  Eigen::Matrix3d state;                 // d(x', y', yaw') / d(x, y, yaw)
  Eigen::Matrix<double, 3, 2> velocity;  // d(x', y', yaw') / d(v, omega)
};
ArcJacobians arc_jacobians(const Pose2& q, const BodyVelocity& vel, double dt);

}  // namespace smbc::control
