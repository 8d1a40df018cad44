// Small value types shared by every module (REP-103: SI units, floor frame x/y, z up,
// yaw counter-clockwise from +x).
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace smbc::control {

using Vec2 = Eigen::Vector2d;

struct Pose2 {
  double x = 0.0;    // m
  double y = 0.0;    // m
  double yaw = 0.0;  // rad, counter-clockwise from +x

  Vec2 position() const { return {x, y}; }
};

// Linear speeds of the wheel contact points (m/s), right and left.
struct WheelSpeeds {
  double right = 0.0;  // m/s
  double left = 0.0;   // m/s
};

// The physical robot. The controller reads sizes and limits only from here, so that
// nothing assumes one platform (the paper's platform-independence requirement).
struct RobotConfig {
  double axle_length = 0.2;       // m, distance between the driven wheels (L of eq. 1)
  double wheel_radius = 0.03;     // m, to convert wheel speeds to rad/s for a motor driver
  double body_radius = 0.1;       // m, radius of a disc that contains the body
  double max_wheel_speed = 0.4;   // m/s, per wheel
  double max_wheel_accel = 2.0;   // m/s^2, per wheel
};

// One ray of a range sensor, in the robot frame: what the paper calls d_i and r_hat_i.
struct RangeReading {
  double bearing = 0.0;  // rad, counter-clockwise from the robot's heading
  double range = 0.0;    // m, valid only when hit
  bool hit = false;      // false: nothing within the sensor's range, or the reading dropped out
};

// A ray that hit something at a finite range: the only readings hit_point and the scan's users take.
inline bool valid_hit(const RangeReading& r) { return r.hit && std::isfinite(r.range); }

// The hit point of a ray, in the robot frame.
inline Vec2 hit_point(const RangeReading& r) { return r.range * Vec2(std::cos(r.bearing), std::sin(r.bearing)); }

}  // namespace smbc::control
