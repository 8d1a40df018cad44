#include "smbc/sim/geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace smbc::sim {
namespace {

constexpr double kPi = std::numbers::pi;

Vec2 unit(double a) { return {std::cos(a), std::sin(a)}; }

Polygon triangle() { return Polygon{{{0, 0}, {2, 0}, {0.5, 1.5}}}; }
// An L shape (counter-clockwise), non-convex: [0,2]x[0,1] union [0,1]x[0,2].
Polygon ell() { return Polygon{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}}; }
Polygon reversed(Polygon p) {
  std::reverse(p.points.begin(), p.points.end());
  return p;
}

// Winding number by summing the angles the edges subtend at p: independent of the
// crossing-number test used by the library.
bool inside_by_winding(const Polygon& poly, Vec2 p) {
  double total = 0.0;
  const auto& pts = poly.points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 a = pts[i] - p, b = pts[(i + 1) % pts.size()] - p;
    total += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return std::abs(total) > kPi;
}

// Brute-force distance to the boundary: the outline's edges sampled every step.
double sampled_boundary_distance(const std::vector<Vec2>& pts, Vec2 p, double step) {
  double best = 1e300;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 a = pts[i], b = pts[(i + 1) % pts.size()];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k <= n; ++k) best = std::min(best, (p - (a + (b - a) * (static_cast<double>(k) / n))).norm());
  }
  return best;
}

TEST(Geometry, CircleRayHandCase) {
  const Shape c = Circle{{3, 1}, 0.5};
  // From (1, 1) along +x: the near side at x = 2.5.
  auto r = cast_ray(c, {1, 1}, {1, 0}, 5.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 1.5, 1e-12);
  EXPECT_FALSE(cast_ray(c, {1, 1}, {1, 0}, 1.49));
  EXPECT_FALSE(cast_ray(c, {1, 1}, {-1, 0}, 5.0));
  EXPECT_FALSE(cast_ray(c, {1, 1.6}, {1, 0}, 5.0));  // passes above
  EXPECT_EQ(*cast_ray(c, {3.2, 1.1}, {1, 0}, 5.0), 0.0);
}

TEST(Geometry, BoxRayHandCase) {
  // A 2 x 1 box at (2, 0) turned by 90 degrees: it spans x in [1.5, 2.5], y in [-1, 1].
  const Shape b = Box{{2, 0}, {2, 1}, kPi / 2};
  auto r = cast_ray(b, {0, 0.9}, {1, 0}, 5.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 1.5, 1e-12);
  EXPECT_FALSE(cast_ray(b, {0, 1.1}, {1, 0}, 5.0));
  r = cast_ray(b, {2, 3}, {0, -1}, 5.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 2.0, 1e-12);
}

// For a convex shape, a ray that arrives at a boundary point q from the side its outward
// normal n faces, starting at o = q + s u (u . n > 0), first meets the shape at q: distance s.
struct BoundarySample {
  Vec2 q, n;
};

BoundarySample sample_circle(const Circle& c, std::mt19937_64& rng) {
  const double a = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
  return {c.center + c.radius * unit(a), unit(a)};
}

BoundarySample sample_box(const Box& b, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.45, 0.45);  // away from the corners
  const int side = std::uniform_int_distribution<int>(0, 3)(rng);
  Vec2 local, n;
  const double hx = b.size.x() / 2, hy = b.size.y() / 2;
  switch (side) {
    case 0: local = {hx, 2 * hy * u(rng)}, n = {1, 0}; break;
    case 1: local = {-hx, 2 * hy * u(rng)}, n = {-1, 0}; break;
    case 2: local = {2 * hx * u(rng), hy}, n = {0, 1}; break;
    default: local = {2 * hx * u(rng), -hy}, n = {0, -1}; break;
  }
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  auto rot = [&](Vec2 v) { return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y()); };
  return {b.center + rot(local), rot(n)};
}

BoundarySample sample_convex_polygon(const Polygon& p, std::mt19937_64& rng) {
  // Counter-clockwise: the outward normal of edge a->b is (e.y, -e.x).
  const std::size_t i = std::uniform_int_distribution<std::size_t>(0, p.points.size() - 1)(rng);
  const Vec2 a = p.points[i], b = p.points[(i + 1) % p.points.size()];
  const double f = std::uniform_real_distribution<double>(0.05, 0.95)(rng);
  const Vec2 e = b - a;
  return {a + f * e, Vec2(e.y(), -e.x()).normalized()};
}

