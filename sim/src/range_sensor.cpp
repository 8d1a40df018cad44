// Exact simulated range sensing; see range_sensor.hpp.
#include "smbc/sim/range_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "smbc/control/angle.hpp"

namespace smbc::sim {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void validate(const RangeSensorParams& p) {
  if (p.bearings.empty()) {
    if (p.rays < 1) throw std::invalid_argument("sensor.rays: must be at least 1, got " + std::to_string(p.rays));
    if (!std::isfinite(p.fov) || p.fov <= 0.0)
      throw std::invalid_argument("sensor.fov: must be a positive number, got " + num(p.fov));
  }
  for (double b : p.bearings)
    if (!std::isfinite(b)) throw std::invalid_argument("sensor.bearings: must be finite, got " + num(b));
  if (!std::isfinite(p.max_range) || p.max_range <= 0.0)
    throw std::invalid_argument("sensor.max_range: must be positive, got " + num(p.max_range));
  if (!std::isfinite(p.noise_std) || p.noise_std < 0.0)
    throw std::invalid_argument("sensor.noise_std: must not be negative, got " + num(p.noise_std));
  if (!(p.dropout >= 0.0 && p.dropout <= 1.0))
    throw std::invalid_argument("sensor.dropout: must be in [0, 1], got " + num(p.dropout));
}

std::vector<double> sensor_bearings(const RangeSensorParams& p) {
  if (!p.bearings.empty()) return p.bearings;
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(std::max(p.rays, 0)));
  constexpr double two_pi = 2.0 * std::numbers::pi;
  if (p.fov >= two_pi) {
    for (int i = 0; i < p.rays; ++i) out.push_back(control::wrap_angle(two_pi * i / p.rays));
  } else if (p.rays == 1) {
    out.push_back(0.0);
  } else {
    for (int i = 0; i < p.rays; ++i) out.push_back(-0.5 * p.fov + p.fov * i / (p.rays - 1));
  }
  return out;
}

std::vector<control::RangeReading> sense(const WorldSnapshot& world, const control::Pose2& pose,
                                         const RangeSensorParams& params, std::mt19937_64& rng) {
  validate(params);
  const auto bearings = sensor_bearings(params);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, params.noise_std > 0.0 ? params.noise_std : 1.0);
  std::vector<control::RangeReading> out;
  out.reserve(bearings.size());
  const control::Vec2 origin = pose.position();
  for (double bearing : bearings) {
    control::RangeReading r;
    r.bearing = bearing;
    if (params.dropout > 0.0 && uniform(rng) < params.dropout) {
      out.push_back(r);
      continue;
    }
    if (const auto hit = world.cast_ray(origin, pose.yaw + bearing, params.max_range)) {
      double range = *hit;
      if (params.noise_std > 0.0) range += noise(rng);
      r.range = std::clamp(range, 0.0, params.max_range);
      r.hit = true;
    }
    out.push_back(r);
  }
  return out;
}

std::vector<control::RangeReading> sense(const World& world, double t, const control::Pose2& pose,
                                         const RangeSensorParams& params, std::span<const Circle> other_robots,
                                         std::mt19937_64& rng) {
  return sense(WorldSnapshot(world, t, other_robots), pose, params, rng);
}

}  // namespace smbc::sim
