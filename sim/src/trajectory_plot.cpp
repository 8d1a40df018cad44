#include "smbc/sim/trajectory_plot.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace smbc::sim {

namespace {

struct Frame {
  double xmin, ymax, scale;
  int margin;
  cv::Point px(const control::Vec2& p) const {
    return {margin + static_cast<int>(std::lround((p.x() - xmin) * scale)),
            margin + static_cast<int>(std::lround((ymax - p.y()) * scale))};  // image v grows down
  }
  cv::Point2d pxd(const control::Vec2& p) const { return {margin + (p.x() - xmin) * scale, margin + (ymax - p.y()) * scale}; }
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

}  // namespace

cv::Mat plot_trajectories(const Scenario& sc, const std::vector<std::vector<PathSample>>& paths, double end_time,
                          const std::string& caption, double ppm) {
  const Arena& a = sc.world.arena;
  const Frame f{a.xmin, a.ymax, ppm, 30};
  const int w = 2 * f.margin + static_cast<int>(std::ceil((a.xmax - a.xmin) * ppm));
  const int h = 2 * f.margin + static_cast<int>(std::ceil((a.ymax - a.ymin) * ppm)) + 24;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));

  // 1 m grid, then the occupancy grids, obstacles and walls.
  for (double x = std::ceil(a.xmin); x <= a.xmax; x += 1.0)
    cv::line(img, f.px({x, a.ymin}), f.px({x, a.ymax}), cv::Scalar(235, 235, 235), 1);
  for (double y = std::ceil(a.ymin); y <= a.ymax; y += 1.0)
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
  if (a.walls) cv::rectangle(img, f.px({a.xmin, a.ymin}), f.px({a.xmax, a.ymax}), cv::Scalar(0, 0, 0), 2);

  // Paths coloured by A: green (DTG) to magenta (OA).
  for (std::size_t i = 0; i < paths.size() && i < sc.robots.size(); ++i) {
    const auto& path = paths[i];
    for (std::size_t k = 1; k < path.size(); ++k) {
      const double t = std::clamp(path[k].a, 0.0, 1.0);
      const cv::Scalar colour(40 + 180 * t, 160 * (1.0 - t) + 20, 40 + 180 * t);
      cv::line(img, f.pxd(path[k - 1].position), f.pxd(path[k].position), colour, 2, cv::LINE_AA);
    }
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
  cv::putText(img, caption, cv::Point(f.margin, h - 12), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return img;
}

}  // namespace smbc::sim
