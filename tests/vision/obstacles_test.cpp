// Tests of obstacle segmentation and the obstacle grid (vision/src/obstacles.cpp), against the
// synthetic renderer's ground truth:
//   1. colour classes: the renderer's red (tops and shaded sides) is red; its floor, grid lines,
//      walls, robots, tags and distractors are not; hue ranges wrap; the first class wins;
//   2. the colour lookup table: majority per bin, growth only into unsampled bins, and trained on
//      one frame it labels another like the HSV classes;
//   3. blobs: a box's top face on the floor is its footprint within 1 cm on straight-down, tilted
//      and distorted rigs, where neither the whole blob on z = h nor the top face on z = 0 is;
//      outlines run on the pixels' edges; min_area, opening and closing; the masks;
//   4. the grid: a rendered box's cells and nothing a cell beyond, partly covered cells, discs;
//   5. validation names the key.
// Scenes are 640x480, the camera 1.5 m over the floor with a 1 rad horizontal field of view:
// fx = 320 / tan(0.5) = 585.8 px, so on the top of a 0.15 m box (1.35 m away, straight down)
// 1 m is 585.8 / 1.35 = 433.9 px and 1 px is 2.3 mm.
#include "smbc/vision/obstacles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "smbc/core/input_error.hpp"
#include "smbc/sim/geometry.hpp"
#include "smbc/sim/renderer.hpp"

namespace smbc::vision {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kHeight = 0.15;  // m, the default red class and the renderer's default obstacle
constexpr double kCamera = 1.5;   // m, camera over the floor

calibration::CameraModel rig(double tilt, std::vector<double> distortion = std::vector<double>(5, 0.0)) {
  calibration::OverheadRig r;
  r.height = kCamera;
  r.tilt = tilt;
  r.hfov = 1.0;
  r.width = 640;
  r.height_px = 480;
  r.target = Vector2d(1.0, 1.0);
  r.distortion = std::move(distortion);
  return calibration::CameraModel::from_rig(r);
}

// Pixels show the scene's colours: no noise, lighting gradient, vignetting or floor grid.
sim::RenderParams clean() {
  sim::RenderParams p;
  p.noise_std = 0.0;
  p.light_gradient = 0.0;
  p.vignetting = 0.0;
  p.grid_spacing = 0.0;
  return p;
}

sim::World world_of(const std::vector<sim::Shape>& obstacles) {
  sim::World w;
  w.arena = {0.0, 0.0, 2.0, 2.0, false};
  w.obstacles = obstacles;
  return w;
}

sim::RobotState robot_at(double x, double y, double yaw) {
  sim::RobotState r;
  r.pose = {x, y, yaw};
  r.radius = 0.1;
  return r;
}

cv::Mat render(const calibration::CameraModel& camera, const sim::World& world,
               const std::vector<sim::RobotState>& robots = {}, const sim::RenderParams& params = clean(),
               std::uint64_t frame = 0) {
  return sim::Renderer(camera, params).render(world, 0.0, robots, frame);
}

std::vector<ObstacleBlob> blobs_in(const cv::Mat& frame, const calibration::CameraModel& camera,
                                   const cv::Mat& ignore = {}) {
  const ObstacleParams params;
  return find_obstacles(classify_colours(frame, params.classes), ignore, camera, params);
}

// The larger of: the farthest outline point from the shape's boundary, and the farthest point of
// the shape's boundary (every 5 mm) from the outline. Both small: the outline is the shape's.
double outline_error(const std::vector<Vector2d>& outline, const sim::Shape& shape) {
  double worst = 0.0;
  for (const Vector2d& p : outline) worst = std::max(worst, std::abs(sim::signed_distance(shape, p)));
  const sim::Polygon poly{outline};
  const std::vector<Vector2d> corners = sim::outline(shape);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vector2d a = corners[i], b = corners[(i + 1) % corners.size()];
    const int steps = static_cast<int>(std::ceil((b - a).norm() / 0.005));
    for (int k = 0; k < steps; ++k)
      worst = std::max(worst, std::abs(sim::signed_distance(poly, a + (b - a) * k / steps)));
  }
  return worst;
}

// A single-row image of the given colours.
cv::Mat row_of(const std::vector<cv::Vec3b>& colours) {
  cv::Mat m(1, static_cast<int>(colours.size()), CV_8UC3);
  for (std::size_t i = 0; i < colours.size(); ++i) m.at<cv::Vec3b>(0, static_cast<int>(i)) = colours[i];
  return m;
}

