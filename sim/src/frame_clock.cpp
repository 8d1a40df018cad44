#include "smbc/sim/frame_clock.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smbc::sim {

namespace {

constexpr double kMargin = 1e-9;  // s: times this close are the same instant (ticks are tick * dt)

}  // namespace

double frame_time(std::uint64_t k, double fps) { return static_cast<double>(k) / fps; }

bool frame_due(const FrameClock& c, double tf, double tick_time) {
  return !(tf > tick_time + c.dt - kMargin || tf > c.duration + kMargin);
}

std::uint64_t frame_count(const FrameClock& c) {
  if (!(c.fps > 0.0 && std::isfinite(c.fps)))
    throw std::invalid_argument("frame_count: fps must be positive and finite");
  if (!std::isfinite(c.duration)) throw std::invalid_argument("frame_count: duration must be finite");
  if (c.duration < -kMargin) return 0;  // not even frame 0
  // The estimate from the product, then corrected by the frame times themselves, which decide.
  auto last = static_cast<std::uint64_t>(std::floor(std::max(0.0, c.duration) * c.fps));
  while (frame_time(last + 1, c.fps) <= c.duration + kMargin) ++last;
  while (last > 0 && frame_time(last, c.fps) > c.duration + kMargin) --last;
  return last + 1;
}

control::Pose2 carried_pose(const DiffDrive& plant, double ahead) {
  return control::integrate_pose(plant.pose(), plant.velocity(), ahead);
}

void carry_forward(const Simulation& sim, double ahead, std::vector<RobotState>& states) {
  if (states.size() != sim.robots().size())
    throw std::invalid_argument("carry_forward: " + std::to_string(states.size()) + " states for " +
                                std::to_string(sim.robots().size()) + " robots");
  for (std::size_t i = 0; i < states.size(); ++i) {
    const DiffDrive& plant = sim.robots()[i];
    states[i].velocity = plant.velocity();
    states[i].pose = control::integrate_pose(plant.pose(), states[i].velocity, ahead);
  }
}

}  // namespace smbc::sim
