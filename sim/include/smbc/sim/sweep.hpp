// The robustness sweep of `smbc compare --perturb [--noise]`: how often a scenario's run still
// arrives without collision when its first robot starts a little off.
//   1. Every combination of a y offset, a yaw offset and a seed gives one variant of the scenario:
//      the first robot's start moved by dy along y and turned by dyaw (wrapped); the variant's
//      seed replaces the scenario's.
//   2. With noise, every robot gets plant noise and the sensor gets range noise and dropout, and
//      the noise seeds are used instead of the plain ones (noise needs more than one draw).
//   3. A variant that validate_scenario rejects (the body moved into an obstacle or out of the
//      arena) is skipped, not run: it says nothing about the controller.
//   4. Every other variant runs to its end; it counts as clean when every robot arrived and none
//      collided.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "smbc/sim/scenario.hpp"

namespace smbc::sim {

struct SweepParams {
  std::vector<double> dy_m{-0.15, 0.0, 0.15};      // m, added to the first robot's start y
  std::vector<double> dyaw_deg{-40.0, 0.0, 40.0};  // deg, added to the first robot's start yaw
  std::vector<std::uint64_t> seeds{1};             // seeds of the variants without noise
  bool noise = false;                              // add the noise below, and use noise_seeds
  std::vector<std::uint64_t> noise_seeds{1, 2};    // seeds of the variants with noise
  double sensor_noise_std = 0.01;                  // m, 1-sigma range noise (RangeSensorParams::noise_std)
  double sensor_dropout = 0.05;                    // probability that a ray returns nothing
  double wheel_slip_std = 0.05;                    // fraction of each wheel speed, 1-sigma (DiffDriveNoise)
  double pose_noise_std = 0.005;                   // m, 1-sigma noise on the reported position
};

struct SweepCounts {
  int arrived_clean = 0;  // runs in which every robot arrived and none collided
  int collided = 0;       // runs in which a robot touched something (the rest of the failures: timeouts)
  int runs = 0;           // variants run
  int skipped = 0;        // variants rejected by validate_scenario; runs + skipped = sweep_size
};

// Variants in a sweep, run or skipped: offsets in y x offsets in yaw x seeds in use.
std::size_t sweep_size(const SweepParams& p);

// One variant (step 1 and 2), not validated. Throws std::invalid_argument when base has no robot.
Scenario sweep_variant(const Scenario& base, const SweepParams& p, double dy_m, double dyaw_deg, std::uint64_t seed);

// Runs the sweep of `base`, variant by variant: y offset outermost, then yaw, then seed. `after_each`,
// when given, sees the counts so far after every variant, run or skipped (for a progress line).
// `stop`, when given, is asked before every variant: true ends the sweep there (an interrupt), so
// that runs + skipped < sweep_size. Throws std::invalid_argument when base has no robot.
SweepCounts sweep(const Scenario& base, const SweepParams& p = {},
                  const std::function<void(const SweepCounts&)>& after_each = {},
                  const std::function<bool()>& stop = {});

}  // namespace smbc::sim
