#include "smbc/sim/trajectory_plot.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <tuple>
#include <utility>

#include "smbc/core/format.hpp"

namespace smbc::sim {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.5;    // tick labels: digits 12 px high, so that they stay legible when printed small
constexpr double kLabelScale = 0.55;  // axis labels
constexpr double kCaptionScale = 0.45;
constexpr int kTick = 5;      // px, ticks point out of the arena so that they cover nothing in it
constexpr int kLabelGap = 3;  // px between a tick and its label
constexpr int kTop = 34;      // px over the arena, for the scale bar and its length
constexpr int kEdge = 6;      // px of white round the outermost text
constexpr int kBarGap = 28;   // px from the arena to the colour bar: clear of the last x tick label
constexpr int kBarWidth = 14;
constexpr int kBarMinHeight = 110;     // px, room for its label along it when the arena is short
constexpr double kXLabelSpacing = 56;  // px at least between x ticks, so that labels such as "-0.15" do not touch
constexpr double kYLabelSpacing = 25;  // px between y ticks: the labels only need their height
constexpr int kMostTicks = 10;
const char* const kBarLabel = "OA weight A";
const cv::Scalar kInk(0, 0, 0);

struct Frame {
  double xmin, ymax, scale;
  int left, top;  // pixel of (xmin, ymax)
  cv::Point px(const control::Vec2& p) const {
    return {left + static_cast<int>(std::lround((p.x() - xmin) * scale)),
            top + static_cast<int>(std::lround((ymax - p.y()) * scale))};  // image v grows down
  }
  cv::Point2d pxd(const control::Vec2& p) const {
    return {left + (p.x() - xmin) * scale, top + (ymax - p.y()) * scale};
  }
};

void fill_shape(cv::Mat& img, const Frame& f, const Shape& s, const cv::Scalar& fill, const cv::Scalar& edge) {
  std::vector<cv::Point> pts;
  for (const auto& v : outline(s)) pts.push_back(f.px(v));
  if (fill[0] >= 0) cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, fill, cv::LINE_AA);
  cv::polylines(img, std::vector<std::vector<cv::Point>>{pts}, true, edge, 1, cv::LINE_AA);
}

void dashed(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(len / 6.0));
  for (int i = 0; i < n; i += 2) {
    const double t0 = double(i) / n, t1 = std::min(1.0, double(i + 1) / n);
    cv::line(img, a + (b - a) * t0, a + (b - a) * t1, colour, 1, cv::LINE_AA);
  }
}

// Width of the text and its height over (ascent) and under (descent) the baseline: lines are stacked with both.
struct TextSize {
  int width, ascent, descent;
  int height() const { return ascent + descent; }
};

TextSize text_size(const std::string& text, double scale) {
  int baseline = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, 1, &baseline);
  return {s.width, s.height, baseline};
}

// Text whose top-left corner (of its ascent) is at top_left.
void put_text(cv::Mat& img, const std::string& text, cv::Point top_left, double scale) {
  cv::putText(img, text, top_left + cv::Point(0, text_size(text, scale).ascent), kFont, scale, kInk, 1, cv::LINE_AA);
}

