// Polygon offsets: every edge moves by the distance, in either winding; spikes get square caps.
#include "smbc/core/polygon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using smbc::core::offset_polygon;
using smbc::core::signed_area2;
using V = Eigen::Vector2d;

namespace {
double area(const std::vector<V>& p) { return 0.5 * std::abs(signed_area2(p)); }
}  // namespace

TEST(Polygon, SignedAreaIsPositiveCounterClockwise) {
  const std::vector<V> ccw{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  EXPECT_DOUBLE_EQ(signed_area2(ccw), 4.0);
  std::vector<V> cw(ccw.rbegin(), ccw.rend());
  EXPECT_DOUBLE_EQ(signed_area2(cw), -4.0);
}

TEST(Polygon, ARectangleGrowsOrShrinksByTheDistanceOnEverySideInEitherWinding) {
  const std::vector<V> ccw{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  const std::vector<V> cw(ccw.rbegin(), ccw.rend());
  for (const auto& p : {ccw, cw}) {
    for (const double d : {0.25, -0.25}) {
      const std::vector<V> o = offset_polygon(p, d);
      ASSERT_EQ(o.size(), 4u);
      EXPECT_NEAR(area(o), (2 + 2 * d) * (1 + 2 * d), 1e-12) << d;
      double lo_x = 1e9, hi_x = -1e9;
      for (const V& v : o) {
        lo_x = std::min(lo_x, v.x());
        hi_x = std::max(hi_x, v.x());
      }
      EXPECT_NEAR(lo_x, -d, 1e-12);
      EXPECT_NEAR(hi_x, 2 + d, 1e-12);
    }
  }
}

TEST(Polygon, EveryEdgeOfAConvexPolygonMovesByTheDistance) {
  // A regular hexagon offset by d: its inradius grows by d, so its area by the factor ((r + d) / r)^2.
  std::vector<V> hex;
  for (int i = 0; i < 6; ++i) hex.emplace_back(std::cos(i * M_PI / 3), std::sin(i * M_PI / 3));
  const double inradius = std::sqrt(3.0) / 2.0, d = 0.1;
  EXPECT_NEAR(area(offset_polygon(hex, d)) / area(hex), std::pow((inradius + d) / inradius, 2), 1e-12);
}

TEST(Polygon, RepeatsAreDroppedAndASpikeGetsASquareCap) {
  // A line traced out and back (zero area, as OpenCV traces a one-pixel line): each end gets two
  // cap vertices, d beyond the end and d to each side.
  const std::vector<V> line{{0, 0}, {3, 0}, {3, 0}};
  const std::vector<V> o = offset_polygon(line, 0.5);
  ASSERT_EQ(o.size(), 4u);
  EXPECT_NEAR(area(o), 4.0 * 1.0, 1e-12);  // (3 + 2 * 0.5) x (2 * 0.5)
  EXPECT_EQ(offset_polygon(std::vector<V>{{1, 1}, {1, 1}}, 0.5).size(), 1u);
}
