// Obstacle segmentation and the obstacle grid; the algorithm is described in obstacles.hpp.
#include "smbc/vision/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/core/polygon.hpp"

namespace smbc::vision {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Contour = std::vector<cv::Point>;

constexpr int kPixelShift = 4;       // fillPoly / polylines sub-pixel bits in the image: 1/16 px
constexpr double kFarCells = 1e6;    // floor outlines are clamped to this many cells off the grid
constexpr double kMaxCells = 1e8;    // largest grid, so that a typo in the resolution cannot take the memory
constexpr int kMaxRadiusPx = 100;    // morphology radii and mask margins
constexpr int kCircleSegments = 32;  // robot discs in mask_cylinder

[[noreturn]] void bad(const std::string& key, const std::string& problem) {
  throw core::InputError::quantity(key, problem);
}

void check_bgr(const cv::Mat& bgr, const char* who) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument(std::string(who) + ": expected a non-empty CV_8UC3 (BGR) image");
}

cv::Size image_size(const calibration::CameraModel& camera) {
  return {camera.intrinsics().width, camera.intrinsics().height};
}

void check_mask(const cv::Mat& m, cv::Size size, const char* who, const char* what) {
  if (m.type() != CV_8UC1 || m.size() != size)
    throw std::invalid_argument(std::string(who) + ": " + what + " must be CV_8UC1 of the camera's " +
                                std::to_string(size.width) + " x " + std::to_string(size.height) + " px, got " +
                                std::to_string(m.cols) + " x " + std::to_string(m.rows) + " of type " +
                                std::to_string(m.type()));
}

void validate_classes(const std::vector<ColourClass>& classes) {
  if (classes.size() > 255)
    bad("obstacles.classes", "at most 255 classes (labels are 8-bit), got " + std::to_string(classes.size()));
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const ColourClass& c = classes[i];
    const std::string key = "obstacles.classes[" + std::to_string(i) + "].";
    if (c.name.empty()) bad(key + "name", "must not be empty");
    if (!(c.height > 0.0) || !std::isfinite(c.height))
      bad(key + "height", "must be positive, got " + core::format_number(c.height));
    for (const auto* range : {&c.hsv_min, &c.hsv_max}) {
      const std::array<double, 3>& v = *range;
      if (!(v[0] >= 0.0 && v[0] <= 180.0 && v[1] >= 0.0 && v[1] <= 255.0 && v[2] >= 0.0 && v[2] <= 255.0))
        bad(key + (range == &c.hsv_min ? "hsv_min" : "hsv_max"),
            "must be within H 0..180, S 0..255, V 0..255, got [" + core::format_number(v[0]) + ", " +
                core::format_number(v[1]) + ", " + core::format_number(v[2]) + "]");
    }
    if (c.hsv_max[1] < c.hsv_min[1] || c.hsv_max[2] < c.hsv_min[2])
      bad(key + "hsv_max", "S and V must not be below hsv_min's (only H wraps)");
  }
}

void check_radius(int r, const std::string& key) {
  if (r < 0 || r > kMaxRadiusPx)
    bad(key, "must be 0.." + std::to_string(kMaxRadiusPx) + " px, got " + std::to_string(r));
}

// Cells along a span, the last one possibly partial; the tolerance keeps 5 / 0.01 at 500 cells.
double cells_along(double span, double resolution) { return std::max(1.0, std::ceil(span / resolution - 1e-9)); }

cv::Mat disc_kernel(int radius) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
}

cv::Point fixed_point(const Vector2d& p, int shift) {
  const double one = 1 << shift;
  return {static_cast<int>(std::lround(p.x() * one)), static_cast<int>(std::lround(p.y() * one))};
}

double area(const std::vector<Vector2d>& pts) { return 0.5 * std::abs(core::signed_area2(pts)); }

// Step 3: the contour through the centres of the boundary pixels, moved half a pixel outward onto
// their outer edges (core::offset_polygon); a single pixel is its square.
std::vector<Vector2d> pixel_edge_outline(const Contour& c) {
  const Vector2d p0(c[0].x, c[0].y);
  if (c.size() == 1)
    return {p0 + Vector2d(-0.5, -0.5), p0 + Vector2d(0.5, -0.5), p0 + Vector2d(0.5, 0.5), p0 + Vector2d(-0.5, 0.5)};
  std::vector<Vector2d> pts;
  pts.reserve(c.size());
  for (const cv::Point& p : c) pts.emplace_back(p.x, p.y);
  return core::offset_polygon(pts, 0.5);
}