std::vector<int> labels_of(const cv::Mat& labels) {
  std::vector<int> v;
  for (int x = 0; x < labels.cols; ++x) v.push_back(labels.at<std::uint8_t>(0, x));
  return v;
}

// The image of a prism: the convex hull of its base and top corners, projected.
cv::Mat prism_mask(const calibration::CameraModel& camera, const sim::Shape& shape, double height) {
  std::vector<cv::Point> pts;
  for (const Vector2d& p : sim::outline(shape))
    for (const double z : {0.0, height}) {
      const Vector2d px = *camera.project(Vector3d(p.x(), p.y(), z));
      pts.emplace_back(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
    }
  std::vector<cv::Point> hull;
  cv::convexHull(pts, hull);
  cv::Mat m = cv::Mat::zeros(camera.intrinsics().height, camera.intrinsics().width, CV_8UC1);
  cv::fillConvexPoly(m, hull, 255);
  return m;
}

std::string key_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.key();
  }
  return "(no error)";
}

// ---------------------------------------------------------------------------------------------
// 1. Colour classes.

TEST(Obstacles, ColoursRendererColoursFallWhereExpected) {
  // HSV of each (OpenCV: H = hue in degrees / 2, S = 255 (max - min) / max, V = max); the default
  // red class is H in [170, 180] U [0, 10], S >= 100, V >= 50.
  const cv::Mat labels = classify_colours(row_of({
                                              {40, 40, 200},    // red top: H 0, S 255 * 160 / 200 = 204, V 200
                                              {12, 12, 60},     // its darkest side (shade 0.3): S 204, V 60
                                              {32, 32, 160},    // its brightest side (shade 0.8): S 204, V 160
                                              {165, 170, 175},  // floor: S 255 * 10 / 175 = 15
                                              {135, 140, 145},  // floor grid: S 18
                                              {70, 70, 70},     // robot body: S 0
                                              {150, 150, 150},  // wall: S 0
                                              {230, 230, 230},  // paper: S 0
                                              {200, 120, 40},   // blue: H (240 + 60 (40 - 120) / 160) / 2 = 105
                                              {60, 170, 60},    // green: H 120 / 2 = 60
                                              {60, 200, 220},   // yellow: H 60 (200 - 60) / 160 / 2 = 26
                                              {8, 8, 40},       // too dark a red: V 40 < 50
                                          }),
                                          ObstacleParams{}.classes);
  EXPECT_EQ(labels_of(labels), (std::vector<int>{1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(Obstacles, ColoursOnlyTheObstacleIsRedInARenderedScene) {
  // Everything at once with the renderer's default lighting gradient, vignetting, noise and floor
  // grid: grey robots with their tags, walls, and 40 distractor patches (paper, blue, green, yellow).
  const auto camera = rig(0.3);
  const sim::Box box{Vector2d(1.3, 1.2), Vector2d(0.25, 0.2), 0.5};
  sim::World world = world_of({box});
  world.arena = {0.3, 0.5, 1.7, 1.6, true};
  sim::RenderParams p;
  p.distractors = 40;
  const cv::Mat frame = render(camera, world, {robot_at(0.8, 1.0, 0.3), robot_at(1.1, 0.8, 2.0)}, p);
  const cv::Mat red = classify_colours(frame, ObstacleParams{}.classes) == 1;
  const cv::Mat prism = prism_mask(camera, box, kHeight);
  cv::Mat near_prism, inside_prism;
  cv::dilate(prism, near_prism, cv::Mat(), {-1, -1}, 2);  // 2 px for anti-aliased edges
  cv::erode(prism, inside_prism, cv::Mat(), {-1, -1}, 2);
  EXPECT_EQ(cv::countNonZero(red & ~near_prism), 0);  // nothing red off the box
  // The box is red all over, its shaded sides included, bar at most a few noisy pixels.
  EXPECT_GT(cv::countNonZero(red & inside_prism), 0.995 * cv::countNonZero(inside_prism));
}

TEST(Obstacles, ColoursHueRangesWrapAround) {
  auto bgr_of_hue = [](int h) {
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, 200, 200)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    return bgr.at<cv::Vec3b>(0, 0);
  };
  const cv::Mat pixels = row_of({bgr_of_hue(175), bgr_of_hue(179), bgr_of_hue(0), bgr_of_hue(5), bgr_of_hue(165),
                                 bgr_of_hue(15), bgr_of_hue(90)});
  ColourClass wrapping;  // H [170, 180] U [0, 10]
  EXPECT_EQ(labels_of(classify_colours(pixels, {wrapping})), (std::vector<int>{1, 1, 1, 1, 0, 0, 0}));
  ColourClass plain = wrapping;  // H [0, 10]: no wrap, so 175 and 179 are out
  plain.hsv_min[0] = 0.0;
  EXPECT_EQ(labels_of(classify_colours(pixels, {plain})), (std::vector<int>{0, 0, 1, 1, 0, 0, 0}));
  // Fractional bounds are taken inward: [4.5, 10] holds 5 but not 0.
  plain.hsv_min[0] = 4.5;
  EXPECT_EQ(labels_of(classify_colours(pixels, {plain})), (std::vector<int>{0, 0, 0, 1, 0, 0, 0}));
}

TEST(Obstacles, ColoursTheFirstListedClassWinsWhereRangesOverlap) {
  const cv::Mat pixels = row_of({{40, 40, 200}, {20, 110, 230}});  // red (H 0), orange (H 30 / 2 = 15)
  ColourClass red;
  ColourClass warm;  // H [0, 20]: both
  warm.name = "warm";
  warm.hsv_min[0] = 0.0;
  warm.hsv_max[0] = 20.0;
  EXPECT_EQ(labels_of(classify_colours(pixels, {red, warm})), (std::vector<int>{1, 2}));
  EXPECT_EQ(labels_of(classify_colours(pixels, {warm, red})), (std::vector<int>{1, 1}));
}

// ---------------------------------------------------------------------------------------------
// 2. The colour lookup table. Bins are 4 levels wide: (40, 40, 200) is bin (10, 10, 50).

TEST(Obstacles, LutABinTakesTheMajorityOfItsSamples) {
  const ColourLut lut = ColourLut::train({{{40, 40, 200}, 0},
                                          {{41, 42, 201}, 0},  // same bin: 41 / 4 = 10, 201 / 4 = 50
                                          {{43, 43, 203}, 0},
                                          {{40, 40, 202}, -1},
                                          {{42, 41, 200}, -1},  // 3 red : 2 background
                                          {{100, 100, 100}, -1},
                                          {{101, 101, 101}, -1},
                                          {{102, 102, 102}, 0},  // 1 red : 2 background
                                          {{160, 160, 160}, -1},
                                          {{161, 161, 161}, 1}},  // a tie goes to the obstacle class
                                         0);
  EXPECT_EQ(lut.label({42, 42, 202}), 1);
  EXPECT_EQ(lut.label({100, 103, 101}), 0);
  EXPECT_EQ(lut.label({160, 161, 162}), 2);
  EXPECT_EQ(lut.label({0, 0, 0}), 0);  // never sampled
}

TEST(Obstacles, LutGrowsOnlyIntoBinsNoSampleFellIn) {
  const std::vector<std::pair<cv::Vec3b, int>> samples{{{40, 40, 200}, 0},    // bin (10, 10, 50)
                                                       {{48, 40, 200}, -1}};  // bin (12, 10, 50)
  const ColourLut none = ColourLut::train(samples, 0), one = ColourLut::train(samples, 1),
                  two = ColourLut::train(samples, 2);
  const cv::Vec3b next{44, 40, 200};        // bin (11, 10, 50): one bin from the red one
  const cv::Vec3b diagonal{44, 44, 204};    // bin (11, 11, 51): a corner neighbour
  const cv::Vec3b two_away{36, 32, 200};    // bin (9, 8, 50): two bins away
  const cv::Vec3b background{48, 40, 200};  // trained background next to the red bin
  EXPECT_EQ(none.label(next), 0);
  EXPECT_EQ(one.label(next), 1);
  EXPECT_EQ(one.label(diagonal), 1);
  EXPECT_EQ(one.label(two_away), 0);
  EXPECT_EQ(two.label(two_away), 1);
  EXPECT_EQ(two.label(background), 0);
  EXPECT_EQ(two.label({52, 40, 200}), 0);  // bin (13, 10, 50): beyond the background bin, which does not pass red on
}

TEST(Obstacles, LutTrainedOnOneFrameLabelsAnotherLikeTheHsvClasses) {
  // SSL-Vision's way: label the pixels of one frame (here by the HSV classes), train, and classify
  // another frame (other obstacles, robots and noise) with the table alone.
  const auto camera = rig(0.3);
  const std::vector<ColourClass> classes = ObstacleParams{}.classes;
  sim::RenderParams p;  // gradient, vignetting, noise, grid lines
  p.distractors = 30;
  const cv::Mat a =
      render(camera,
             world_of({sim::Box{Vector2d(0.7, 0.9), Vector2d(0.2, 0.2), 0.2},
                       sim::Box{Vector2d(1.3, 1.2), Vector2d(0.3, 0.15), 1.0}, sim::Circle{Vector2d(1.0, 1.45), 0.08}}),
             {robot_at(1.0, 0.8, 0.0)}, p, 1);
  const cv::Mat labels_a = classify_colours(a, classes);
  std::vector<std::pair<cv::Vec3b, int>> samples;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) samples.emplace_back(a.at<cv::Vec3b>(y, x), labels_a.at<std::uint8_t>(y, x) - 1);
  const ColourLut lut = ColourLut::train(samples);

  const cv::Mat b =
      render(camera,
             world_of({sim::Box{Vector2d(1.1, 0.8), Vector2d(0.25, 0.3), -0.4}, sim::Circle{Vector2d(0.6, 1.3), 0.1},
                       sim::Polygon{{{1.3, 1.3}, {1.6, 1.35}, {1.4, 1.55}}}}),
             {robot_at(0.7, 0.8, 1.0), robot_at(1.5, 1.0, 2.0)}, p, 7);
  const cv::Mat hsv = classify_colours(b, classes), table = lut.classify(b);
  ASSERT_EQ(table.type(), CV_8UC1);
  ASSERT_EQ(table.size(), b.size());
  const cv::Mat obstacle = hsv != 0, background = hsv == 0;
  const int agree = cv::countNonZero((table == hsv) & obstacle);
  EXPECT_GT(agree, 0.99 * cv::countNonZero(obstacle));
  EXPECT_LT(cv::countNonZero((table != 0) & background), 0.001 * cv::countNonZero(background));
}

// ---------------------------------------------------------------------------------------------
// 3. Blobs and their top faces.

TEST(Obstacles, TheTopFaceOfABoxIsItsFootprint) {
  const sim::Box box{Vector2d(1.35, 1.25), Vector2d(0.3, 0.2), 0.4};
  const struct {
    const char* name;
    calibration::CameraModel camera;
  } rigs[] = {{"straight down", rig(0.0)},
              {"tilted 0.3 rad", rig(0.3)},
              {"tilted, barrel lens", rig(0.3, {-0.15, 0.02, 0.0, 0.0, 0.0})}};
  for (const auto& r : rigs) {
    SCOPED_TRACE(r.name);
    const cv::Mat frame = render(r.camera, world_of({box}));
    const auto blobs = blobs_in(frame, r.camera);
    ASSERT_EQ(blobs.size(), 1u);
    const ObstacleBlob& blob = blobs[0];
    EXPECT_EQ(blob.colour_class, 0);
    EXPECT_EQ(blob.outline_floor.size(), blob.outline_px.size());
    EXPECT_LT(outline_error(blob.outline_floor, box), 0.01);

    // Why the top face, and why on z = h. The box's point nearest to the camera's nadir, r_near
    // from it, is on a base edge; on z = h its pixel lands r_near h / H nearer the nadir, outside
    // the box (the nearest point of a convex shape: moving toward the nadir moves straight away
    // from the shape). The farthest corner, r_far away, is a top corner; on z = 0 it lands
    // r_far h / (H - h) farther out. Straight down (the nadir at (1, 1)), r_near = 0.27 and
    // r_far = 0.60 m: 0.27 * 0.15 / 1.5 = 2.7 cm and 0.60 * 0.15 / 1.35 = 6.7 cm; tilted (the
    // nadir at (1, 1 - 1.5 tan 0.3) = (1, 0.536)), r_near = 0.62 and r_far = 0.97 m: 6.2 and 10.8 cm.
    const Vector2d nadir = r.camera.position().head<2>();
    double r_far = 0.0;
    for (const Vector2d& c : sim::outline(box)) r_far = std::max(r_far, (c - nadir).norm());
    const double r_near = sim::signed_distance(box, nadir);
    double top_on_floor = 0.0;
    for (const Vector2d& v : blob.outline_px)
      top_on_floor = std::max(top_on_floor, sim::signed_distance(box, r.camera.backproject(v, 0.0)->head<2>()));
    EXPECT_NEAR(top_on_floor, r_far * kHeight / (kCamera - kHeight), 0.01);
    const cv::Mat red = classify_colours(frame, ObstacleParams{}.classes);
    double blob_on_top = 0.0;
    for (int y = 0; y < red.rows; ++y)
      for (int x = 0; x < red.cols; ++x)
        if (red.at<std::uint8_t>(y, x) == 1)
          blob_on_top = std::max(blob_on_top,
                                 sim::signed_distance(box, r.camera.backproject(Vector2d(x, y), kHeight)->head<2>()));
    EXPECT_NEAR(blob_on_top, r_near * kHeight / kCamera, 0.01);
  }
}

TEST(Obstacles, TopFaceAreaStraightDownIsTheBoxScaled) {
  // Straight down, the top face is parallel to the image: 0.3 m x 0.2 m at 433.9 px/m is
  // 0.06 * 433.9^2 = 11296 px^2. On top of that the face keeps up to about a pixel of the two
  // sides that face the camera (the lifted outline is filled to every pixel it reaches): some
  // 0.5 px * (130 + 87) px = 110 px^2, 1 %.
  const auto camera = rig(0.0);
  const sim::Box box{Vector2d(1.2, 0.9), Vector2d(0.3, 0.2), 0.0};
  const auto blobs = blobs_in(render(camera, world_of({box})), camera);
  ASSERT_EQ(blobs.size(), 1u);
  const double px_per_m = camera.intrinsics().fx / (kCamera - kHeight);
  EXPECT_NEAR(px_per_m, 433.9, 0.1);
  const double expected = 0.3 * 0.2 * px_per_m * px_per_m;
  EXPECT_GT(blobs[0].area_px, 0.99 * expected);
  EXPECT_LT(blobs[0].area_px, 1.02 * expected);
}

// A label image of the straight-down rig, and classes of (almost) no height, so that a blob's top
// face is the whole blob: these tests are about pixels.
struct Pixels {
  calibration::CameraModel camera = rig(0.0);
  cv::Mat labels = cv::Mat::zeros(480, 640, CV_8UC1);
  ObstacleParams params;
  Pixels() { params.classes[0].height = 1e-6; }
  void block(int x, int y, int w, int h) { labels(cv::Rect(x, y, w, h)).setTo(1); }
  std::vector<ObstacleBlob> blobs() const { return find_obstacles(labels, {}, camera, params); }
};

TEST(Obstacles, OutlinesRunOnThePixelsEdgesAndMinAreaDropsSmallBlobs) {
  Pixels s;
  s.params.open_px = 0;
  s.params.close_px = 0;
  s.params.min_area_px = 30;
  s.block(100, 200, 10, 10);  // 100 px^2
  s.block(300, 100, 4, 4);    // 16 px^2 < 30: dropped
  s.block(400, 300, 1, 1);    // a single pixel: 1 px^2
  s.block(500, 50, 8, 1);     // a line of pixels: 8 px^2
  auto blobs = s.blobs();
  ASSERT_EQ(blobs.size(), 1u);
  // Pixels 100..109 span 99.5..109.5 (OpenCV: pixel centres at integers).
  EXPECT_DOUBLE_EQ(blobs[0].area_px, 100.0);
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const Vector2d& p : blobs[0].outline_px) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  EXPECT_DOUBLE_EQ(xmin, 99.5);
  EXPECT_DOUBLE_EQ(xmax, 109.5);
  EXPECT_DOUBLE_EQ(ymin, 199.5);
  EXPECT_DOUBLE_EQ(ymax, 209.5);
  s.params.min_area_px = 0;
  blobs = s.blobs();
  ASSERT_EQ(blobs.size(), 4u);
  std::vector<double> areas;
  for (const auto& b : blobs) areas.push_back(b.area_px);
  std::sort(areas.begin(), areas.end());
  EXPECT_EQ(areas, (std::vector<double>{1.0, 8.0, 16.0, 100.0}));
}

TEST(Obstacles, OpeningRemovesSpecksAndClosingBridgesGaps) {
  Pixels s;
  s.params.min_area_px = 0;
  s.block(100, 100, 20, 20);
  s.block(122, 100, 20, 20);  // 2 px gap
  s.block(300, 300, 2, 2);    // a speck
  s.params.open_px = 0;
  s.params.close_px = 0;
  EXPECT_EQ(s.blobs().size(), 3u);
  s.params.open_px = 1;  // a 3 x 3 cross does not fit in the 2 x 2 speck
  EXPECT_EQ(s.blobs().size(), 2u);
  s.params.close_px = 2;  // the 5 x 5 disc spans the gap
  const auto blobs = s.blobs();
  ASSERT_EQ(blobs.size(), 1u);
  // The two blocks and most of the gap: 42 x 20 = 840 px^2 bar the corners that the opening cuts
  // and the notches the closing leaves where they meet the gap (12 px in all); the blocks alone
  // are 800.
  EXPECT_GT(blobs[0].area_px, 840 - 15);
  EXPECT_LE(blobs[0].area_px, 840);
}

TEST(Obstacles, MaskCylinderRemovesARedRobot) {
  const auto camera = rig(0.3);
  const sim::Box box{Vector2d(1.35, 1.25), Vector2d(0.3, 0.2), 0.4};
  sim::RobotState robot = robot_at(0.8, 1.1, 0.5);
  robot.look.colour = {40, 40, 200};
  const cv::Mat frame = render(camera, world_of({box}), {robot});
  EXPECT_GE(blobs_in(frame, camera).size(), 2u);  // the box and the robot (more if its ring splits)
  cv::Mat ignore;
  mask_cylinder(ignore, camera, robot.pose.position(), robot.radius, robot.look.height);
  ASSERT_EQ(ignore.type(), CV_8UC1);
  ASSERT_EQ(ignore.size(), frame.size());
  const auto blobs = blobs_in(frame, camera, ignore);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_LT(outline_error(blobs[0].outline_floor, box), 0.01);  // the box is untouched
  // Only the body and its margin: a floor point 3 cm off the base (about 12 px) stays.
  const Vector2d off = robot.pose.position() + Vector2d(0.13, 0.0);
  const Vector2d px = *camera.project(Vector3d(off.x(), off.y(), 0.0));
  EXPECT_EQ(ignore.at<std::uint8_t>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x()))), 0);
}

