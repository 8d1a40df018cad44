// Polygon offsets: every edge moved along its normal by the same distance, the edges meeting again
// at mitred vertices. The sign of the shoelace area gives the orientation, so either winding is
// offset outward for a positive distance. A turn sharper than 120 degrees (a spike, or the end of
// a one-pixel line) gets a square cap of two vertices instead, as its miter would run far out or be
// undefined. A polygon of zero area (a line traced out and back) is offset as if its area were
// negative, which moves its two sides apart for a positive distance in either winding when traced
// as OpenCV traces outer borders.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

namespace smbc::core {

// Twice the signed area (shoelace): positive when the vertices turn counter-clockwise in a frame
// whose y axis is 90 degrees counter-clockwise from x.
double signed_area2(std::span<const Eigen::Vector2d> polygon);

// distance > 0 outward, < 0 inward. Repeated consecutive vertices are dropped first; fewer than
// two distinct vertices come back unchanged.
std::vector<Eigen::Vector2d> offset_polygon(std::span<const Eigen::Vector2d> polygon, double distance);

}  // namespace smbc::core
