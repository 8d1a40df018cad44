// synth's frame clock: frame k at exactly k / fps; a frame that falls on a tick is drawn from that
// tick's state (the carried pose is the simulator's); any other frame lies between two ticks.
#include "smbc/sim/frame_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace smbc::sim;

namespace {

// One robot driving along +x from rest, nothing in its way.
Scenario straight() {
  Scenario s;
  s.world.arena = {0, 0, 6, 4, true};
  s.duration = 4;
  RobotSpec r;
  r.start = {0.5, 2.0, 0.0};
  r.goal = {5.5, 2.0};
  s.robots.push_back(r);
  return s;
}

struct Drawn {
  std::uint64_t frame;
  double tf, tick_time;
  smbc::control::Pose2 pose;     // carried forward
  smbc::control::Pose2 at_tick;  // the plant's at tick_time
  smbc::control::Pose2 at_next;  // the plant's one tick later
};

// Runs the scenario the way smbc synth does and records every frame drawn.
std::vector<Drawn> film(const Scenario& sc, double fps) {
  const FrameClock clock{fps, sc.dt, sc.duration};
  Simulation sim(sc);
  std::vector<RobotState> states(sc.robots.size());
  std::vector<Drawn> drawn;
  std::uint64_t frame = 0;
  std::size_t pending = 0;  // drawn frames still waiting for the next tick's pose
  auto due = [&] {
    while (true) {
      const double tf = frame_time(frame, fps);
      if (!frame_due(clock, tf, sim.time())) return;
      carry_forward(sim, tf - sim.time(), states);
      drawn.push_back({frame, tf, sim.time(), states[0].pose, sim.robots()[0].pose(), {}});
      ++frame;
    }
  };
  due();
  while (sim.step()) {
    for (; pending < drawn.size(); ++pending) drawn[pending].at_next = sim.robots()[0].pose();
    due();
  }
  drawn.resize(pending);  // frames after the last tick have no next pose to compare with
  return drawn;
}

}  // namespace

TEST(FrameClock, FrameKIsAtKOverFps) {
  for (std::uint64_t k : {0u, 1u, 7u, 29u, 30u, 12345u}) EXPECT_EQ(frame_time(k, 30.0), static_cast<double>(k) / 30.0);
  // A product, not a running sum: frame 3000 at 30 fps is at 100 s exactly, where 3000 additions
  // of 1/30 are not.
  EXPECT_EQ(frame_time(3000, 30.0), 100.0);
  double sum = 0.0;
  for (int i = 0; i < 3000; ++i) sum += 1.0 / 30.0;
  EXPECT_NE(sum, 100.0);
}

TEST(FrameClock, FrameCount) {
  // Frames 0, 1/fps, ... up to the duration, both ends included.
  EXPECT_EQ(frame_count({30.0, 0.02, 1.0}), 31u);  // 0 .. 30/30
  EXPECT_EQ(frame_count({30.0, 0.02, 0.2}), 7u);   // 0 .. 6/30 = 0.2 (to rounding)
  EXPECT_EQ(frame_count({10.0, 0.02, 1.0}), 11u);
  EXPECT_EQ(frame_count({7.0, 0.02, 1.5}), 11u);  // 10/7 = 1.43 <= 1.5 < 11/7
  EXPECT_EQ(frame_count({30.0, 0.02, 0.0}), 1u);  // frame 0 only
  EXPECT_THROW(frame_count({0.0, 0.02, 1.0}), std::invalid_argument);
}

TEST(FrameClock, DueBeforeTheNextTickAndWithinTheDuration) {
  const FrameClock c{30.0, 0.02, 1.0};
  EXPECT_TRUE(frame_due(c, 0.0, 0.0));
  EXPECT_TRUE(frame_due(c, 0.019, 0.0));
  EXPECT_FALSE(frame_due(c, 0.02, 0.0));  // on the next tick: waits for it
  EXPECT_TRUE(frame_due(c, 0.02, 0.02));  // and is drawn from it
  EXPECT_TRUE(frame_due(c, 1.0, 0.99));
  EXPECT_FALSE(frame_due(c, 1.0 + 1e-6, 1.0));  // after the duration
}

TEST(FrameClock, FilmedRunDrawsEveryFrameOnce) {
  const Scenario sc = straight();
  const std::vector<Drawn> d = film(sc, 30.0);
  // The run lasts the whole 4 s (5 m at 0.3 m/s is more): frames 0 .. 120, the last without a next tick.
  ASSERT_EQ(d.size() + 1, frame_count({30.0, sc.dt, sc.duration}));
  for (std::size_t k = 0; k < d.size(); ++k) {
    EXPECT_EQ(d[k].frame, k);
    EXPECT_EQ(d[k].tf, static_cast<double>(k) / 30.0);
    // Drawn from the last tick at or before it: 0 <= tf - t < dt.
    EXPECT_GE(d[k].tf - d[k].tick_time, -1e-9) << k;
    EXPECT_LT(d[k].tf - d[k].tick_time, sc.dt) << k;
  }
}

TEST(FrameClock, FrameOnATickIsTheSimulatorsPose) {
  // 25 fps: frame k at k / 25 = 0.04 k s, every other 20 ms tick.
  const std::vector<Drawn> d = film(straight(), 25.0);
  ASSERT_GT(d.size(), 50u);
  for (const Drawn& f : d) {
    EXPECT_NEAR(f.tick_time, f.tf, 1e-9) << "frame " << f.frame;
    EXPECT_NEAR(f.pose.x, f.at_tick.x, 1e-12) << "frame " << f.frame;
    EXPECT_NEAR(f.pose.y, f.at_tick.y, 1e-12) << "frame " << f.frame;
    EXPECT_NEAR(f.pose.yaw, f.at_tick.yaw, 1e-12) << "frame " << f.frame;
  }
}

TEST(FrameClock, FrameBetweenTicksIsBetweenTheirPoses) {
  // 30 fps against 50 Hz: frames fall on every third tick (1/30 = 1.667 ticks); the others are a
  // third or two thirds of a tick after one.
  const std::vector<Drawn> d = film(straight(), 30.0);
  int between = 0;
  for (const Drawn& f : d) {
    const double ahead = f.tf - f.tick_time;
    if (ahead < 1e-9) continue;  // on a tick: the test above
    ++between;
    // The robot drives along +x, speeding up or cruising: the carried x lies between the two ticks'.
    EXPECT_GE(f.pose.x, f.at_tick.x) << "frame " << f.frame;
    EXPECT_LE(f.pose.x, f.at_next.x + 1e-12) << "frame " << f.frame;
    if (f.tf > 0.1) {  // moving by then (at rest the first ticks carry nothing forward)
      EXPECT_GT(f.pose.x, f.at_tick.x) << "frame " << f.frame;
      EXPECT_LT(f.pose.x, f.at_next.x) << "frame " << f.frame;
    }
  }
  EXPECT_GT(between, 60);  // two frames in three
}

TEST(FrameClock, CarryForwardNeedsAStatePerRobot) {
  const Simulation sim(straight());
  std::vector<RobotState> none;
  EXPECT_THROW(carry_forward(sim, 0.01, none), std::invalid_argument);
  std::vector<RobotState> one(1);
  one[0].radius = 0.3;
  carry_forward(sim, 0.0, one);
  EXPECT_EQ(one[0].pose.x, 0.5);
  EXPECT_EQ(one[0].radius, 0.3);  // left as it was
}
