// The BARN benchmark (Perille et al., SSRR 2020; the ICRA BARN Challenge) as scenarios of ours.
//   1. A world is a MovingAI text map ("type octile", "height H", "width W", "map", then H rows of
//      W characters): '@' an obstacle, '.' (and the other passable MovingAI letters) free.
//   2. Every '@' is a cylinder of radius 0.075 m at its cell's centre on the 0.15 m lattice, an
//      exact disc, not a square: cell (i, j), i the column from the left and j the row counted from
//      the bottom, has its centre at (-4.425 + 0.15 i, 0.075 + 0.15 j).
//   3. The task: start (-2.25, 3.0) heading +y, goal (-2.25, 13.0), 100 s, success within 1 m of
//      the goal with no contact at all. The arena has no walls: the maps wall their own corridor,
//      and beyond the last row the world is open.
//   4. The challenge's score per world: success * t_opt / clip(t, 2 t_opt, 8 t_opt), where t_opt
//      is the reference path's length at 2 m/s.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "smbc/sim/scenario.hpp"

namespace smbc::sim {

struct MovingAiMap {
  int width = 0;
  int height = 0;
  std::vector<std::string> rows;  // as in the file: rows[0] is the top row (j = height - 1)
  bool blocked(int i, int j) const { return rows[static_cast<std::size_t>(height - 1 - j)][static_cast<std::size_t>(i)] == '@'; }
};

// Reads a MovingAI map; throws core::InputError naming the file, the line and what is wrong.
MovingAiMap read_moving_ai_map(const std::filesystem::path& file);

struct BarnTask {
  Vec2 start{-2.25, 3.0};          // m, heading +y
  Vec2 goal{-2.25, 13.0};          // m
  double duration = 100.0;         // s
  double success_radius = 1.0;     // m, around the goal
  double cell = 0.15;              // m, lattice pitch
  Vec2 origin{-4.425, 0.075};      // m, centre of cell (0, 0)
  double obstacle_radius = 0.075;  // m
};

// The world of a map: one circle per '@' (step 2), in an arena without walls around the map, the
// start and the goal.
World barn_world(const MovingAiMap& map, const BarnTask& task = {});

// `base` (robot, controller, sensor, dt) given the map's world, one robot at the task's start and
// goal, the task's duration and goal_tolerance = success_radius.
Scenario barn_scenario(const Scenario& base, const MovingAiMap& map, const std::string& name,
                       const BarnTask& task = {});

// Step 4; 0 unless success. time_s and optimal_time_s in s.
double barn_metric(bool success, double time_s, double optimal_time_s);

// The reference path lengths (m) by world number, from the dataset's paths/path_lengths.csv
// (world,n_points,path_length_m...,...). Throws core::InputError naming the file and line.
std::map<int, double> read_barn_path_lengths(const std::filesystem::path& file);

}  // namespace smbc::sim
