// The virtual range sensor reads the grid with the one ray caster, bearings from the heading.
#include "smbc/vision/range_scan.hpp"

#include <gtest/gtest.h>

#include "smbc/core/ray_layout.hpp"

using namespace smbc;

TEST(RangeScan, ReadsTheGridFromTheRobotsHeading) {
  // A 1 m x 1 m grid of 1 cm cells, a wall filling column 80 (x in [0.80, 0.81)).
  core::OccupancyGrid g = core::make_grid(0.0, 0.0, 0.01, 100, 100);
  for (int r = 0; r < 100; ++r) g.set(80, r, true);
  core::RayLayout layout;
  layout.rays = 4;  // 0, 90, 180, -90 deg
  layout.max_range = 0.5;
  const auto bearings = core::ray_bearings(layout);
  std::vector<control::RangeReading> out;
  // At (0.5, 0.5) facing +x: the wall 0.30 m ahead; facing +y (yaw 90 deg) it is on the right, bearing -90 deg.
  vision::scan_grid(g, false, {0.5, 0.5, 0.0}, bearings, layout.max_range, out);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_TRUE(out[0].hit);
  EXPECT_NEAR(out[0].range, 0.30, 1e-9);
  EXPECT_FALSE(out[1].hit);
  EXPECT_FALSE(out[2].hit);
  vision::scan_grid(g, false, {0.5, 0.5, M_PI / 2}, bearings, layout.max_range, out);
  EXPECT_FALSE(out[0].hit);
  EXPECT_TRUE(out[3].hit);
  EXPECT_NEAR(out[3].bearing, -M_PI / 2, 1e-12);
  EXPECT_NEAR(out[3].range, 0.30, 1e-9);
  // Out of reach: 0.3 m > max_range 0.2.
  vision::scan_grid(g, false, {0.5, 0.5, 0.0}, bearings, 0.2, out);
  EXPECT_FALSE(out[0].hit);
}

TEST(RangeScan, WithWallsTheGridsEdgeIsAWallWhereItLies) {
  // An empty 1 m x 1 m grid: the walls are its edge, not its outermost cells (a cell short).
  const core::OccupancyGrid g = core::make_grid(0.0, 0.0, 0.01, 100, 100);
  core::RayLayout layout;
  layout.rays = 4;
  layout.max_range = 0.8;
  const auto bearings = core::ray_bearings(layout);
  std::vector<control::RangeReading> out;
  vision::scan_grid(g, true, {0.3, 0.45, 0.0}, bearings, layout.max_range, out);
  EXPECT_TRUE(out[0].hit);
  EXPECT_NEAR(out[0].range, 0.70, 1e-9);  // +x: the edge at x = 1
  EXPECT_NEAR(out[1].range, 0.55, 1e-9);  // +y
  EXPECT_NEAR(out[2].range, 0.30, 1e-9);  // -x
  EXPECT_NEAR(out[3].range, 0.45, 1e-9);  // -y
  // Beyond reach, nothing; without walls, nothing either.
  vision::scan_grid(g, true, {0.1, 0.45, 0.0}, bearings, layout.max_range, out);
  EXPECT_FALSE(out[0].hit);  // 0.9 m > 0.8 m
  vision::scan_grid(g, false, {0.3, 0.45, 0.0}, bearings, layout.max_range, out);
  for (const auto& r : out) EXPECT_FALSE(r.hit);
  // A robot outside the walls is in the wall.
  vision::scan_grid(g, true, {1.2, 0.45, 0.0}, bearings, layout.max_range, out);
  for (const auto& r : out) {
    EXPECT_TRUE(r.hit);
    EXPECT_EQ(r.range, 0.0);
  }
}