TEST(Obstacles, MaskFloorPolygonRemovesAFlatPatch) {
  const auto camera = rig(0.3);
  const sim::Box patch{Vector2d(0.9, 1.2), Vector2d(0.12, 0.12), 0.3};
  sim::World world = world_of({patch});
  world.obstacle_looks.push_back({0.002, {40, 40, 200}});  // red, 2 mm thick: flat on the floor
  const cv::Mat frame = render(camera, world);
  EXPECT_EQ(blobs_in(frame, camera).size(), 1u);
  cv::Mat ignore;
  mask_floor_polygon(ignore, camera, sim::outline(patch));
  EXPECT_EQ(blobs_in(frame, camera, ignore).size(), 0u);
}

TEST(Obstacles, RejectsImagesOfTheWrongSize) {
  const auto camera = rig(0.0);
  const ObstacleParams p;
  EXPECT_THROW(find_obstacles(cv::Mat::zeros(240, 320, CV_8UC1), {}, camera, p), std::invalid_argument);
  EXPECT_THROW(find_obstacles(cv::Mat::zeros(480, 640, CV_8UC1), cv::Mat::zeros(480, 320, CV_8UC1), camera, p),
               std::invalid_argument);
  cv::Mat wrong = cv::Mat::zeros(10, 10, CV_8UC1);
  EXPECT_THROW(mask_cylinder(wrong, camera, Vector2d(1, 1), 0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(classify_colours(cv::Mat::zeros(10, 10, CV_8UC1), p.classes), std::invalid_argument);
}

TEST(Obstacles, ValidateNamesTheKey) {
  auto with = [](const std::function<void(ObstacleParams&)>& change) {
    return key_of([&] {
      ObstacleParams p;
      p.classes.push_back(ColourClass{});
      change(p);
      validate(p);
    });
  };
  EXPECT_EQ(with([](ObstacleParams&) {}), "(no error)");
  EXPECT_EQ(with([](ObstacleParams& p) { p.classes[0].height = 0.0; }), "obstacles.classes[0].height");
  EXPECT_EQ(with([](ObstacleParams& p) { p.classes[1].height = std::nan(""); }), "obstacles.classes[1].height");
  EXPECT_EQ(with([](ObstacleParams& p) { p.classes[1].name.clear(); }), "obstacles.classes[1].name");
  EXPECT_EQ(with([](ObstacleParams& p) { p.classes[1].hsv_min[0] = 181; }), "obstacles.classes[1].hsv_min");
  EXPECT_EQ(with([](ObstacleParams& p) { p.classes[0].hsv_max[2] = 256; }), "obstacles.classes[0].hsv_max");
  EXPECT_EQ(with([](ObstacleParams& p) {
              p.classes[0].hsv_min[1] = 200;
              p.classes[0].hsv_max[1] = 100;
            }),
            "obstacles.classes[0].hsv_max");
  EXPECT_EQ(with([](ObstacleParams& p) { p.classes.resize(256); }), "obstacles.classes");
  EXPECT_EQ(with([](ObstacleParams& p) { p.open_px = -1; }), "obstacles.open_px");
  EXPECT_EQ(with([](ObstacleParams& p) { p.close_px = 1000; }), "obstacles.close_px");
  EXPECT_EQ(with([](ObstacleParams& p) { p.min_area_px = -1.0; }), "obstacles.min_area_px");
  EXPECT_EQ(key_of([] {
              classify_colours(cv::Mat::zeros(2, 2, CV_8UC3), {ColourClass{"red", -1.0}});
            }),
            "obstacles.classes[0].height");
}

// ---------------------------------------------------------------------------------------------
// 4. The grid.

TEST(Obstacles, GridMarksTheBoxFootprintWithinMillimetres) {
  // A box seen from a tilted camera, its sides toward the camera in view, its edges off the cells'
  // lattice: the cells whose centres lie more than 3 mm inside the footprint are occupied and those
  // more than 3 mm outside it free, on every side (measured: 1.7 mm at worst; the grid that marked
  // every cell an outline touched could not pass this).
  const auto camera = rig(0.3);
  const sim::Box box{Vector2d(1.353, 1.247), Vector2d(0.3, 0.2), 0.3};  // off the cells' lattice
  const GridParams gp{0.01, 0.0, 0.0, 2.0, 2.0};
  const core::OccupancyGrid grid = obstacle_grid(blobs_in(render(camera, world_of({box})), camera), gp);
  ASSERT_EQ(grid.width, 200);
  ASSERT_EQ(grid.height, 200);
  int occupied = 0;
  double worst_out = -1.0, worst_in = 1.0;  // m: the farthest occupied centre outside, free inside
  for (int r = 0; r < grid.height; ++r) {
    for (int c = 0; c < grid.width; ++c) {
      const double d = sim::signed_distance(box, grid.corner(c, r) + Vector2d(0.005, 0.005));
      if (grid.occupied(c, r)) {
        ++occupied;
        worst_out = std::max(worst_out, d);
      } else {
        worst_in = std::min(worst_in, d);
      }
    }
  }
  EXPECT_LE(worst_out, 0.003);
  EXPECT_GE(worst_in, -0.003);
  EXPECT_NEAR(occupied, 600, 40);  // 0.3 x 0.2 m
}

TEST(Obstacles, GridCellsAreOccupiedWhenTheirCentreIsInside) {
  // The triangle x >= 0.04, y >= 0.04, x + y <= 0.32 on 0.1 m cells: the centre of cell (c, r),
  // (0.1 c + 0.05, 0.1 r + 0.05), is inside it when c + r <= 2. Cells (2, 1) and (1, 2) hold a
  // corner of it (their lower-left corners have x + y = 0.3) but not their centres: an unbiased
  // grid leaves them free, as it leaves the cells of the outline's other side occupied.
  ObstacleBlob blob;
  blob.outline_floor = {{0.04, 0.04}, {0.28, 0.04}, {0.04, 0.28}};
  const core::OccupancyGrid grid = obstacle_grid({blob}, GridParams{0.1, 0.0, 0.0, 0.5, 0.5});
  ASSERT_EQ(grid.width, 5);
  ASSERT_EQ(grid.height, 5);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) EXPECT_EQ(grid.occupied(c, r), c + r <= 2) << "cell " << c << ", " << r;
  // Either winding, and a concave outline (an L: its notch's centres stay free).
  blob.outline_floor = {{0.04, 0.28}, {0.28, 0.04}, {0.04, 0.04}};
  EXPECT_EQ(obstacle_grid({blob}, GridParams{0.1, 0.0, 0.0, 0.5, 0.5}).cells, grid.cells);
  blob.outline_floor = {{0.02, 0.02}, {0.48, 0.02}, {0.48, 0.18}, {0.18, 0.18}, {0.18, 0.48}, {0.02, 0.48}};
  const core::OccupancyGrid l = obstacle_grid({blob}, GridParams{0.1, 0.0, 0.0, 0.5, 0.5});
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) EXPECT_EQ(l.occupied(c, r), c <= 1 || r <= 1) << "cell " << c << ", " << r;
}

