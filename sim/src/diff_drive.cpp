#include "smbc/sim/diff_drive.hpp"

#include "smbc/core/angle.hpp"

namespace smbc::sim {

control::WheelSpeeds DiffDrive::step(const control::WheelSpeeds& command, double dt, std::mt19937_64& rng) {
  wheels_ = control::limit_wheels(command, wheels_, robot_, dt);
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
