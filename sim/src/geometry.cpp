// Exact shape queries; the algorithms are described in geometry.hpp.
#include "smbc/sim/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "smbc/core/grid.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Rotation by -yaw: floor frame to the box's frame (about its centre).
Vec2 to_box_frame(const Box& b, const Vec2& v) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}

// Squared distance from p to the segment [a, b].
double segment_distance2(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const Vec2 w = p - a;
  const double ee = e.squaredNorm();
  const double s = ee > 0.0 ? std::clamp(w.dot(e) / ee, 0.0, 1.0) : 0.0;
  return (w - s * e).squaredNorm();
}

// Signed distance for a polygon: smallest edge distance, negative when the crossing-number
// test puts p inside.
double polygon_signed_distance(const Polygon& poly, const Vec2& p) {
  const auto& pts = poly.points;
  const std::size_t n = pts.size();
  double best2 = kInf;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = pts[j];
    const Vec2& b = pts[i];
    best2 = std::min(best2, segment_distance2(p, a, b));
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  const double d = std::sqrt(best2);
  return inside ? -d : d;
}

std::optional<double> polygon_cast(const Polygon& poly, const Vec2& o, const Vec2& u, double max_range) {
  const auto& pts = poly.points;
  const std::size_t n = pts.size();
  if (polygon_signed_distance(poly, o) <= 0.0) return 0.0;
  double best = kInf;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = pts[j];
    const Vec2 e = pts[i] - a;
    const Vec2 w = a - o;
    const double denom = cross(u, e);
    if (denom != 0.0) {
      // o + t u = a + s e  =>  t = (w x e) / (u x e), s = (w x u) / (u x e).
      const double t = cross(w, e) / denom;
      const double s = cross(w, u) / denom;
      if (s >= 0.0 && s <= 1.0 && t >= 0.0) best = std::min(best, t);
    } else if (cross(w, u) == 0.0) {
      // Collinear with the ray: the nearer end ahead of the origin.
      const double ta = w.dot(u);
      const double tb = (pts[i] - o).dot(u);
      if (ta >= 0.0) best = std::min(best, ta);
      if (tb >= 0.0) best = std::min(best, tb);
    }
  }
  if (best <= max_range) return best;
  return std::nullopt;
}

// Orientation of c against the line a -> b: > 0 to its left, 0 on it.
double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross(b - a, c - a); }

// p, collinear with [a, b], lies on it.
bool within(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}

// The closed segments [a, b] and [c, d] share a point (crossing, touching or overlapping).
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && within(c, d, a)) || (d2 == 0 && within(c, d, b)) || (d3 == 0 && within(a, b, c)) ||
         (d4 == 0 && within(a, b, d));
}

}  // namespace

std::optional<std::string> polygon_defect(const std::vector<Vec2>& pts) {
  const std::size_t n = pts.size();
  if (n < 3) return "must have at least 3 points, got " + std::to_string(n);
  if (n > kMaxPolygonPoints)
    return "must have at most " + std::to_string(kMaxPolygonPoints) + " points, got " + std::to_string(n);
  for (const auto& q : pts)
    if (!q.allFinite()) return std::string("must be finite");
  const auto other = std::find_if(pts.begin(), pts.end(), [&](const Vec2& p) { return p != pts[0]; });
  if (other == pts.end() ||
      std::all_of(pts.begin(), pts.end(), [&](const Vec2& p) { return orient(pts[0], *other, p) == 0; }))
    return std::string("must enclose an area (the points are on one line)");
  for (std::size_t i = 0; i < n; ++i)
    if (pts[i] == pts[(i + 1) % n])
      return "must not repeat a point (points " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + ")";
  // Edge i runs from point i to point i + 1. Adjacent edges may share only their common point;
  // any other two may share none: a bow-tie or a polygon that touches itself is not simple.
  auto edge = [&](std::size_t i) { return std::pair{pts[i], pts[(i + 1) % n]}; };
  for (std::size_t i = 0; i < n; ++i) {
    const auto [a, b] = edge(i);
    for (std::size_t j = i + 1; j < n; ++j) {
      const auto [c, d] = edge(j);
      auto on = [](const Vec2& p, const Vec2& q, const Vec2& x) { return orient(p, q, x) == 0 && within(p, q, x); };
      // Adjacent edges fold back when the far end of one lies on the other.
      const bool meet = j == i + 1               ? on(a, b, d) || on(c, d, a)
                        : (i == 0 && j == n - 1) ? on(a, b, c) || on(c, d, b)
                                                 : segments_meet(a, b, c, d);
      if (meet)
        return "must be a simple polygon: edge " + std::to_string(i) + " (points " + std::to_string(i) + " to " +
               std::to_string((i + 1) % n) + ") and edge " + std::to_string(j) + " (points " + std::to_string(j) +
               " to " + std::to_string((j + 1) % n) + ") cross or touch";
    }
  }
  return std::nullopt;
}