TEST(Obstacles, GridCoversTheGridParamsExtent) {
  // 3 m / 0.01 = 300 columns, 2.5 m / 0.01 = 250 rows, origin at (xmin, ymin); a partial last
  // cell counts: 0.1 / 0.03 = 3.33 -> 4.
  core::OccupancyGrid g = obstacle_grid({}, GridParams{0.01, -1.0, 0.5, 2.0, 3.0});
  EXPECT_EQ(g.width, 300);
  EXPECT_EQ(g.height, 250);
  EXPECT_DOUBLE_EQ(g.origin_x, -1.0);
  EXPECT_DOUBLE_EQ(g.origin_y, 0.5);
  EXPECT_EQ(std::count(g.cells.begin(), g.cells.end(), 1), 0);
  g = obstacle_grid({}, GridParams{0.03, 0.0, 0.0, 0.1, 0.1});
  EXPECT_EQ(g.width, 4);
  // A blob reaching off the grid marks the cells inside it only: [-1, 0.045] x [0.045, 0.055]
  // covers columns 0 and 1 (0.045 / 0.03 = 1.5) of row 1 (0.045 .. 0.055 / 0.03 = 1.5 .. 1.83).
  ObstacleBlob strip;
  strip.outline_floor = {{-1.0, 0.045}, {0.045, 0.045}, {0.045, 0.055}, {-1.0, 0.055}};
  g = obstacle_grid({strip}, GridParams{0.03, 0.0, 0.0, 0.1, 0.1});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(g.occupied(c, r), r == 1 && c <= 1) << "cell " << c << ", " << r;
}