// Step 4: the top faces within one blob, as contours in image pixels (empty if nothing is left).
// blob: its contour; outline: the same on its pixels' edges (step 3).
std::vector<Contour> top_faces(const Contour& blob, const std::vector<Vector2d>& outline,
                               const calibration::CameraModel& camera, double height) {
  const cv::Rect roi = cv::boundingRect(blob);  // the top face is part of the blob
  const Vector2d tl(roi.x, roi.y);
  Contour lifted;
  lifted.reserve(outline.size());
  for (const Vector2d& v : outline) {
    const auto floor = camera.backproject(v, 0.0);
    if (!floor) continue;
    const auto up = camera.project(Vector3d(floor->x(), floor->y(), height));
    if (up) lifted.push_back(fixed_point(*up - tl, kPixelShift));
  }
  if (lifted.size() < 3) return {};
  Contour local(blob);
  for (cv::Point& p : local) p -= roi.tl();
  cv::Mat own = cv::Mat::zeros(roi.size(), CV_8UC1);  // this blob only, not its neighbours in the box
  cv::drawContours(own, std::vector<Contour>{local}, 0, 255, cv::FILLED);
  cv::Mat below = cv::Mat::zeros(roi.size(), CV_8UC1);
  cv::fillPoly(below, std::vector<Contour>{lifted}, 255, cv::LINE_8, kPixelShift);
  own &= below;
  std::vector<Contour> faces;
  cv::findContours(own, faces, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  for (Contour& f : faces)
    for (cv::Point& p : f) p += roi.tl();
  return faces;
}

ObstacleBlob make_blob(int colour_class, std::vector<Vector2d> outline_px, const calibration::CameraModel& camera,
                       double height) {
  ObstacleBlob b;
  b.colour_class = colour_class;
  b.area_px = area(outline_px);
  b.outline_floor.reserve(outline_px.size());
  for (const Vector2d& v : outline_px)
    if (const auto p = camera.backproject(v, height)) b.outline_floor.push_back(p->head<2>());
  b.outline_px = std::move(outline_px);
  return b;
}

// ignore (created if empty) with a polygon of distorted pixels filled and grown by margin_px: a closed
// outline 2 margin_px + 1 px wide drawn along its edge (round joins).
void mask_polygon(cv::Mat& ignore, const calibration::CameraModel& camera, const std::vector<Vector2d>& polygon_px,
                  int margin_px, const char* who) {
  const cv::Size size = image_size(camera);
  if (ignore.empty()) ignore = cv::Mat::zeros(size, CV_8UC1);
  check_mask(ignore, size, who, "ignore");
  if (margin_px < 0 || margin_px > kMaxRadiusPx)
    throw std::invalid_argument(std::string(who) + ": margin_px must be 0.." + std::to_string(kMaxRadiusPx));
  if (polygon_px.empty()) return;
  Contour poly;
  poly.reserve(polygon_px.size());
  for (const Vector2d& p : polygon_px) poly.push_back(fixed_point(p, kPixelShift));
  const std::vector<Contour> polys{poly};
  cv::fillPoly(ignore, polys, 255, cv::LINE_8, kPixelShift);
  cv::polylines(ignore, polys, true, 255, 2 * margin_px + 1, cv::LINE_8, kPixelShift);
}

// Every cell whose centre lies inside the polygon (cell units, even-odd rule), row by row: the
// outline's crossings of the row's centre line, each pair a span of cells. An edge counts for the
// rows whose centre lies in [low end, high end), so a vertex on a centre line is crossed once.
void fill_cell_centres(core::OccupancyGrid& grid, const std::vector<Vector2d>& poly, std::vector<double>& xs) {
  double y_lo = poly.front().y(), y_hi = y_lo;
  for (const Vector2d& v : poly) {
    y_lo = std::min(y_lo, v.y());
    y_hi = std::max(y_hi, v.y());
  }
  const int r0 = std::max(0, static_cast<int>(std::ceil(y_lo - 0.5)));
  const int r1 = std::min(grid.height - 1, static_cast<int>(std::floor(y_hi - 0.5)));
  for (int r = r0; r <= r1; ++r) {
    const double y = r + 0.5;
    xs.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vector2d& a = poly[i];
      const Vector2d& b = poly[(i + 1) % poly.size()];
      if ((a.y() <= y) != (b.y() <= y)) xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int c0 = std::max(0, static_cast<int>(std::ceil(xs[k] - 0.5)));
      const int c1 = std::min(grid.width - 1, static_cast<int>(std::floor(xs[k + 1] - 0.5)));
      for (int c = c0; c <= c1; ++c) grid.set(c, r, true);
    }
  }
}

}  // namespace

