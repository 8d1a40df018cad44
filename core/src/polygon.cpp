#include "smbc/core/polygon.hpp"

namespace smbc::core {

double signed_area2(std::span<const Eigen::Vector2d> p) {
  double a2 = 0.0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Eigen::Vector2d& q = p[(i + 1) % n];
    a2 += p[i].x() * q.y() - q.x() * p[i].y();
  }
  return a2;
}

std::vector<Eigen::Vector2d> offset_polygon(std::span<const Eigen::Vector2d> polygon, double distance) {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(polygon.size());
  for (const Eigen::Vector2d& v : polygon)
    if (pts.empty() || v != pts.back()) pts.push_back(v);
  while (pts.size() > 1 && pts.back() == pts.front()) pts.pop_back();
  const std::size_t n = pts.size();
  if (n < 2) return pts;
  // Outward normal of an edge direction d: (d.y, -d.x) for a counter-clockwise polygon.
  const double side = signed_area2(pts) > 0.0 ? 1.0 : -1.0;
  auto direction = [&](std::size_t i) { return (pts[(i + 1) % n] - pts[i % n]).normalized(); };
  auto outward = [&](const Eigen::Vector2d& d) { return Eigen::Vector2d(side * d.y(), -side * d.x()); };
  std::vector<Eigen::Vector2d> out;
  out.reserve(n + 4);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d_in = direction(i + n - 1), d_out = direction(i);
    const Eigen::Vector2d n_in = outward(d_in), n_out = outward(d_out);
    const double cos_turn = d_in.dot(d_out);
    if (cos_turn >= -0.5) {
      out.push_back(pts[i] + distance * (n_in + n_out) / (1.0 + cos_turn));
    } else {
      out.push_back(pts[i] + distance * (n_in + d_in));
      out.push_back(pts[i] + distance * (n_out - d_out));
    }
  }
  return out;
}

}  // namespace smbc::core
