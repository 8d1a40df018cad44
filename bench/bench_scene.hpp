// The scene both vision benchmarks film: a 5 x 5 m arena with a disc and two boxes, noisy frames,
// and the places a robot may stand (a 0.7 m lattice, none within 0.65 m of an obstacle's centre,
// so every tag is in view and none is hidden).
#pragma once

#include <stdexcept>
#include <vector>

#include "smbc/sim/scenario.hpp"

namespace smbc::bench {

inline sim::Scenario scene_scenario() {
  sim::Scenario s;
  s.world.arena = {0.0, 0.0, 5.0, 5.0, true};
  s.world.obstacles = {sim::Circle{{2.5, 2.5}, 0.3}, sim::Box{{1.2, 3.8}, {0.6, 0.2}, 0.4},
                       sim::Box{{3.9, 1.1}, {0.2, 0.7}, -0.3}};
  s.render.noise_std = 2.0;
  return s;
}

// The first `robots` places; throws std::invalid_argument when there are fewer.
inline std::vector<Eigen::Vector2d> robot_spots(int robots) {
  std::vector<Eigen::Vector2d> spots;
  for (int row = 0; row < 7; ++row)
    for (int col = 0; col < 7; ++col) {
      const Eigen::Vector2d p(0.5 + 0.7 * col, 0.5 + 0.7 * row);
      if ((p - Eigen::Vector2d(2.5, 2.5)).norm() > 0.65 && (p - Eigen::Vector2d(1.2, 3.8)).norm() > 0.65 &&
          (p - Eigen::Vector2d(3.9, 1.1)).norm() > 0.65)
        spots.push_back(p);
    }
  if (robots > static_cast<int>(spots.size())) throw std::invalid_argument("too many robots for the arena");
  spots.resize(static_cast<std::size_t>(robots));
  return spots;
}

}  // namespace smbc::bench