void validate(const ObstacleParams& p) {
  validate_classes(p.classes);
  check_radius(p.open_px, "obstacles.open_px");
  check_radius(p.close_px, "obstacles.close_px");
  if (!(p.min_area_px >= 0.0) || !std::isfinite(p.min_area_px))
    bad("obstacles.min_area_px", "must be a non-negative number, got " + core::format_number(p.min_area_px));
}

void validate(const GridParams& p) {
  if (!(p.resolution > 0.0) || !std::isfinite(p.resolution))
    bad("grid.resolution", "must be a positive number, got " + core::format_number(p.resolution));
  const std::pair<const char*, double> extents[] = {
      {"xmin", p.xmin}, {"ymin", p.ymin}, {"xmax", p.xmax}, {"ymax", p.ymax}};
  for (const auto& [name, v] : extents)
    if (!std::isfinite(v)) bad(std::string("grid.") + name, "must be finite");
  if (!(p.xmax > p.xmin)) bad("grid.xmax", "must be greater than grid.xmin (" + core::format_number(p.xmin) + ")");
  if (!(p.ymax > p.ymin)) bad("grid.ymax", "must be greater than grid.ymin (" + core::format_number(p.ymin) + ")");
  const double w = cells_along(p.xmax - p.xmin, p.resolution), h = cells_along(p.ymax - p.ymin, p.resolution);
  if (w * h > kMaxCells)
    bad("grid.resolution", "gives " + core::format_number(w) + " x " + core::format_number(h) + " cells, more than " +
                               core::format_number(kMaxCells));
}

cv::Mat classify_colours(const cv::Mat& bgr, const std::vector<ColourClass>& classes) {
  check_bgr(bgr, "classify_colours");
  validate_classes(classes);
  cv::Mat hsv, in, wrapped;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat labels = cv::Mat::zeros(bgr.size(), CV_8UC1);
  // Last class first, so that where ranges overlap the first class listed is written last and wins.
  for (std::size_t k = classes.size(); k-- > 0;) {
    const ColourClass& c = classes[k];
    // Integer bounds taken inward, so that a fractional bound means what it says on 8-bit values.
    const cv::Scalar lo(std::ceil(c.hsv_min[0]), std::ceil(c.hsv_min[1]), std::ceil(c.hsv_min[2]));
    const cv::Scalar hi(std::floor(c.hsv_max[0]), std::floor(c.hsv_max[1]), std::floor(c.hsv_max[2]));
    if (c.hsv_min[0] <= c.hsv_max[0]) {
      cv::inRange(hsv, lo, hi, in);
    } else {
      cv::inRange(hsv, lo, cv::Scalar(255, hi[1], hi[2]), in);
      cv::inRange(hsv, cv::Scalar(0, lo[1], lo[2]), hi, wrapped);
      in |= wrapped;
    }
    labels.setTo(static_cast<int>(k + 1), in);
  }
  return labels;
}

