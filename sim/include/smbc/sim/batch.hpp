// Many independent scenario runs on all cores: the benchmarks' runner (smbc bench).
//   1. Workers take the next scenario not yet started (one atomic counter), so that long and short
//      runs share the cores without a plan.
//   2. Each run is a Simulation of its own: runs share nothing but the read-only scenarios.
//   3. `stop`, when given, is asked between ticks: a run it cuts short has no result (a partial
//      run would score as a timeout it is not), and no further run starts.
//   4. An exception in a run ends the batch: the others stop at their next tick and the first
//      exception is rethrown once every worker has joined.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "smbc/sim/simulation.hpp"

namespace smbc::sim {

// One entry per scenario, in order; nullopt for a run that stop cut short or never started.
// jobs: worker threads, 0 for one per core. `after_each` (optional) is called after every finished
// run, with the number finished so far, one call at a time (for a progress line).
std::vector<std::optional<SimResult>> run_batch(const std::vector<Scenario>& scenarios, unsigned jobs = 0,
                                                const std::function<bool()>& stop = {},
                                                const std::function<void(std::size_t)>& after_each = {});

}  // namespace smbc::sim
