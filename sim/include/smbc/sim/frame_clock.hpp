// The frame clock of `smbc synth`: frames at exactly k / fps, drawn from a simulation that ticks
// every dt (20 ms), when the two rates need not divide each other.
//   1. Frame k is at t_k = k / fps: a product, not a running sum of 1 / fps, so that frame 30000
//      is not late by the sum's rounding.
//   2. After each tick, at simulation time t (and once before the first), the frames due are
//      those with t_k < t + dt and t_k <= duration. "<" holds with a margin of 1e-9 s: a frame
//      that falls on the next tick waits for it and is drawn from that tick's exact state.
//   3. A due frame sees each plant carried forward from its pose at t by t_k - t (in [0, dt)), at
//      the body velocity of the wheel speeds it applied in the last period: the plant holds them
//      until the next tick's command (DiffDrive::velocity; exact for a constant velocity, eq. 1).
#pragma once

#include <cstdint>
#include <vector>

#include "smbc/sim/diff_drive.hpp"
#include "smbc/sim/renderer.hpp"
#include "smbc/sim/simulation.hpp"

namespace smbc::sim {

struct FrameClock {
  double fps = 30.0;       // frames per second, > 0
  double dt = 0.02;        // s, the simulation's tick (Scenario::dt)
  double duration = 60.0;  // s, no frame after this (Scenario::duration)
};

// s, the time of frame k: k / fps.
double frame_time(std::uint64_t k, double fps);

// Whether the frame at time tf (s) is drawn after the tick at tick_time (s), before the next tick
// (step 2).
bool frame_due(const FrameClock& c, double tf, double tick_time);

// Frames with t_k <= duration: what a run that lasts the whole duration draws (a run whose
// robots all stop earlier draws fewer). Throws std::invalid_argument when fps is not positive and
// finite or the duration is not finite.
std::uint64_t frame_count(const FrameClock& c);

// The plant's pose carried forward by `ahead` s from its last tick (step 3).
control::Pose2 carried_pose(const DiffDrive& plant, double ahead);

// Every robot of the simulation carried forward by `ahead` s from its last tick: states[i].pose
// and .velocity from robot i (radius and look are left as they are). Throws std::invalid_argument
// when states and the simulation's robots differ in number.
void carry_forward(const Simulation& sim, double ahead, std::vector<RobotState>& states);

}  // namespace smbc::sim