void check_convex_rays(const Shape& shape, BoundarySample (*sample)(const Shape&, std::mt19937_64&)) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> us(0.01, 3.0), ua(-kPi / 2 + 0.05, kPi / 2 - 0.05);
  for (int k = 0; k < 2000; ++k) {
    const BoundarySample b = sample(shape, rng);
    const double turn = ua(rng);
    const Vec2 u(std::cos(turn) * b.n.x() - std::sin(turn) * b.n.y(), std::sin(turn) * b.n.x() + std::cos(turn) * b.n.y());
    const double s = us(rng);
    const Vec2 o = b.q + s * u;
    const auto r = cast_ray(shape, o, -u, 10.0);
    ASSERT_TRUE(r) << k;
    EXPECT_NEAR(*r, s, 1e-9) << k;
    EXPECT_FALSE(cast_ray(shape, o, -u, s - 1e-6)) << k;  // max_range just short of it
    EXPECT_FALSE(cast_ray(shape, o, u, 10.0)) << k;        // looking away from a convex shape
  }
}

TEST(Geometry, CircleRaysMatchAnalyticDistance) {
  check_convex_rays(Circle{{0.3, -0.2}, 0.7},
                    [](const Shape& s, std::mt19937_64& rng) { return sample_circle(std::get<Circle>(s), rng); });
}

TEST(Geometry, RotatedBoxRaysMatchAnalyticDistance) {
  check_convex_rays(Box{{1.0, 2.0}, {1.2, 0.4}, 0.7},
                    [](const Shape& s, std::mt19937_64& rng) { return sample_box(std::get<Box>(s), rng); });
}

TEST(Geometry, ConvexPolygonRaysMatchAnalyticDistance) {
  check_convex_rays(triangle(), [](const Shape& s, std::mt19937_64& rng) {
    return sample_convex_polygon(std::get<Polygon>(s), rng);
  });
}

// The L shape, analytically.
bool inside_ell(Vec2 p) {
  const bool low = p.x() >= 0 && p.x() <= 2 && p.y() >= 0 && p.y() <= 1;
  const bool left = p.x() >= 0 && p.x() <= 1 && p.y() >= 0 && p.y() <= 2;
  return low || left;
}

// Non-convex polygon, both windings: against a fine march with the analytic inside test.
TEST(Geometry, NonConvexPolygonRaysMatchMarch) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uo(-1.0, 3.0), ua(-kPi, kPi);
  int hits = 0;
  for (const Shape& shape : {Shape{ell()}, Shape{reversed(ell())}}) {
    for (int k = 0; k < 500; ++k) {
      const Vec2 o(uo(rng), uo(rng));
      const Vec2 u = unit(ua(rng));
      const auto r = cast_ray(shape, o, u, 6.0);
      const double h = 1e-4;
      double marched = -1.0;
      for (double t = 0.0; t <= 6.0; t += h)
        if (inside_ell(o + t * u)) {
          marched = t;
          break;
        }
      if (marched < 0.0) {
        EXPECT_FALSE(r) << k;
      } else {
        ASSERT_TRUE(r) << k;
        EXPECT_NEAR(*r, marched, h + 1e-9) << k;
        ++hits;
      }
    }
  }
  EXPECT_GT(hits, 150);
}

TEST(Geometry, RaysFromInsideReadZero) {
  const Shape shapes[] = {Circle{{0, 0}, 1}, Box{{0, 0}, {1, 2}, 0.3}, ell(), reversed(ell())};
  const Vec2 inside[] = {{0.2, -0.3}, {0.1, 0.7}, {0.5, 1.5}, {1.5, 0.5}};
  for (int i = 0; i < 4; ++i)
    for (double a = -3.0; a < 3.2; a += 0.5) {
      const auto r = cast_ray(shapes[i], inside[i], unit(a), 0.1);
      ASSERT_TRUE(r);
      EXPECT_EQ(*r, 0.0);
    }
}