TEST(Obstacles, GridAddDiscMarksTheCellsWhoseCentreIsWithinTheRadius) {
  core::OccupancyGrid grid = core::make_grid(0.0, 0.0, 0.02, 50, 50);
  const Vector2d centre(0.503, 0.471);
  const double radius = 0.13;
  add_disc(grid, centre, radius);
  int marked = 0;
  for (int r = 0; r < grid.height; ++r) {
    for (int c = 0; c < grid.width; ++c) {
      const double d = (grid.corner(c, r) + Vector2d(0.01, 0.01) - centre).norm();
      EXPECT_EQ(grid.occupied(c, r), d <= radius) << c << ", " << r;
      marked += grid.occupied(c, r);
    }
  }
  // pi 0.13^2 / 0.02^2 = 133 cells' worth of area: the centre rule neither adds a rim nor loses one.
  EXPECT_NEAR(marked, 133, 8);
  // Partly off the grid: the part inside is marked, nothing fails.
  core::OccupancyGrid edge = core::make_grid(0.0, 0.0, 0.02, 10, 10);
  add_disc(edge, Vector2d(-0.05, 0.1), 0.065);  // reaches x = 0.015, past column 0's centre at 0.01
  for (int r = 0; r < 10; ++r)
    for (int c = 1; c < 10; ++c) EXPECT_FALSE(edge.occupied(c, r));
  EXPECT_TRUE(edge.occupied(0, 5));
  // A disc smaller than a cell marks the cell whose centre it holds, and none when it holds none.
  core::OccupancyGrid point = core::make_grid(0.0, 0.0, 0.02, 10, 10);
  add_disc(point, Vector2d(0.051, 0.069), 0.005);
  EXPECT_EQ(std::count(point.cells.begin(), point.cells.end(), 1), 1);
  EXPECT_TRUE(point.occupied(2, 3));
  add_disc(point, Vector2d(0.16, 0.16), 0.005);
  EXPECT_EQ(std::count(point.cells.begin(), point.cells.end(), 1), 1);
  EXPECT_THROW(add_disc(point, Vector2d(0.05, 0.07), -0.1), std::invalid_argument);
}

TEST(Obstacles, GridValidateNamesTheKey) {
  auto with = [](const std::function<void(GridParams&)>& change) {
    return key_of([&] {
      GridParams p;
      change(p);
      validate(p);
    });
  };
  EXPECT_EQ(with([](GridParams&) {}), "(no error)");
  EXPECT_EQ(with([](GridParams& p) { p.resolution = 0.0; }), "grid.resolution");
  EXPECT_EQ(with([](GridParams& p) { p.resolution = 1e-6; }), "grid.resolution");  // 5e6 x 5e6 cells
  EXPECT_EQ(with([](GridParams& p) { p.ymin = std::numeric_limits<double>::infinity(); }), "grid.ymin");
  EXPECT_EQ(with([](GridParams& p) { p.xmax = p.xmin; }), "grid.xmax");
  EXPECT_EQ(with([](GridParams& p) { p.ymax = -1.0; }), "grid.ymax");
}

}  // namespace
}  // namespace smbc::vision
