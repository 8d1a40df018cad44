// The simulator: one tick with a 16-ray sensor, and a whole 60 s scenario (reported as the
// ratio of simulated time to wall time: the target is at least 1000x real time).
#include <benchmark/benchmark.h>

#include <memory>

#include "smbc/sim/simulation.hpp"

using namespace smbc::sim;

namespace {
Scenario scenario(const char* name, double duration) {
  Scenario s = load_scenario(std::string(SMBC_SOURCE_DIR) + "/datasets/scenarios/" + name + ".yaml");
  s.duration = duration;
  return s;
}
}  // namespace

static void BM_SimulationTick16Rays(benchmark::State& state) {
  const Scenario s = scenario("doors", 1e9);
  auto sim = std::make_unique<Simulation>(s);
  for (auto _ : state) {
    if (!sim->step()) {  // arrived: start again, outside the timing
      state.PauseTiming();
      sim = std::make_unique<Simulation>(s);
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_SimulationTick16Rays);

static void BM_WholeScenario60s(benchmark::State& state) {
  // The door-opening scenario, capped at 60 s of simulated time; the rate counts the time the
  // run really simulated (it may arrive earlier).
  const Scenario s = scenario("doors", 60.0);
  double simulated = 0.0;
  for (auto _ : state) {
    Simulation sim(s);
    const SimResult r = sim.run();
    simulated += r.end_time;
    benchmark::DoNotOptimize(r);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WholeScenario60s)->Unit(benchmark::kMillisecond);
