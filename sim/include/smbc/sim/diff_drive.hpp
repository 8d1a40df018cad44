// The simulated differential-drive robot: commanded wheel speeds go through the robot's
// speed and acceleration limits and optional noise, then eq. 1 is integrated exactly.
#pragma once

#include <random>

#include "smbc/control/plant.hpp"
#include "smbc/control/types.hpp"

namespace smbc::sim {

struct DiffDriveNoise {
  double wheel_speed_std = 0.0;  // fraction of each wheel speed (multiplicative slip), 1-sigma
  double pose_std = 0.0;         // m, additive noise on the reported position (yaw gets pose_std / axle)
};

class DiffDrive {
 public:
  DiffDrive(const control::RobotConfig& robot, const control::Pose2& start, const DiffDriveNoise& noise = {})
      : robot_(robot), noise_(noise), pose_(start) {}

  // Applies the command for dt and returns the wheel speeds that were really applied.
  control::WheelSpeeds step(const control::WheelSpeeds& command, double dt, std::mt19937_64& rng);

  // Stands still at once (a collision): the wheels at zero, the pose kept.
  void stop() { wheels_ = {}; }

  const control::Pose2& pose() const { return pose_; }
  const control::WheelSpeeds& wheels() const { return wheels_; }
  control::BodyVelocity velocity() const { return control::body_velocity(wheels_, robot_.axle_length); }
  // What an odometry/localisation system would report: the pose with measurement noise.
  control::Pose2 measured_pose(std::mt19937_64& rng) const;

 private:
  control::RobotConfig robot_;
  DiffDriveNoise noise_;
  control::Pose2 pose_;
  control::WheelSpeeds wheels_;
};

}  // namespace smbc::sim
