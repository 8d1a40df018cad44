// The figure of a run, in the style of the paper's Figs. 4-9: arena, obstacles (red), the
// moving obstacles' tracks, each robot's path coloured by the OA weight A (green: DTG drives,
// magenta: OA drives), S and T marked. Around the arena, in a margin, so that the figure can go
// into a paper as it is: metre ticks and labels on x (bottom) and y (left), a scale bar (top
// right), a colour bar for A (right) and the caption (bottom).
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

// The colour (BGR) of a path where OA has the weight a, clamped to [0, 1]: green at 0 (DTG
// drives) to magenta at 1 (OA drives). The paths and the colour bar both take it from here.
cv::Scalar oa_weight_colour(double a);

// The tick step of an axis that spans span_m metres: the smallest 1, 2 or 5 times a power of
// ten with which no interval of that length holds more than max_ticks multiples of the step.
// Being the smallest, it leaves at least about max_ticks / 2.5 of them (4 of at most 10).
// max_ticks below 2 counts as 2; a span that is not positive and finite gets 1.
double nice_tick_step(double span_m, int max_ticks);

// Where plot_trajectories puts things, in pixels of its image. The margins round the arena are
// a bounded number of pixels whatever pixels_per_metre is, so the image is the arena at
// pixels_per_metre plus a constant, as before the axes.
struct PlotLayout {
  cv::Size canvas;
  cv::Rect arena;       // (x, y) is the pixel of (xmin, ymax); (x + width, y + height) that of (xmax, ymin)
  cv::Rect colour_bar;  // A = 1 in its top row, A = 0 in its bottom row
  double x_step = 1.0;  // m between ticks
  double y_step = 1.0;
};

PlotLayout plot_layout(const Arena& arena, double pixels_per_metre);

// The arena's part of the figure at most: larger arenas are drawn at fewer pixels per metre
// than asked, so that a figure never needs more memory than this, whatever the arena's size.
inline constexpr double kMaxArenaSidePixels = 8000.0;
inline constexpr double kMaxArenaPixels = 16e6;

// pixels_per_metre: as asked, or less (kMaxArenaSidePixels, kMaxArenaPixels).
cv::Mat plot_trajectories(const Scenario& scenario, const std::vector<std::vector<PathSample>>& paths,
                          double end_time, const std::string& caption, double pixels_per_metre = 160.0);

}  // namespace smbc::sim
