// Obstacles from an overhead colour frame: colour classes, blobs, their top faces on the floor, and
// the obstacle occupancy grid. Obstacles are vertical prisms standing on the floor, one height per
// colour class (the paper's figures: red boxes).
//   1. Classify every pixel: 0 = no class, k + 1 = class k. Either by HSV ranges (cv::cvtColor,
//      then cv::inRange per class, a wrapping hue range as two), or by a lookup table trained from
//      sample pixels, as SSL-Vision does (Zickler et al., "SSL-Vision: The Shared Vision System for
//      the RoboCup Small Size League", 2009): 4 levels per channel and bin, 64^3 bins, each bin the
//      majority class of the samples in it, bins no sample fell in grown from their neighbours.
//   2. Per class: its pixels less the ignored ones (robots, floor tags), an opening (removes noise
//      specks) and a closing (fills holes and the gaps along shaded edges), elliptical kernels.
//   3. External contours (cv::findContours); each contour, which runs through the centres of the
//      blob's boundary pixels, is moved half a pixel outward onto the pixels' outer edges, so that
//      outlines are not systematically half a pixel small (a w x h block of pixels has area w h).
//      Blobs of smaller area than min_area_px are dropped.
//   4. The top face. A blob is the prism's top face plus the sides that face the camera. Back-
//      projected onto z = h (the class's height), the top face lands on the footprint but the sides
//      land outside it, toward the camera; onto z = 0, the base edges land on the footprint but the
//      top edges beyond them, away from the camera (a camera H above the floor, a point r from its
//      nadir: r h / H and r h / (H - h), 5 and 5.6 cm for r = 0.5 m, h = 0.15 m, H = 1.5 m). For a
//      convex prism a floor point is in the footprint if and only if it is in both back-projections
//      (in the vertical plane through the camera and the point, the ray to the floor point passes
//      through the prism only if the point is at or beyond its near side, the ray through the point
//      at height h only if the point is at or before its far side). So the outline is back-projected
//      onto z = 0, lifted to z = h and projected again (vertex by vertex), filled, and intersected
//      with the blob's pixels: what is left is the top face in the image, and its outline (step 3
//      again) back-projected onto z = h is the footprint. For blobs of several prisms of one class
//      the intersection still holds every footprint (it may hold more: conservative); if it is
//      empty (a prism taller than its class says), the whole blob on z = h stands in.
//   5. The grid: every cell whose centre lies inside a floor outline (row by row, the outline's
//      crossings of the row's centre line). Unbiased: an edge is read within half a cell either way,
//      so an obstacle thinner than a cell may fall between centres. Safety margins are the reader's
//      (PipelineParams::scan_margin), not a grid inflated by up to a cell (as before 2026-12-22).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/core/grid.hpp"

namespace smbc::vision {

struct ColourClass {  // one obstacle colour, OpenCV HSV (H 0..180, S and V 0..255)
  std::string name = "red";
  double height = 0.15;  // m, height of the prisms of this colour (their top face is projected onto z = height)
  std::array<double, 3> hsv_min{170, 100, 50};  // H may wrap: hsv_min[0] > hsv_max[0] means [min, 180] U [0, max]
  std::array<double, 3> hsv_max{10, 255, 255};  // inclusive, as hsv_min
};

struct ObstacleParams {
  std::vector<ColourClass> classes{ColourClass{}};  // at most 255; where ranges overlap the first listed wins
  int open_px = 1;          // px (0..100), radius of the morphological opening (removes noise specks); 0 = none
  int close_px = 2;         // px (0..100), radius of the closing (fills holes and the shaded-edge gaps); 0 = none
  double min_area_px = 30;  // px^2, blobs of smaller outline area are dropped
};

// Throws core::InputError naming the field ("obstacles.classes[0].height: must be positive").
void validate(const ObstacleParams& p);

struct GridParams {
  double resolution = 0.01;                       // m, cell side
  double xmin = 0, ymin = 0, xmax = 5, ymax = 5;  // m; the grid covers [xmin, xmax] x [ymin, ymax]
};

// Throws core::InputError naming the field ("grid.xmax: must be greater than grid.xmin").
void validate(const GridParams& p);

// Step 1 by HSV ranges: CV_8UC1 of the frame's size, 0 = no class, k + 1 = class k. bgr: CV_8UC3.
cv::Mat classify_colours(const cv::Mat& bgr, const std::vector<ColourClass>& classes);

// Step 1 by a lookup table trained from sample pixels. Training runs once (tens of ms); classify
// costs one table read per pixel.
class ColourLut {
 public:
  static constexpr int kLevelsPerBin = 4;
  static constexpr int kBins = 256 / kLevelsPerBin;  // per channel

