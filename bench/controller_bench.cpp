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

// One smc step with the time-to-collision layer claiming: range(0) rays (16 of 0.8 m, or 360 of 3 m as
// on BARN), range(1) movers all heading at the robot (0: the layer is inert, the baseline). The
// layer's cost is its 72 headings, each a straight-path test over the rays and a time to collision
// against every mover.
static void BM_ControllerStepMovers(benchmark::State& state) {
  const int n_rays = static_cast<int>(state.range(0));
  const int n_movers = static_cast<int>(state.range(1));
  Controller c({}, {});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> r(0.5, n_rays > 16 ? 3.0 : 0.8);
  std::vector<RangeReading> rays(n_rays);
  for (int i = 0; i < n_rays; ++i) rays[i] = {i * 2.0 * M_PI / n_rays, r(rng), i % 3 != 0};
  std::vector<MovingDisc> movers;
  for (int i = 0; i < n_movers; ++i) {
    const double a = 2.0 * M_PI * i / n_movers;
    const Vec2 at(1.2 * std::cos(a), 1.2 * std::sin(a));
    movers.push_back({at, -0.3 * at.normalized(), 0.1});
  }
  ControlInput in{0.0, 0.02, {0.0, 0.0, 0.3}, true, {5.0, 1.0}, rays, std::nullopt, movers};
  double claimed = 0.0;
  for (auto _ : state) {
    in.t += 0.02;
    in.pose.yaw = std::fmod(in.pose.yaw + 0.01, 3.0);
    const ControlOutput out = c.step(in);
    claimed += out.trace.layers()[0].claim;
    benchmark::DoNotOptimize(out);
  }
  state.counters["ttc_claim"] = claimed / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ControllerStepMovers)->Args({16, 0})->Args({16, 1})->Args({16, 4})->Args({16, 16})->Args({360, 0})->Args({360, 1});

// One smc step with and without the route (route.hpp): range(0) rays (16 of 0.8 m, or 360 of 3 m as
// on BARN), range(1) 0 = route off (the baseline), 1 = on. The robot drives on at 0.3 m/s through a
// fixed scan, its hits landing on new cells of the memory, and the goal moves by a cell every 10
// steps, so that the route is searched again every 0.2 s (its replan_period) however full the memory:
// the step's mean cost includes its share of the searches (a window of 9 x 5 m, 18k cells).
static void BM_ControllerStepRoute(benchmark::State& state) {
  const int n_rays = static_cast<int>(state.range(0));
  ControllerParams p;
  p.route.enabled = state.range(1) != 0;
  Controller c(p, {});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> r(0.3, n_rays > 16 ? 3.0 : 0.8);
  std::vector<RangeReading> rays(n_rays);
  for (int i = 0; i < n_rays; ++i) rays[i] = {i * 2.0 * M_PI / n_rays, r(rng), i % 3 != 0};
  ControlInput in{0.0, 0.02, {0.0, 0.0, 0.0}, true, {5.0, 1.0}, rays};
  long k = 0;
  for (auto _ : state) {
    in.t += 0.02;
    in.pose.x += 0.006;
    if (in.pose.x > 4.0) in.pose.x = 0.0;
    if (++k % 10 == 0) in.goal.y() = in.goal.y() == 1.0 ? 1.05 : 1.0;
    benchmark::DoNotOptimize(c.step(in));
  }
}
BENCHMARK(BM_ControllerStepRoute)->Args({16, 0})->Args({16, 1})->Args({360, 0})->Args({360, 1});