ColourLut ColourLut::train(const std::vector<std::pair<cv::Vec3b, int>>& samples, int grow_bins) {
  if (grow_bins < 0 || grow_bins > kBins)
    throw std::invalid_argument("ColourLut::train: grow_bins must be 0.." + std::to_string(kBins) + ", got " +
                                std::to_string(grow_bins));
  // Votes as (bin, label) keys, sorted: each bin's labels in one run, background (0) first.
  std::vector<std::uint32_t> keys;
  keys.reserve(samples.size());
  for (const auto& [bgr, cls] : samples) {
    if (cls < -1 || cls > 254)
      throw std::invalid_argument("ColourLut::train: class index must be -1 (background) .. 254, got " +
                                  std::to_string(cls));
    keys.push_back(static_cast<std::uint32_t>(index(bgr)) << 8 | static_cast<std::uint32_t>(cls + 1));
  }
  std::sort(keys.begin(), keys.end());
  ColourLut lut;
  std::vector<std::uint8_t> trained(lut.table_.size(), 0);
  for (std::size_t i = 0; i < keys.size();) {
    const std::uint32_t bin = keys[i] >> 8;
    std::uint8_t best = 0;
    std::size_t best_count = 0;
    while (i < keys.size() && keys[i] >> 8 == bin) {
      const std::size_t run =
          static_cast<std::size_t>(std::upper_bound(keys.begin() + i, keys.end(), keys[i]) - keys.begin()) - i;
      // Labels ascend: a tie goes from the background to an obstacle class, then stays with the lowest class.
      if (run > best_count || (run == best_count && best == 0)) {
        best = static_cast<std::uint8_t>(keys[i] & 0xff);
        best_count = run;
      }
      i += run;
    }
    lut.table_[bin] = best;
    trained[bin] = 1;
  }
  for (int pass = 0; pass < grow_bins; ++pass) {
    std::vector<std::uint8_t> next = lut.table_;
    std::vector<std::pair<std::uint8_t, int>> votes;  // label, neighbours with it
    for (int b = 0; b < kBins; ++b) {
      for (int g = 0; g < kBins; ++g) {
        for (int r = 0; r < kBins; ++r) {
          const int at = (b * kBins + g) * kBins + r;
          if (trained[at] || lut.table_[at] != 0) continue;
          votes.clear();
          for (int db = std::max(b - 1, 0); db <= std::min(b + 1, kBins - 1); ++db)
            for (int dg = std::max(g - 1, 0); dg <= std::min(g + 1, kBins - 1); ++dg)
              for (int dr = std::max(r - 1, 0); dr <= std::min(r + 1, kBins - 1); ++dr) {
                const std::uint8_t l = lut.table_[(db * kBins + dg) * kBins + dr];
                if (l == 0) continue;
                auto v = std::find_if(votes.begin(), votes.end(), [l](const auto& e) { return e.first == l; });
                if (v == votes.end())
                  votes.emplace_back(l, 1);
                else
                  ++v->second;
              }
          if (votes.empty()) continue;
          // Most neighbours, ties to the lowest class.
          next[at] = std::max_element(votes.begin(), votes.end(), [](const auto& x, const auto& y) {
                       return x.second < y.second || (x.second == y.second && x.first > y.first);
                     })->first;
        }
      }
    }
    lut.table_ = std::move(next);
  }
  return lut;
}

cv::Mat ColourLut::classify(const cv::Mat& bgr) const {
  check_bgr(bgr, "ColourLut::classify");
  cv::Mat labels(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y);
    std::uint8_t* out = labels.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) out[x] = table_[index(in[x])];
  }
  return labels;
}

std::vector<ObstacleBlob> find_obstacles(const cv::Mat& labels, const cv::Mat& ignore,
                                         const calibration::CameraModel& camera, const ObstacleParams& params) {
  validate(params);
  const cv::Size size = image_size(camera);
  check_mask(labels, size, "find_obstacles", "labels");
  if (!ignore.empty()) check_mask(ignore, size, "find_obstacles", "ignore");
  const cv::Mat open_kernel = disc_kernel(params.open_px), close_kernel = disc_kernel(params.close_px);
  std::vector<ObstacleBlob> blobs;
  cv::Mat mask;
  std::vector<Contour> contours;
  for (std::size_t k = 0; k < params.classes.size(); ++k) {
    const double height = params.classes[k].height;
    cv::compare(labels, static_cast<double>(k + 1), mask, cv::CMP_EQ);
    if (!ignore.empty()) mask.setTo(0, ignore);
    if (params.open_px > 0) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, open_kernel);
    if (params.close_px > 0) cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, close_kernel);
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    for (const Contour& c : contours) {
      std::vector<Vector2d> outline = pixel_edge_outline(c);
      if (area(outline) < params.min_area_px) continue;
      const std::vector<Contour> faces = top_faces(c, outline, camera, height);
      if (faces.empty()) blobs.push_back(make_blob(static_cast<int>(k), std::move(outline), camera, height));
      for (const Contour& f : faces)
        blobs.push_back(make_blob(static_cast<int>(k), pixel_edge_outline(f), camera, height));
    }
  }
  return blobs;
}

