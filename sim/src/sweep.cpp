#include "smbc/sim/sweep.hpp"

#include <stdexcept>

#include "smbc/core/angle.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/sim/simulation.hpp"

namespace smbc::sim {

namespace {

const std::vector<std::uint64_t>& seeds_in_use(const SweepParams& p) { return p.noise ? p.noise_seeds : p.seeds; }

}  // namespace

std::size_t sweep_size(const SweepParams& p) { return p.dy_m.size() * p.dyaw_deg.size() * seeds_in_use(p).size(); }

Scenario sweep_variant(const Scenario& base, const SweepParams& p, double dy_m, double dyaw_deg, std::uint64_t seed) {
  if (base.robots.empty()) throw std::invalid_argument("sweep: the scenario has no robot to perturb");
  Scenario sc = base;
  sc.seed = seed;
  sc.robots[0].start.y += dy_m;
  sc.robots[0].start.yaw = core::wrap_angle(sc.robots[0].start.yaw + core::deg_to_rad(dyaw_deg));
  if (p.noise) {
    sc.sensor.noise_std = p.sensor_noise_std;
    sc.sensor.dropout = p.sensor_dropout;
    for (auto& r : sc.robots) r.noise = {p.wheel_slip_std, p.pose_noise_std};
  }
  return sc;
}

SweepCounts sweep(const Scenario& base, const SweepParams& p,
                  const std::function<void(const SweepCounts&)>& after_each, const std::function<bool()>& stop) {
  SweepCounts counts;
  for (double dy : p.dy_m) {
    for (double dyaw : p.dyaw_deg) {
      for (std::uint64_t seed : seeds_in_use(p)) {
        if (stop && stop()) return counts;
        const Scenario sc = sweep_variant(base, p, dy, dyaw, seed);
        bool valid = true;
        try {
          validate_scenario(sc);
        } catch (const core::InputError&) {
          valid = false;
        }
        if (valid) {
          const SimResult r = Simulation(sc).run();
          counts.arrived_clean += r.all_reached() && !r.any_collision();
          counts.collided += r.any_collision();
          ++counts.runs;
        } else {
          ++counts.skipped;
        }
        if (after_each) after_each(counts);
      }
    }
  }
  return counts;
}

}  // namespace smbc::sim
