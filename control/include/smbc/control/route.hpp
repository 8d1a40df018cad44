// Not in the paper (smc only): an obstacle memory and a route over it, which give drive-to-goal a
// waypoint instead of the goal. OA over DTG is a reactive pair: it forgets a wall once the wall is
// out of its rays' reach, and DTG turns the robot back into it (loops, local minima, long detours).
//   1. Memory: a square grid of `extent` around the midpoint of the robot and the goal, cells of
//      `cell`. Every hit of the scan marks its cell, and so does the segment between two
//      neighbouring hits closer than the gap the robot fits through (2 d_stop, the nearest-obstacle
//      filter's gap): a sparse ring's hits on one wall join into a wall. Hits on a mover (another
//      robot, a moving obstacle: Perception::movers, plus a cell) are not kept; the rest stays. When
//      the robot or the goal leaves the grid, it is centred again, and forgets.
//   2. Cost of a cell for the robot's centre: +infinity on a marked cell; `kBodyCost` within the
//      body radius of one (the body would touch it; finite, so that a robot already there, by noise
//      or a late hit, still has a way out); from 1 + `clearance_cost` at the body's edge down to 1
//      at `clearance` beyond it, so that the route keeps to the middle of a gap.
//   3. Route: shortest paths to the goal over those costs (core::GridSearch, from the goal cell,
//      in a window of `margin` around the robot and the goal); unknown cells are free. Searched
//      again when the memory has changed, at most every `replan_period`, and at once when the robot
//      has left the window.
//   4. Waypoint: from the robot's cell, down the distances cell by cell (of the neighbours on a
//      shortest path, the one nearest the line from the robot to the goal) for up to `lookahead` of
//      path, the furthest cell before the first one that the robot cannot see in a straight line
//      (a sample of the line in a cell of cost kBodyCost or more, above the robot's own): the
//      string pulled tight, so that DTG heads along the route, not along the grid's 45 degree
//      staircase. The goal itself when that reaches it, or when the robot's cell has no route.
// DTG, the time-to-collision layer and OA's dead-ahead side steer to the waypoint (Perception::aim);
// the escape's progress, the goal mask and eq. 24 still measure the goal.
#pragma once

#include <cstdint>
#include <vector>

#include "smbc/control/perception.hpp"
#include "smbc/core/grid_search.hpp"

namespace smbc::control {

struct RouteParams {
  bool enabled = false;
  double cell = 0.05;            // m, side of a memory cell
  double extent = 16.0;          // m, side of the square memory
  double margin = 2.0;           // m, the search window beyond the robot and the goal
  double lookahead = 1.5;        // m of route searched for the waypoint (step 4)
  double clearance = 0.15;       // m beyond the body over which cells cost more
  double clearance_cost = 4.0;   // extra cost at the body's edge (step 2)
  double replan_period = 0.2;    // s
};

class Route {
 public:
  static constexpr double kBodyCost = 50.0;

  // Allocates the memory (extent / cell squared cells, about 14 bytes each); stop_range: OA's d_stop.
  Route(const RouteParams& params, double body_radius, double stop_range);

  // Steps 1-4 for one tick: remembers the scan's hits seen from `pose` and returns the waypoint
  // (world frame). Allocates nothing.
  // A lost pose forgets nothing: the memory is in the world frame. A new run is a new Route.
  Vec2 update(const Perception& in);

  // The memory's marked state and route distance at a floor point, for tests and overlays.
  bool marked(Vec2 p) const;
  double route_distance(Vec2 p) const;  // m of weighted path to the goal; +inf off the route

 private:
  int index_of(Vec2 p) const;  // -1 outside the grid
  Vec2 centre_of(int index) const;
  void centre(Vec2 robot, Vec2 goal);
  void mark(Vec2 p);
  void mark_segment(Vec2 a, Vec2 b);
  void stamp(int col, int row);
  void plan(Vec2 robot, Vec2 goal);

  RouteParams params_;
  double body_radius_, stop_range_;
  int n_ = 0;  // cells a side
  Vec2 origin_ = Vec2::Zero();
  bool placed_ = false;
  std::vector<std::uint8_t> marked_;
  std::vector<float> cost_;
  struct Stamp {
    int dc, dr;  // cells from the mark
    float cost;  // step 2's cost there
  };
  std::vector<Stamp> stamp_;  // every offset within the body radius plus clearance of a mark
  core::GridSearch search_;
  core::CellWindow window_;
  int goal_cell_ = -1;
  bool planned_ = false, changed_ = false;
  double last_plan_ = 0.0;
};

}  // namespace smbc::control
