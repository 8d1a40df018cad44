// The parallel batch runner: the same results as the runs one by one, in the scenarios' order,
// whatever the number of workers; a stop ends the batch with no partial result; an exception in
// one run reaches the caller.
#include "smbc/sim/batch.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

using namespace smbc::sim;

namespace {

// A robot that drives `length` m through free space (longer runs take longer, so workers overtake).
Scenario straight(double length) {
  Scenario s;
  s.world.arena = {0, 0, 6, 2, true};
  s.duration = 40;
  RobotSpec r;
  r.start = {0.5, 1.0, 0.0};
  r.goal = {0.5 + length, 1.0};
  s.robots.push_back(r);
  return s;
}

}  // namespace

TEST(Batch, SameResultsAsOneByOneInOrder) {
  std::vector<Scenario> runs;
  for (double len : {4.5, 0.5, 3.0, 1.0, 2.0}) runs.push_back(straight(len));
  for (unsigned jobs : {1u, 2u, 3u}) {
    std::size_t calls = 0;
    const auto results = run_batch(runs, jobs, {}, [&](std::size_t done) { EXPECT_EQ(done, ++calls); });
    ASSERT_EQ(results.size(), runs.size());
    EXPECT_EQ(calls, runs.size());
    for (std::size_t i = 0; i < runs.size(); ++i) {
      ASSERT_TRUE(results[i]) << i;
      const SimResult alone = Simulation(runs[i]).run();
      EXPECT_EQ(results[i]->robots[0].reached, alone.robots[0].reached);
      EXPECT_DOUBLE_EQ(results[i]->robots[0].time_s, alone.robots[0].time_s) << "jobs " << jobs << ", run " << i;
      EXPECT_DOUBLE_EQ(results[i]->robots[0].path_length_m, alone.robots[0].path_length_m);
    }
    EXPECT_LT(results[1]->robots[0].time_s, results[0]->robots[0].time_s);  // in the scenarios' order
  }
}

TEST(Batch, AStopLeavesNoPartialResult) {
  std::vector<Scenario> runs(4, straight(4.0));
  std::atomic<int> asks{0};
  // Stop after some ticks of the first runs: none of them finished, none may report a result.
  const auto results = run_batch(runs, 2, [&] { return ++asks > 50; });
  ASSERT_EQ(results.size(), 4u);
  for (const auto& r : results) EXPECT_FALSE(r);
}

TEST(Batch, AnExceptionInARunReachesTheCaller) {
  std::vector<Scenario> runs{straight(1.0), straight(1.0)};
  runs[1].sensor.max_range = -1.0;  // the sensor refuses it at the first tick
  EXPECT_THROW(run_batch(runs, 2), std::exception);
}
