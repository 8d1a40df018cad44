// Seeded benchmark suites of our own (issue 10), every episode a scenario with the paper's robot
// (radius 0.1 m, 16 rays of 0.8 m, v_max 0.3 m/s), so that results compare with the paper's figures.
//   random  a walled 6 x 6 m field of 15-30 discs and turned boxes between a start on the left and a
//           goal on the right;
//   rooms   a 6 x 4 m arena cut by two walls, each with a door of 0.5-0.8 m at a random height, and
//           up to two discs in every room;
//   moving  a 6 x 4 m arena crossed by 2-4 discs running back and forth across the straight line at
//           up to the robot's own speed;
//   swaps   2 to 16 robots (2 + 2 (k mod 8)) swapping places: on a circle, each to its antipode
//           (even k), or two facing rows swapping sides (odd k).
// Episode k draws from its own generator, seeded by (seed, k): one episode can be run again alone.
// Static episodes are drawn again until the start and the goal are joined (shortest_path_length).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "smbc/core/names.hpp"
#include "smbc/sim/scenario.hpp"

namespace smbc::sim {

enum class Suite { Random, Rooms, Moving, Swaps };
inline constexpr core::Names<Suite, 4> kSuiteNames(
    {{{Suite::Random, "random"}, {Suite::Rooms, "rooms"}, {Suite::Moving, "moving"}, {Suite::Swaps, "swaps"}}});

struct SuiteEpisode {
  Scenario scenario;
  double shortest_m = 0.0;  // m, the mean over robots of the shortest path from start to goal
};

// Episodes 0 .. count-1 of a suite; the scenario's name is "NAME-k".
std::vector<SuiteEpisode> make_suite(Suite suite, int count, std::uint64_t seed);

// The shortest path (m) from start to goal for a disc of `radius` among the world's static shapes at
// t = 0 (moving obstacles ignored): Dijkstra on an 8-connected grid of `cell` m over the arena, a
// cell free where the clearance exceeds radius. An over-estimate of the true shortest path by at
// most about 8 % (the grid's headings) and a cell diagonal (start and goal joined to their cells'
// centres), nullopt when the goal cannot be reached.
std::optional<double> shortest_path_length(const World& world, Vec2 start, Vec2 goal, double radius,
                                           double cell = 0.05);

}  // namespace smbc::sim