void validate(const Shape& shape) {
  std::visit(Overloaded{
                 [](const Circle& c) {
                   if (!c.center.allFinite()) throw core::InputError::quantity("circle.center", "must be finite");
                   if (!std::isfinite(c.radius) || c.radius <= 0.0)
                     throw core::InputError::quantity("circle.radius",
                                                      "must be positive, got " + core::format_number(c.radius));
                 },
                 [](const Box& b) {
                   if (!b.center.allFinite()) throw core::InputError::quantity("box.center", "must be finite");
                   if (!b.size.allFinite() || b.size.x() <= 0.0 || b.size.y() <= 0.0)
                     throw core::InputError::quantity("box.size", "must be positive, got [" +
                                                                      core::format_number(b.size.x()) + ", " +
                                                                      core::format_number(b.size.y()) + "]");
                   if (!std::isfinite(b.yaw)) throw core::InputError::quantity("box.yaw", "must be finite");
                 },
                 [](const Polygon& p) {
                   if (const auto defect = polygon_defect(p.points))
                     throw core::InputError::quantity("points", *defect);  // the file's key
                 },
             },
             shape);
}

std::optional<double> cast_ray(const Aabb& box, Vec2 origin, Vec2 unit_dir, double max_range) {
  const auto clip = core::clip_ray_to_box(box.min, box.max, origin, unit_dir, max_range);
  if (!clip) return std::nullopt;
  return clip->t_enter;
}

double distance(const Aabb& box, Vec2 p) {
  const double dx = std::max({box.min.x() - p.x(), 0.0, p.x() - box.max.x()});
  const double dy = std::max({box.min.y() - p.y(), 0.0, p.y() - box.max.y()});
  return std::hypot(dx, dy);
}

std::optional<double> cast_ray(const Shape& shape, Vec2 origin, Vec2 unit_dir, double max_range) {
  return std::visit(Overloaded{
                        [&](const Circle& c) -> std::optional<double> {
                          const Vec2 oc = origin - c.center;
                          const double c2 = oc.squaredNorm() - c.radius * c.radius;
                          if (c2 <= 0.0) return 0.0;
                          const double b = oc.dot(unit_dir);
                          if (b >= 0.0) return std::nullopt;  // outside and moving away
                          const double disc = b * b - c2;
                          if (disc < 0.0) return std::nullopt;
                          // Smaller root of t^2 + 2 b t + c2 = 0, in the cancellation-free form.
                          const double t = c2 / (-b + std::sqrt(disc));
                          if (t <= max_range) return t;
                          return std::nullopt;
                        },
                        [&](const Box& b) -> std::optional<double> {
                          const Vec2 half = 0.5 * b.size;
                          const auto clip = core::clip_ray_to_box(-half, half, to_box_frame(b, origin - b.center),
                                                                  to_box_frame(b, unit_dir), max_range);
                          if (!clip) return std::nullopt;
                          return clip->t_enter;
                        },
                        [&](const Polygon& p) { return polygon_cast(p, origin, unit_dir, max_range); },
                    },
                    shape);
}