// OpenCV only writes text across: write it on a white strip, turn the strip to read upwards and
// darken the figure with it (the minimum keeps whatever is drawn under its white).
void put_text_upwards(cv::Mat& img, const std::string& text, cv::Point centre, double scale) {
  const TextSize s = text_size(text, scale);
  cv::Mat strip(s.height() + 2, s.width + 2, CV_8UC3, cv::Scalar::all(255));
  put_text(strip, text, {1, 1}, scale);
  cv::rotate(strip, strip, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect want(centre.x - strip.cols / 2, centre.y - strip.rows / 2, strip.cols, strip.rows);
  const cv::Rect got = want & cv::Rect(0, 0, img.cols, img.rows);
  if (got.empty()) return;
  cv::Mat dst = img(got);
  cv::min(dst, strip(got - want.tl()), dst);
}

// Multiples of step in [lo, hi]. Integers times the step, so that they print as 0.3 rather than
// as a sum of 0.1s; the tolerance keeps the ends when lo and hi are themselves multiples.
std::vector<double> ticks(double lo, double hi, double step) {
  std::vector<double> t;
  const auto k0 = static_cast<long long>(std::ceil(lo / step - 1e-9));
  const auto k1 = static_cast<long long>(std::floor(hi / step + 1e-9));
  for (auto k = k0; k <= k1; ++k) t.push_back(static_cast<double>(k) * step);
  return t;
}

int ticks_that_fit(double span_px, double spacing_px) {
  return std::clamp(static_cast<int>(span_px / spacing_px) + 1, 2, kMostTicks);
}

std::pair<double, double> tick_steps(const Arena& a, double ppm) {
  const double sx = a.xmax - a.xmin, sy = a.ymax - a.ymin;
  const double own_x = nice_tick_step(sx, ticks_that_fit(sx * ppm, kXLabelSpacing));
  const double own_y = nice_tick_step(sy, ticks_that_fit(sy * ppm, kYLabelSpacing));
  // One step on both axes, as the floor has one scale, unless it leaves the short axis with
  // fewer than 3 ticks; the larger of the two fits both, as fewer ticks never crowd.
  const double common = std::max(own_x, own_y);
  return {ticks(a.xmin, a.xmax, common).size() >= 3 ? common : own_x,
          ticks(a.ymin, a.ymax, common).size() >= 3 ? common : own_y};
}

std::string label(double v) { return core::format_number(v); }

// Rows under the arena (tops of the text): tick labels, then the x label.
int tick_labels_top(const cv::Rect& arena) { return arena.y + arena.height + kTick + kLabelGap; }
int x_label_top(const cv::Rect& arena) { return tick_labels_top(arena) + text_size("0", kTickScale).height() + 6; }

// The caption goes under the x label and under the colour bar's lowest label, whichever is lower.
int caption_top(const PlotLayout& l) {
  const int axis = x_label_top(l.arena) + text_size("x (m)", kLabelScale).height();
  const TextSize d = text_size("0", kTickScale);
  const int bar = l.colour_bar.y + l.colour_bar.height + d.ascent / 2 + d.descent;
  return std::max(axis, bar) + 8;
}

}  // namespace

cv::Scalar oa_weight_colour(double a) {
  const double t = std::clamp(a, 0.0, 1.0);
  return cv::Scalar(40 + 180 * t, 160 * (1.0 - t) + 20, 40 + 180 * t);
}

double nice_tick_step(double span_m, int max_ticks) {
  if (!(span_m > 0.0) || !std::isfinite(span_m)) return 1.0;
  max_ticks = std::max(max_ticks, 2);
  // An interval of length span holds at most floor(span / step) + 1 multiples of step. The
  // smallest admissible step is above span / max_ticks, so start at the power of ten under that.
  for (int e = static_cast<int>(std::floor(std::log10(span_m / max_ticks))) - 1;; ++e) {
    for (const int m : {1, 2, 5}) {
      // Dividing by a power of ten rather than multiplying by a negative one gives 0.05, not 0.05000000000000001.
      const double step = e >= 0 ? m * std::pow(10.0, e) : m / std::pow(10.0, -e);
      if (std::floor(span_m / step + 1e-9) + 1 <= max_ticks) return step;
    }
  }
}

PlotLayout plot_layout(const Arena& a, double ppm) {
  PlotLayout l;
  std::tie(l.x_step, l.y_step) = tick_steps(a, ppm);
  // Left: y label (turned), gap, widest tick label, gap, tick. The tick labels set its width
  // (digits, a point and a sign, so bounded); x labels are centred on their ticks.
  int widest = 0;
  for (const double y : ticks(a.ymin, a.ymax, l.y_step))
    widest = std::max(widest, text_size(label(y), kTickScale).width);
  const int left = kEdge + text_size("y (m)", kLabelScale).height() + 8 + widest + kLabelGap + kTick;
  const int w = static_cast<int>(std::lround((a.xmax - a.xmin) * ppm));
  const int h = static_cast<int>(std::lround((a.ymax - a.ymin) * ppm));
  l.arena = {left, kTop, w, h};
  l.colour_bar = {left + w + kBarGap, kTop, kBarWidth, std::max(kBarMinHeight, h)};
  // Right: colour bar, its ticks and labels, its label (turned).
  const int right = kBarGap + kBarWidth + kTick + kLabelGap + text_size("0.5", kTickScale).width + 8 +
                    text_size(kBarLabel, kLabelScale).height() + kEdge;
  l.canvas = {left + w + right, caption_top(l) + text_size("0", kCaptionScale).height() + kEdge};
  return l;
}

