// One controller step (perception force, OA, DTG, arbitration, velocity, motion controller)
// on 16 rays, for each of the three controllers.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "smbc/control/controller.hpp"

using namespace smbc::control;

static void BM_ControllerStep(benchmark::State& state) {
  ControllerParams p;
  p.kind = static_cast<ControllerKind>(state.range(0));
  Controller c(p, {});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> r(0.1, 1.0);
  std::vector<RangeReading> rays(16);
  for (int i = 0; i < 16; ++i) rays[i] = {i * M_PI / 8, r(rng), i % 3 != 0};
  ControlInput in{0.0, 0.02, {0.0, 0.0, 0.3}, true, {5.0, 1.0}, rays};
  for (auto _ : state) {
    in.t += 0.02;
    in.pose.yaw = std::fmod(in.pose.yaw + 0.01, 3.0);
    benchmark::DoNotOptimize(c.step(in));
  }
  state.SetLabel(std::string(to_string(p.kind)));
}
BENCHMARK(BM_ControllerStep)->Arg(0)->Arg(1)->Arg(2);
