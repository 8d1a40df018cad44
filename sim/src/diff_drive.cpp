#include "smbc/sim/diff_drive.hpp"

#include <algorithm>

#include "smbc/core/angle.hpp"

namespace smbc::sim {

control::WheelSpeeds DiffDrive::step(const control::WheelSpeeds& command, double dt, std::mt19937_64& rng) {
  const double dv = robot_.max_wheel_accel * dt;
  const double vmax = robot_.max_wheel_speed;
  auto limit = [&](double cmd, double now) { return std::clamp(std::clamp(cmd, now - dv, now + dv), -vmax, vmax); };
  wheels_ = {limit(command.right, wheels_.right), limit(command.left, wheels_.left)};
  control::WheelSpeeds actual = wheels_;
  if (noise_.wheel_speed_std > 0.0) {
    std::normal_distribution<double> n(1.0, noise_.wheel_speed_std);
    actual.right *= n(rng);
    actual.left *= n(rng);
  }
  pose_ = control::integrate_pose(pose_, control::body_velocity(actual, robot_.axle_length), dt);
  return actual;
}

control::Pose2 DiffDrive::measured_pose(std::mt19937_64& rng) const {
  if (noise_.pose_std <= 0.0) return pose_;
  std::normal_distribution<double> n(0.0, noise_.pose_std);
  return {pose_.x + n(rng), pose_.y + n(rng), core::wrap_angle(pose_.yaw + n(rng) / robot_.axle_length)};
}

}  // namespace smbc::sim