cv::Mat plot_trajectories(const Scenario& sc, const std::vector<std::vector<PathSample>>& paths, double end_time,
                          const std::string& caption, double pixels_per_metre) {
  const Arena& a = sc.world.arena;
  const double sx = a.xmax - a.xmin, sy = a.ymax - a.ymin;
  const double ppm = std::min({pixels_per_metre, kMaxArenaSidePixels / std::max(sx, sy),
                               std::sqrt(kMaxArenaPixels / (sx * sy))});
  const PlotLayout l = plot_layout(a, ppm);
  const Frame f{a.xmin, a.ymax, ppm, l.arena.x, l.arena.y};
  cv::Mat img(l.canvas, CV_8UC3, cv::Scalar(255, 255, 255));

  // 1 m grid, then the occupancy grids, obstacles and walls.
  // 1 m apart, or the ticks' step when that is wider (a large arena scaled down).
  const double gx = std::max(1.0, l.x_step), gy = std::max(1.0, l.y_step);
  for (double x = std::ceil(a.xmin / gx) * gx; x <= a.xmax; x += gx)
    cv::line(img, f.px({x, a.ymin}), f.px({x, a.ymax}), cv::Scalar(235, 235, 235), 1);
  for (double y = std::ceil(a.ymin / gy) * gy; y <= a.ymax; y += gy)
    cv::line(img, f.px({a.xmin, y}), f.px({a.xmax, y}), cv::Scalar(235, 235, 235), 1);
  for (const auto& g : sc.world.grids) {
    for (int r = 0; r < g.height; ++r)
      for (int c = 0; c < g.width; ++c)
        if (g.occupied(c, r)) {
          const control::Vec2 lo(g.origin_x + c * g.resolution, g.origin_y + r * g.resolution);
          cv::rectangle(img, f.px(lo), f.px(lo + control::Vec2(g.resolution, g.resolution)), cv::Scalar(60, 60, 200),
                        cv::FILLED);
        }
  }
  for (const auto& s : sc.world.obstacles) fill_shape(img, f, s, cv::Scalar(60, 60, 220), cv::Scalar(30, 30, 140));
  for (const auto& m : sc.world.moving) {
    const cv::Scalar track(150, 150, 150);
    for (std::size_t i = 0; i + 1 < m.path.size(); ++i) dashed(img, f.pxd(m.path[i]), f.pxd(m.path[i + 1]), track);
    if (m.mode == MovingObstacle::Mode::Loop) dashed(img, f.pxd(m.path.back()), f.pxd(m.path.front()), track);
    fill_shape(img, f, shape_at(m, 0.0), cv::Scalar(-1, 0, 0), cv::Scalar(80, 120, 230));
    fill_shape(img, f, shape_at(m, end_time), cv::Scalar(120, 160, 250), cv::Scalar(40, 80, 200));
  }
  // The axes the ticks hang from, grey so that an arena without walls does not look walled.
  const cv::Point bottom_left = f.px({a.xmin, a.ymin});
  cv::line(img, bottom_left, f.px({a.xmin, a.ymax}), cv::Scalar(110, 110, 110), 1);
  cv::line(img, bottom_left, f.px({a.xmax, a.ymin}), cv::Scalar(110, 110, 110), 1);
  if (a.walls) cv::rectangle(img, f.px({a.xmin, a.ymin}), f.px({a.xmax, a.ymax}), cv::Scalar(0, 0, 0), 2);

  // Paths coloured by A: green (DTG) to magenta (OA).
  for (std::size_t i = 0; i < paths.size() && i < sc.robots.size(); ++i) {
    const auto& path = paths[i];
    for (std::size_t k = 1; k < path.size(); ++k)
      cv::line(img, f.pxd(path[k - 1].position), f.pxd(path[k].position), oa_weight_colour(path[k].a), 2, cv::LINE_AA);
    const RobotSpec& r = sc.robots[i];
    const cv::Point s = f.px(r.start.position()), g = f.px(r.goal);
    cv::circle(img, s, static_cast<int>(r.config.body_radius * ppm), cv::Scalar(200, 120, 0), 1, cv::LINE_AA);
    cv::putText(img, "S", s + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(200, 120, 0), 1, cv::LINE_AA);
    cv::drawMarker(img, g, cv::Scalar(0, 0, 0), cv::MARKER_CROSS, 12, 2);
    cv::putText(img, "T", g + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    if (!path.empty()) {
      const cv::Point e = f.px(path.back().position);
      cv::circle(img, e, static_cast<int>(r.config.body_radius * ppm), cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
    }
  }

  // Ticks and labels, drawn after the paths so that a path leaving the arena cannot hide them.
  const int half_digit = text_size("0", kTickScale).ascent / 2;
  const int bottom = l.arena.y + l.arena.height;
  for (const double x : ticks(a.xmin, a.xmax, l.x_step)) {
    const int col = f.px({x, a.ymin}).x;
    cv::line(img, {col, bottom}, {col, bottom + kTick}, kInk, 1);
    const std::string t = label(x);
    put_text(img, t, {col - text_size(t, kTickScale).width / 2, tick_labels_top(l.arena)}, kTickScale);
  }
  for (const double y : ticks(a.ymin, a.ymax, l.y_step)) {
    const int row = f.px({a.xmin, y}).y;
    cv::line(img, {l.arena.x - kTick, row}, {l.arena.x, row}, kInk, 1);
    const std::string t = label(y);
    put_text(img, t, {l.arena.x - kTick - kLabelGap - text_size(t, kTickScale).width, row - half_digit}, kTickScale);
  }
  const int x_label_left = l.arena.x + (l.arena.width - text_size("x (m)", kLabelScale).width) / 2;
  put_text(img, "x (m)", {x_label_left, x_label_top(l.arena)}, kLabelScale);
  put_text_upwards(img, "y (m)", {kEdge + text_size("y (m)", kLabelScale).height() / 2, l.arena.y + l.arena.height / 2},
                   kLabelScale);

  // Scale bar of one x step in the top margin, right-aligned with the arena, its length written over it.
  {
    const std::string t = label(l.x_step) + " m";
    const TextSize ts = text_size(t, kTickScale);
    const int len = static_cast<int>(std::lround(l.x_step * ppm)), right = l.arena.x + l.arena.width;
    const int row = kTop - 10, top = row - 6 - ts.ascent;
    cv::line(img, {right - len, row}, {right, row}, kInk, 2);
    cv::line(img, {right - len, row - 3}, {right - len, row + 3}, kInk, 1);
    cv::line(img, {right, row - 3}, {right, row + 3}, kInk, 1);
    const int x = std::clamp(right - (len + ts.width) / 2, kEdge, std::max(kEdge, img.cols - kEdge - ts.width));
    put_text(img, t, {x, top}, kTickScale);
  }

  // Colour bar of A, A = 1 at the top, each row in the paths' colour for its A.
  {
    const cv::Rect& b = l.colour_bar;
    for (int r = 0; r < b.height; ++r) {
      const double t = b.height > 1 ? 1.0 - double(r) / (b.height - 1) : 1.0;
      cv::line(img, {b.x, b.y + r}, {b.x + b.width - 1, b.y + r}, oa_weight_colour(t), 1);
    }
    cv::rectangle(img, {b.x - 1, b.y - 1}, {b.x + b.width, b.y + b.height}, kInk, 1);  // round the bar, not on it
    for (const double t : {0.0, 0.5, 1.0}) {
      const int row = b.y + static_cast<int>(std::lround((1.0 - t) * (b.height - 1)));
      cv::line(img, {b.x + b.width, row}, {b.x + b.width + kTick, row}, kInk, 1);
      put_text(img, label(t), {b.x + b.width + kTick + kLabelGap, row - half_digit}, kTickScale);
    }
    const int col = b.x + b.width + kTick + kLabelGap + text_size("0.5", kTickScale).width + 8 +
                    text_size(kBarLabel, kLabelScale).height() / 2;
    put_text_upwards(img, kBarLabel, {col, b.y + b.height / 2}, kLabelScale);
  }

  put_text(img, caption, {l.arena.x, caption_top(l)}, kCaptionScale);
  return img;
}

}  // namespace smbc::sim