TEST(Geometry, SignedDistanceMatchesSampling) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-2.0, 3.0);
  const double step = 1e-3;
  const Shape shapes[] = {Circle{{0.5, 0.5}, 0.8}, Box{{0.5, 0.8}, {1.5, 0.6}, -0.4}, ell(), reversed(ell()),
                          triangle()};
  for (const Shape& shape : shapes) {
    const auto pts = outline(shape, 4000);
    int in = 0;
    for (int k = 0; k < 400; ++k) {
      const Vec2 p(u(rng), u(rng));
      const double sd = signed_distance(shape, p);
      const double sampled = sampled_boundary_distance(pts, p, step);
      // Sampling overestimates by at most half a step along an edge; the circle's chords
      // (4000 of them) sit within r (1 - cos(pi / 4000)) < 3e-7 inside it.
      EXPECT_NEAR(std::abs(sd), sampled, step / 2 + 1e-6) << k;
      const bool expect_inside = std::holds_alternative<Polygon>(shape)
                                     ? inside_by_winding(std::get<Polygon>(shape), p)
                                     : std::holds_alternative<Circle>(shape)
                                           ? (p - std::get<Circle>(shape).center).norm() < std::get<Circle>(shape).radius
                                           : inside_by_winding(Polygon{outline(shape)}, p);
      if (std::abs(sd) > 1e-9) {
        EXPECT_EQ(sd < 0.0, expect_inside) << k;
        EXPECT_EQ(contains(shape, p), expect_inside) << k;
      }
      in += expect_inside;
    }
    EXPECT_GT(in, 10);
  }
}

TEST(Geometry, BoxSignedDistanceHandCases) {
  const Shape b = Box{{0, 0}, {2, 1}, 0.0};
  EXPECT_NEAR(signed_distance(b, {0, 0}), -0.5, 1e-12);
  EXPECT_NEAR(signed_distance(b, {0.8, 0}), -0.2, 1e-12);
  EXPECT_NEAR(signed_distance(b, {2, 0}), 1.0, 1e-12);
  EXPECT_NEAR(signed_distance(b, {4, 4.5}), 5.0, 1e-12);  // corner (1, 0.5): hypot(3, 4)
  EXPECT_NEAR(signed_distance(b, {1, 0.2}), 0.0, 1e-12);
  EXPECT_TRUE(contains(b, {1, 0.2}));  // closed
}

TEST(Geometry, TranslatedMovesEverything) {
  const Vec2 off(1.5, -0.7);
  const Shape shapes[] = {Circle{{0, 0}, 0.4}, Box{{0.1, 0.2}, {0.6, 0.3}, 1.1}, ell()};
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-2.0, 3.0), ua(-kPi, kPi);
  for (const Shape& s : shapes) {
    const Shape t = translated(s, off);
    for (int k = 0; k < 100; ++k) {
      const Vec2 p(u(rng), u(rng));
      const Vec2 d = unit(ua(rng));
      EXPECT_NEAR(signed_distance(t, p + off), signed_distance(s, p), 1e-12);
      EXPECT_EQ(contains(t, p + off), contains(s, p));
      const auto a = cast_ray(s, p, d, 5.0), b = cast_ray(t, p + off, d, 5.0);
      ASSERT_EQ(a.has_value(), b.has_value());
      if (a) {
        EXPECT_NEAR(*a, *b, 1e-12);
      }
    }
    const Aabb b0 = bounds(s), b1 = bounds(t);
    EXPECT_TRUE((b1.min - b0.min - off).norm() < 1e-12 && (b1.max - b0.max - off).norm() < 1e-12);
  }
}

TEST(Geometry, BoundsAreTight) {
  const Shape shapes[] = {Circle{{1, 2}, 0.5}, Box{{0.1, 0.2}, {0.6, 0.3}, 0.6}, ell()};
  for (const Shape& s : shapes) {
    const Aabb b = bounds(s);
    const auto pts = outline(s, 10000);
    Vec2 lo = pts.front(), hi = pts.front();
    for (const auto& p : pts) {
      EXPECT_TRUE((p.array() >= b.min.array() - 1e-12).all() && (p.array() <= b.max.array() + 1e-12).all());
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    EXPECT_NEAR((lo - b.min).norm(), 0.0, 1e-6);
    EXPECT_NEAR((hi - b.max).norm(), 0.0, 1e-6);
  }
  const Aabb c = bounds(Circle{{1, 2}, 0.5});
  EXPECT_EQ(c.min, Vec2(0.5, 1.5));
  EXPECT_EQ(c.max, Vec2(1.5, 2.5));
}

TEST(Geometry, OutlineVertices) {
  const auto circle = outline(Circle{{1, 2}, 0.5}, 12);
  ASSERT_EQ(circle.size(), 12u);
  for (const auto& p : circle) EXPECT_NEAR((p - Vec2(1, 2)).norm(), 0.5, 1e-12);
  // Box corners, counter-clockwise: positive signed area 2 * 1.
  const auto box = outline(Box{{0, 0}, {2, 1}, 0.4});
  ASSERT_EQ(box.size(), 4u);
  double area = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec2 a = box[i], b = box[(i + 1) % 4];
    area += 0.5 * (a.x() * b.y() - a.y() * b.x());
  }
  EXPECT_NEAR(area, 2.0, 1e-12);
  EXPECT_EQ(outline(ell()).size(), 6u);
}

