// Exact simulated range sensing; see range_sensor.hpp.
#include "smbc/sim/range_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::sim {

void validate(const RangeSensorParams& p) {
  try {
    core::validate(static_cast<const core::RayLayout&>(p));
  } catch (const core::InputError& e) {
    throw e.prefixed("sensor.");
  }
  auto bad = [](const char* key, const std::string& what) { throw core::InputError::quantity(key, what); };
  if (!std::isfinite(p.noise_std) || p.noise_std < 0.0)
    bad("sensor.noise_std", "must not be negative, got " + core::format_number(p.noise_std));
  if (!(p.dropout >= 0.0 && p.dropout <= 1.0))
    bad("sensor.dropout", "must be in [0, 1], got " + core::format_number(p.dropout));
}

std::vector<control::RangeReading> sense(const WorldSnapshot& world, const control::Pose2& pose,
                                         const RangeSensorParams& params, std::mt19937_64& rng) {
  validate(params);
  const auto bearings = core::ray_bearings(params);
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