  // samples: BGR and class index (-1 = background). A bin takes the class most of its samples
  // have (ties to an obstacle class: a phantom speck is cheaper than a missed obstacle, and the
  // opening removes specks). Then grow_bins times, every bin that no sample fell in takes the
  // class most of its 26 neighbours have, if any: it covers the shades between the sampled
  // ones. Trained bins, background ones included, never change. Throws std::invalid_argument for
  // a class index outside -1..254 or grow_bins outside 0..kBins.
  static ColourLut train(const std::vector<std::pair<cv::Vec3b, int>>& samples, int grow_bins = 1);

  // The same label image as classify_colours: CV_8UC1, 0 = no class, k + 1 = class k.
  cv::Mat classify(const cv::Mat& bgr) const;
  std::uint8_t label(const cv::Vec3b& bgr) const { return table_[index(bgr)]; }

 private:
  static int index(const cv::Vec3b& bgr) {
    return (bgr[0] / kLevelsPerBin * kBins + bgr[1] / kLevelsPerBin) * kBins + bgr[2] / kLevelsPerBin;
  }
  std::vector<std::uint8_t> table_ = std::vector<std::uint8_t>(kBins * kBins * kBins, 0);
};

// One top face (step 4): a blob of several prisms may give several.
struct ObstacleBlob {
  int colour_class = 0;
  double area_px = 0;                          // px^2, enclosed by outline_px
  std::vector<Eigen::Vector2d> outline_px;     // the top face's pixels' outer edge, distorted pixels
  std::vector<Eigen::Vector2d> outline_floor;  // m, outline_px back-projected onto z = class height
};

// Steps 2-4. labels: from classify_colours or a ColourLut, of the camera's image size. ignore:
// CV_8UC1 of the same size, non-zero pixels are not obstacles (robots, floor tags), may be empty.
// min_area_px applies to whole blobs, sides included. Outline vertices whose ray misses a plane
// (above the horizon) are left out.
std::vector<ObstacleBlob> find_obstacles(const cv::Mat& labels, const cv::Mat& ignore,
                                         const calibration::CameraModel& camera, const ObstacleParams& params);

// Masks into `ignore` (CV_8UC1 of the camera's image size, created if empty) the image of a
// vertical cylinder (a robot body) standing on the floor: the convex hull of its top disc at
// z = height (m) and its base disc at z = 0, projected, grown by margin_px. centre, radius: m.
void mask_cylinder(cv::Mat& ignore, const calibration::CameraModel& camera, const Eigen::Vector2d& centre,
                   double radius, double height, int margin_px = 3);

// A flat polygon on the floor (m; a floor tag with its quiet border) masked the same way: its
// vertices projected, filled, grown by margin_px.
void mask_floor_polygon(cv::Mat& ignore, const calibration::CameraModel& camera,
                        const std::vector<Eigen::Vector2d>& polygon, int margin_px = 3);

// Step 5: the grid of GridParams with every cell whose centre a floor outline holds occupied.
core::OccupancyGrid obstacle_grid(const std::vector<ObstacleBlob>& blobs, const GridParams& grid);

// Marks every cell whose centre the closed disc holds (other robots enter the grid as discs), as
// step 5 does for outlines; the part outside the grid is ignored. centre, radius: m. Throws
// std::invalid_argument for a non-finite centre or a negative or non-finite radius.
void add_disc(core::OccupancyGrid& grid, const Eigen::Vector2d& centre, double radius);

}  // namespace smbc::vision