double signed_distance(const Shape& shape, Vec2 p) {
  return std::visit(Overloaded{
                        [&](const Circle& c) { return (p - c.center).norm() - c.radius; },
                        [&](const Box& b) {
                          const Vec2 q = to_box_frame(b, p - b.center).cwiseAbs() - 0.5 * b.size;
                          const double outside = q.cwiseMax(0.0).norm();
                          const double inside = std::min(std::max(q.x(), q.y()), 0.0);
                          return outside + inside;
                        },
                        [&](const Polygon& poly) { return polygon_signed_distance(poly, p); },
                    },
                    shape);
}

bool contains(const Shape& shape, Vec2 p) {
  return std::visit(Overloaded{
                        [&](const Circle& c) { return (p - c.center).squaredNorm() <= c.radius * c.radius; },
                        [&](const Box& b) {
                          const Vec2 q = to_box_frame(b, p - b.center).cwiseAbs();
                          return q.x() <= 0.5 * b.size.x() && q.y() <= 0.5 * b.size.y();
                        },
                        [&](const Polygon& poly) { return polygon_signed_distance(poly, p) <= 0.0; },
                    },
                    shape);
}

Shape translated(const Shape& shape, Vec2 offset) {
  return std::visit(Overloaded{
                        [&](const Circle& c) -> Shape { return Circle{c.center + offset, c.radius}; },
                        [&](const Box& b) -> Shape { return Box{b.center + offset, b.size, b.yaw}; },
                        [&](const Polygon& poly) -> Shape {
                          Polygon out;
                          out.points.reserve(poly.points.size());
                          for (const auto& q : poly.points) out.points.push_back(q + offset);
                          return out;
                        },
                    },
                    shape);
}

Aabb bounds(const Shape& shape) {
  return std::visit(Overloaded{
                        [](const Circle& c) {
                          const Vec2 r(c.radius, c.radius);
                          return Aabb{c.center - r, c.center + r};
                        },
                        [](const Box& b) {
                          const double c = std::abs(std::cos(b.yaw)), s = std::abs(std::sin(b.yaw));
                          const Vec2 e(0.5 * (c * b.size.x() + s * b.size.y()), 0.5 * (s * b.size.x() + c * b.size.y()));
                          return Aabb{b.center - e, b.center + e};
                        },
                        [](const Polygon& poly) {
                          if (poly.points.empty()) return Aabb{};
                          Aabb box{poly.points.front(), poly.points.front()};
                          for (const auto& q : poly.points) {
                            box.min = box.min.cwiseMin(q);
                            box.max = box.max.cwiseMax(q);
                          }
                          return box;
                        },
                    },
                    shape);
}

std::vector<Vec2> outline(const Shape& shape, int circle_segments) {
  return std::visit(Overloaded{
                        [&](const Circle& c) {
                          const int n = std::max(circle_segments, 3);
                          std::vector<Vec2> pts;
                          pts.reserve(static_cast<std::size_t>(n));
                          for (int i = 0; i < n; ++i) {
                            const double a = 2.0 * std::numbers::pi * i / n;
                            pts.emplace_back(c.center + c.radius * Vec2(std::cos(a), std::sin(a)));
                          }
                          return pts;
                        },
                        [](const Box& b) {
                          const double c = std::cos(b.yaw), s = std::sin(b.yaw);
                          const double hx = 0.5 * b.size.x(), hy = 0.5 * b.size.y();
                          std::vector<Vec2> pts;
                          for (const auto& [lx, ly] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}})
                            pts.emplace_back(b.center + Vec2(c * lx - s * ly, s * lx + c * ly));
                          return pts;
                        },
                        [](const Polygon& poly) { return poly.points; },
                    },
                    shape);
}

}  // namespace smbc::sim
