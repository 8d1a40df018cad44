// The figure of a run, in the style of the paper's Figs. 4-9: arena, obstacles (red), the
// moving obstacles' tracks, each robot's path coloured by the OA weight A (green: DTG drives,
// magenta: OA drives), S and T marked.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "smbc/sim/scenario.hpp"

namespace smbc::sim {

struct PathSample {
  control::Vec2 position;
  double a = 0.0;  // weight of OA at that tick
};

cv::Mat plot_trajectories(const Scenario& scenario, const std::vector<std::vector<PathSample>>& paths,
                          double end_time, const std::string& caption, double pixels_per_metre = 160.0);

}  // namespace smbc::sim