void mask_cylinder(cv::Mat& ignore, const calibration::CameraModel& camera, const Vector2d& centre, double radius,
                   double height, int margin_px) {
  if (!centre.allFinite() || !(radius > 0.0) || !std::isfinite(radius) || !(height >= 0.0) || !std::isfinite(height))
    throw std::invalid_argument("mask_cylinder: needs a finite centre, a positive radius and a non-negative height");
  // The rims as polygons around the circles (not inside them), so that the mask holds the whole body.
  const double r = radius / std::cos(std::numbers::pi / kCircleSegments);
  std::vector<cv::Point2f> rims;
  rims.reserve(2 * kCircleSegments);
  for (const double z : {0.0, height}) {
    for (int i = 0; i < kCircleSegments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kCircleSegments;
      if (const auto p = camera.project(Vector3d(centre.x() + r * std::cos(a), centre.y() + r * std::sin(a), z)))
        rims.emplace_back(static_cast<float>(p->x()), static_cast<float>(p->y()));
    }
  }
  std::vector<Vector2d> hull_px;
  if (!rims.empty()) {
    std::vector<cv::Point2f> hull;
    cv::convexHull(rims, hull);
    for (const cv::Point2f& p : hull) hull_px.emplace_back(p.x, p.y);
  }
  mask_polygon(ignore, camera, hull_px, margin_px, "mask_cylinder");
}

void mask_floor_polygon(cv::Mat& ignore, const calibration::CameraModel& camera, const std::vector<Vector2d>& polygon,
                        int margin_px) {
  std::vector<Vector2d> px;
  px.reserve(polygon.size());
  for (const Vector2d& p : polygon)
    if (const auto q = camera.project(Vector3d(p.x(), p.y(), 0.0))) px.push_back(*q);
  mask_polygon(ignore, camera, px, margin_px, "mask_floor_polygon");
}

core::OccupancyGrid obstacle_grid(const std::vector<ObstacleBlob>& blobs, const GridParams& p) {
  validate(p);
  core::OccupancyGrid grid =
      core::make_grid(p.xmin, p.ymin, p.resolution, static_cast<int>(cells_along(p.xmax - p.xmin, p.resolution)),
                      static_cast<int>(cells_along(p.ymax - p.ymin, p.resolution)));
  std::vector<Vector2d> g;
  std::vector<double> crossings;
  for (const ObstacleBlob& blob : blobs) {
    g.clear();
    for (const Vector2d& v : blob.outline_floor)
      if (v.allFinite())
        g.emplace_back(std::clamp((v.x() - p.xmin) / p.resolution, -kFarCells, grid.width + kFarCells),
                       std::clamp((v.y() - p.ymin) / p.resolution, -kFarCells, grid.height + kFarCells));
    if (g.size() >= 3) fill_cell_centres(grid, g, crossings);
  }
  return grid;
}

void add_disc(core::OccupancyGrid& grid, const Vector2d& centre, double radius) {
  if (!centre.allFinite() || !(radius >= 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("add_disc: needs a finite centre and a non-negative radius, got radius " +
                                core::format_number(radius));
  const int c0 = std::max(0, grid.col_of(centre.x() - radius)),
            c1 = std::min(grid.width - 1, grid.col_of(centre.x() + radius));
  const int r0 = std::max(0, grid.row_of(centre.y() - radius)),
            r1 = std::min(grid.height - 1, grid.row_of(centre.y() + radius));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const Vector2d d = grid.corner(c, r) + Vector2d::Constant(grid.resolution / 2) - centre;
      if (d.squaredNorm() <= radius * radius) grid.set(c, r, true);
    }
  }
}

}  // namespace smbc::vision