TEST(Geometry, AabbHelpers) {
  const Aabb b{{0, 0}, {2, 1}};
  EXPECT_NEAR(distance(b, {5, 5}), 5.0, 1e-12);  // corner (2, 1): hypot(3, 4)
  EXPECT_EQ(distance(b, {1, 0.5}), 0.0);
  auto r = cast_ray(b, {-1, 0.5}, {1, 0}, 5.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 1.0, 1e-12);
  EXPECT_FALSE(cast_ray(b, {-1, 0.5}, {1, 0}, 0.5));
}

TEST(Geometry, ValidateNamesField) {
  auto message = [](const Shape& s) {
    try {
      validate(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_EQ(message(Circle{{0, 0}, 0.0}), "circle.radius: must be positive, got 0");
  EXPECT_EQ(message(Box{{0, 0}, {1, -1}, 0}), "box.size: must be positive, got [1, -1]");
  EXPECT_EQ(message(Polygon{{{0, 0}, {1, 0}}}), "points: must have at least 3 points, got 2");
  EXPECT_EQ(message(ell()), "no throw");
}

// Random star-shaped polygons (vertices sorted by angle about an inside point) are simple; the
// same with two neighbouring vertices of a convex one swapped is a bow-tie.
TEST(PolygonDefect, StarShapesAreSimpleAndSwappedNeighboursCross) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> radius(0.2, 2.0), jitter(-0.4, 0.4);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + trial % 20;
    std::vector<Vec2> star, convex;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * (i + 0.5 + jitter(rng)) / n;
      star.push_back(radius(rng) * unit(a));
      convex.push_back(unit(2 * kPi * i / n));
    }
    EXPECT_EQ(polygon_defect(star), std::nullopt) << "trial " << trial;
    std::reverse(star.begin(), star.end());
    EXPECT_EQ(polygon_defect(star), std::nullopt) << "trial " << trial << " reversed";
    if (n >= 4) {
      const int i = trial % n;
      std::swap(convex[i], convex[(i + 1) % n]);
      const auto defect = polygon_defect(convex);
      ASSERT_TRUE(defect.has_value()) << "trial " << trial;
      EXPECT_NE(defect->find("simple polygon"), std::string::npos) << *defect;
    }
  }
}

TEST(PolygonDefect, DegenerateOutlinesAreNamed) {
  auto defect = [](std::vector<Vec2> pts) { return polygon_defect(pts).value_or("simple"); };
  EXPECT_EQ(defect(ell().points), "simple");
  EXPECT_EQ(defect(reversed(ell()).points), "simple");
  EXPECT_NE(defect({{0, 0}, {1, 0}}).find("at least 3"), std::string::npos);
  EXPECT_NE(defect({{0, 0}, {1, 1}, {2, 2}}).find("enclose an area"), std::string::npos);
  EXPECT_NE(defect({{0, 0}, {1, 0}, {1, 0}, {0, 1}}).find("repeat a point"), std::string::npos);
  // Touching itself at a vertex: point 4 lies on edge 0.
  EXPECT_NE(defect({{0, 0}, {2, 0}, {2, 2}, {1, 2}, {1, 0}, {0, 1}}).find("simple polygon"), std::string::npos);
  // A spike folding back along its own edge.
  EXPECT_NE(defect({{0, 0}, {2, 0}, {1, 0}, {1, 1}}).find("simple polygon"), std::string::npos);
  std::vector<Vec2> many;
  for (std::size_t i = 0; i <= kMaxPolygonPoints; ++i) many.push_back(unit(2 * kPi * double(i) / 10001.0));
  EXPECT_NE(defect(many).find("at most"), std::string::npos);
  EXPECT_NE(defect({{0, 0}, {1, 0}, {0, std::nan("")}}).find("finite"), std::string::npos);
}

}  // namespace
}  // namespace smbc::sim
