// Tests of the synthetic overhead camera (sim/src/renderer.cpp):
//   1. determinism: the same (seed, frame) gives the same image, another frame another noise
//      pattern, and without noise the frame index does not matter;
//   2. geometry: what a pixel shows is what the camera model projects there (obstacle tops, the
//      floor, the tag's cells in the family's layout);
//   3. tag_corners(): libapriltag's order on the floor (bottom-left, bottom-right, top-right,
//      top-left of the pattern, "top" toward the heading plus TagSpec::yaw), counter-clockwise,
//      the edge equal to TagSpec::size, at the robot's height; and the detector agrees;
//   4. validate_tag_fits() and validate(RenderParams);
//   5. the image effects: motion blur smears a moving robot backwards along its path, a barrel
//      lens bends straight lines (and leaves lines through the centre straight), JPEG changes
//      pixels, defocus lowers the largest gradient.
// Scenes are small (640x480, camera 1.5 m over the floor, 1 m is about 390 px on the floor) and
// clean (no noise, gradient, vignetting or floor grid) unless a test needs otherwise.
#include "smbc/sim/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "smbc/calibration/tag_family.hpp"
#include "smbc/core/polygon.hpp"
#include "smbc/calibration/tag_detector.hpp"

namespace smbc::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

struct RigOptions {
  int width = 640;
  int height_px = 480;
  double height = 1.5;  // m
  double hfov = 1.0;    // rad: fx = 320 / tan(0.5) = 586 px
  Vector2d target = Vector2d(1.0, 1.0);
  std::vector<double> distortion = std::vector<double>(5, 0.0);
};

calibration::CameraModel overhead(const RigOptions& o = {}) {
  calibration::OverheadRig rig;
  rig.height = o.height;
  rig.hfov = o.hfov;
  rig.width = o.width;
  rig.height_px = o.height_px;
  rig.target = o.target;
  rig.distortion = o.distortion;
  return calibration::CameraModel::from_rig(rig);
}

// No noise, no lighting gradient, no vignetting, no floor grid: pixels show the scene's colours.
RenderParams clean() {
  RenderParams p;
  p.noise_std = 0.0;
  p.light_gradient = 0.0;
  p.vignetting = 0.0;
  p.grid_spacing = 0.0;
  return p;
}

World empty_world() {
  World w;
  w.arena = {0.0, 0.0, 2.0, 2.0, false};
  return w;
}

RobotState robot_at(double x, double y, double yaw, int id = 0) {
  RobotState r;
  r.pose = {x, y, yaw};
  r.radius = 0.1;
  r.look.tag.id = id;
  return r;
}

std::array<Vector3d, 4> floor_corners(const sim::RobotState& r) { return tag_corners(r); }

// The pixel nearest to the projection of p (BGR), or nullopt outside the image.
std::optional<cv::Vec3b> pixel_at(const cv::Mat& img, const calibration::CameraModel& cam, const Vector3d& p) {
  const auto px = cam.project(p);
  if (!px) return std::nullopt;
  const int u = static_cast<int>(std::lround(px->x())), v = static_cast<int>(std::lround(px->y()));
  if (u < 0 || v < 0 || u >= img.cols || v >= img.rows) return std::nullopt;
  return img.at<cv::Vec3b>(v, u);
}

double max_channel_diff(const cv::Vec3b& a, const Bgr& b) {
  double d = 0.0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a[c] - b[c]));
  return d;
}

double grey(const cv::Vec3b& p) { return (p[0] + p[1] + p[2]) / 3.0; }

// Number of pixels where two images of the same size and type differ.
int differing_pixels(const cv::Mat& a, const cv::Mat& b) {
  EXPECT_EQ(a.size(), b.size());
  EXPECT_EQ(a.type(), b.type());
  int n = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x)
      if (a.at<cv::Vec3b>(y, x) != b.at<cv::Vec3b>(y, x)) ++n;
  return n;
}

// Twice the signed area of the corners in the floor's x/y: positive when counter-clockwise.
double signed_area2(const std::array<Vector3d, 4>& c) {
  std::array<Vector2d, 4> xy;
  for (int i = 0; i < 4; ++i) xy[i] = c[i].head<2>();
  return core::signed_area2(xy);
}

// A scene with a bit of everything: an obstacle and two robots.
struct Scene {
  World world = empty_world();
  std::vector<RobotState> robots;
  Scene() {
    world.obstacles.push_back(Box{Vector2d(0.6, 1.2), Vector2d(0.2, 0.2), 0.3});
    world.obstacle_looks.push_back(ObstacleLook{});
    robots.push_back(robot_at(1.2, 0.9, 0.4, 3));
    robots.push_back(robot_at(0.8, 0.7, -1.0, 5));
  }
};

// ---------------------------------------------------------------------------------------------
// 1. Determinism.

TEST(RendererDeterminism, SameSeedAndFrameGiveTheSameImage) {
  const auto cam = overhead();
  RenderParams p;  // defaults: noise 2 grey levels, gradient, vignetting, grid
  p.seed = 11;
  const Renderer a(cam, p), b(cam, p);
  const Scene s;
  const cv::Mat fa = a.render(s.world, 0.5, s.robots, 5);
  const cv::Mat fb = b.render(s.world, 0.5, s.robots, 5);
  const cv::Mat fa2 = a.render(s.world, 0.5, s.robots, 5);  // and the same renderer again
  ASSERT_EQ(fa.type(), CV_8UC3);
  ASSERT_EQ(fa.cols, 640);
  ASSERT_EQ(fa.rows, 480);
  EXPECT_EQ(differing_pixels(fa, fb), 0);
  EXPECT_EQ(differing_pixels(fa, fa2), 0);
}

TEST(RendererDeterminism, AnotherFrameIndexGivesAnotherNoisePattern) {
  const auto cam = overhead();
  RenderParams p = clean();
  p.noise_std = 2.0;
  const Renderer noisy(cam, p);
  const Renderer quiet(cam, clean());
  const Scene s;
  const cv::Mat truth = quiet.render(s.world, 0.0, s.robots, 0);
  const cv::Mat f5 = noisy.render(s.world, 0.0, s.robots, 5);
  const cv::Mat f6 = noisy.render(s.world, 0.0, s.robots, 6);
  // Different noise: most pixels differ (two independent N(0, 2) draws round to the same value
  // about 20 % of the time per channel, so a pixel's three channels all agree in under 1 %).
  EXPECT_GT(differing_pixels(f5, f6), f5.rows * f5.cols / 2);
  // The noise is zero-mean with the asked standard deviation, around the clean image (the floor
  // and the robots are far from 0 and 255: no clipping except on the tags' black and white).
  for (const cv::Mat* f : {&f5, &f6}) {
    double sum = 0.0, sum2 = 0.0;
    long n = 0;
    for (int y = 0; y < f->rows; ++y) {
      for (int x = 0; x < f->cols; ++x) {
        const cv::Vec3b t = truth.at<cv::Vec3b>(y, x), v = f->at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c) {
          if (t[c] < 20 || t[c] > 235) continue;
          const double d = v[c] - t[c];
          sum += d;
          sum2 += d * d;
          ++n;
        }
      }
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.1);
    EXPECT_NEAR(sd, 2.0, 0.2);
  }
  // Ten consecutive frames: ten different patterns.
  std::vector<cv::Mat> frames;
  for (std::uint64_t k = 0; k < 10; ++k) frames.push_back(noisy.render(s.world, 0.0, s.robots, k));
  for (std::size_t i = 0; i < frames.size(); ++i)
    for (std::size_t j = i + 1; j < frames.size(); ++j)
      EXPECT_GT(differing_pixels(frames[i], frames[j]), 1000) << "frames " << i << " and " << j;
}

TEST(RendererDeterminism, AnotherSeedGivesAnotherNoisePattern) {
  const auto cam = overhead();
  RenderParams p = clean();
  p.noise_std = 2.0;
  RenderParams q = p;
  q.seed = p.seed + 1;
  const Scene s;
  const cv::Mat a = Renderer(cam, p).render(s.world, 0.0, s.robots, 3);
  const cv::Mat b = Renderer(cam, q).render(s.world, 0.0, s.robots, 3);
  EXPECT_GT(differing_pixels(a, b), a.rows * a.cols / 2);
}

TEST(RendererDeterminism, WithoutNoiseTheFrameIndexDoesNotMatter) {
  const auto cam = overhead();
  RenderParams p;
  p.noise_std = 0.0;  // gradient, vignetting and grid stay on
  p.distractors = 20;
  const Renderer r(cam, p);
  const Scene s;
  const cv::Mat f5 = r.render(s.world, 0.0, s.robots, 5);
  const cv::Mat f6 = r.render(s.world, 0.0, s.robots, 6);
  const cv::Mat f1000 = r.render(s.world, 0.0, s.robots, 1000);
  EXPECT_EQ(differing_pixels(f5, f6), 0);
  EXPECT_EQ(differing_pixels(f5, f1000), 0);
}

// ---------------------------------------------------------------------------------------------
// 2. Geometry: pixels show what the camera model projects there.

TEST(RendererGeometry, ObstacleTopIsRedAndFarFloorIsFloorColour) {
  const auto cam = overhead();
  const RenderParams p = clean();
  const Renderer r(cam, p);
  World w = empty_world();
  ObstacleLook red;  // default: 0.15 m high, rgb (200, 40, 40)
  w.obstacles.push_back(Box{Vector2d(0.5, 1.3), Vector2d(0.2, 0.2), 0.0});
  w.obstacle_looks.push_back(red);
  w.obstacles.push_back(Circle{Vector2d(1.5, 0.7), 0.1});
  ObstacleLook tall{0.4, {200, 60, 30}};  // blue, 0.4 m
  w.obstacle_looks.push_back(tall);
  const std::vector<RobotState> robots{robot_at(1.3, 1.3, 0.0)};
  const cv::Mat img = r.render(w, 0.0, robots, 0);

  // The top's centre, at the top's height: exactly the obstacle's colour.
  const auto top = pixel_at(img, cam, Vector3d(0.5, 1.3, red.height));
  ASSERT_TRUE(top);
  EXPECT_LE(max_channel_diff(*top, red.colour), 2.0) << *top;
  const auto top2 = pixel_at(img, cam, Vector3d(1.5, 0.7, tall.height));
  ASSERT_TRUE(top2);
  EXPECT_LE(max_channel_diff(*top2, tall.colour), 2.0) << *top2;
  // The tall cylinder's top is drawn where its top is, not where its base is: its top's centre
  // projects 0.4 / (1.5 - 0.4) of the way further out than its base's (from the image centre);
  // the base centre is hidden under the top, but a floor point just outside the base on the side
  // away from the camera is covered by the cylinder's top too.
  const auto behind = pixel_at(img, cam, Vector3d(1.5 + 0.1 + 0.02, 0.7 - 0.02, 0.0));
  ASSERT_TRUE(behind);
  EXPECT_GT(max_channel_diff(*behind, p.floor_colour), 40.0) << *behind;

  // A floor point far from everything: the floor colour.
  for (const Vector3d& f : {Vector3d(1.6, 1.6, 0.0), Vector3d(0.4, 0.6, 0.0), Vector3d(1.0, 0.45, 0.0)}) {
    const auto floor = pixel_at(img, cam, f);
    ASSERT_TRUE(floor) << f.transpose();
    EXPECT_LE(max_channel_diff(*floor, p.floor_colour), 1.0) << f.transpose() << ": " << *floor;
  }
  // The robot's body, between its tag's quiet border and its rim: the body colour.
  const auto body = pixel_at(img, cam, Vector3d(1.3 + 0.0, 1.3 + 0.085, robots[0].look.height));
  ASSERT_TRUE(body);
  EXPECT_LE(max_channel_diff(*body, robots[0].look.colour), 2.0) << *body;
}

TEST(RendererGeometry, APolygonCoversItsTrueAreaAndNoMore) {
  // A box 1 mm high (no side shows) under a straight-down camera: summed over the image, each
  // pixel's share of red (from its blue channel, between the floor's and the box's) is the area of
  // its projected top within 0.4 %. cv::fillPoly's anti-aliasing alone would draw every edge 0.7
  // canvas px (0.35 px) out: 1.5 % too much for this 117 x 78 px box.
  const auto cam = overhead();
  const RenderParams p = clean();
  const Renderer r(cam, p);
  World w = empty_world();
  const ObstacleLook flat{0.001, {40, 40, 200}};
  for (const double yaw : {0.0, 0.4}) {
    w.obstacles = {Box{Vector2d(0.93, 1.04), Vector2d(0.3, 0.2), yaw}};
    w.obstacle_looks = {flat};
    const cv::Mat img = r.render(w, 0.0, {}, 0);
    double covered = 0.0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x)
        covered += (p.floor_colour[0] - img.at<cv::Vec3b>(y, x)[0]) / (p.floor_colour[0] - flat.colour[0]);
    std::vector<Vector2d> px;
    for (const Vector2d& c : outline(std::get<Box>(w.obstacles[0])))
      px.push_back(*cam.project(Vector3d(c.x(), c.y(), flat.height)));
    const double area = 0.5 * std::abs(core::signed_area2(px));
    EXPECT_NEAR(covered / area, 1.0, 0.004) << "yaw " << yaw << ": " << covered << " px for " << area;
  }
}

TEST(RendererGeometry, TagCornerRegionsAreBlackInsideAndWhiteOutside) {
  const auto cam = overhead();
  const Renderer r(cam, clean());
  const World w = empty_world();
  for (const double yaw : {0.0, kPi / 2.0, 0.7, -2.5}) {
    SCOPED_TRACE("yaw " + std::to_string(yaw));
    const std::vector<RobotState> robots{robot_at(1.1, 0.9, yaw)};
    const cv::Mat img = r.render(w, 0.0, robots, 0);
    const auto c = floor_corners(robots[0]);
    const Vector3d centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);
    for (int k = 0; k < 4; ++k) {
      // 15 % of the way from the corner to the centre along the diagonal: 6 mm into the 10 mm
      // black border cell (about 2.5 px); the same distance outside: the white quiet zone.
      const auto in = pixel_at(img, cam, c[k] + 0.15 * (centre - c[k]));
      const auto out = pixel_at(img, cam, c[k] - 0.15 * (centre - c[k]));
      ASSERT_TRUE(in && out);
      EXPECT_LT(grey(*in), 40.0) << "corner " << k << " inside: " << *in;
      EXPECT_GT(grey(*out), 215.0) << "corner " << k << " outside: " << *out;
    }
  }
}

// Every cell of the pattern, located from the corners (p3 top-left, p2 top-right, p0
// bottom-left), shows the family's layout: this checks the corner order and the orientation of
// the drawn pattern together, for families whose border sits at different cells.
TEST(RendererGeometry, TagCellsFollowTheFamilyLayout) {
  const auto cam = overhead();
  const Renderer r(cam, clean());
  const World w = empty_world();
  struct Case {
    std::string family;
    int id;
    double size, yaw, tag_yaw, radius;
  };
  const std::vector<Case> cases{{"tag36h11", 0, 0.08, 0.0, 0.0, 0.1},
                                {"tag36h11", 7, 0.08, kPi / 2.0, 0.0, 0.1},
                                {"tag36h11", 21, 0.08, 2.2, 0.6, 0.1},
                                {"tagStandard41h12", 4, 0.09, -0.9, 0.0, 0.16},
                                {"tag16h5", 3, 0.08, 1.0, -kPi / 2.0, 0.12}};
  for (const Case& k : cases) {
    SCOPED_TRACE(k.family + " id " + std::to_string(k.id) + " yaw " + std::to_string(k.yaw));
    RobotState rs = robot_at(1.0, 1.0, k.yaw, k.id);
    rs.look.tag.family = k.family;
    rs.look.tag.size = k.size;
    rs.look.tag.yaw = k.tag_yaw;
    rs.radius = k.radius;
    const std::vector<RobotState> robots{rs};
    const cv::Mat img = r.render(w, 0.0, robots, 0);
    const auto t = calibration::tag_image(k.family, k.id);
    const auto c = floor_corners(rs);
    const double b = (t.total_width - t.width_at_border) / 2.0;  // cells outside the border square
    int wrong = 0;
    for (int row = 0; row < t.total_width; ++row) {
      for (int col = 0; col < t.total_width; ++col) {
        const double fx = (col - b + 0.5) / t.width_at_border, fy = (row - b + 0.5) / t.width_at_border;
        const Vector3d p = c[3] + fx * (c[2] - c[3]) + fy * (c[0] - c[3]);
        const auto px = pixel_at(img, cam, p);
        ASSERT_TRUE(px);
        const bool white = grey(*px) > 128.0;
        if (white != (t.at(row, col) != 0)) ++wrong;
      }
    }
    EXPECT_EQ(wrong, 0) << "cells that do not match the family's layout";
  }
}

// ---------------------------------------------------------------------------------------------
// 3. tag_corners(): order, size, orientation.

TEST(TagCorners, YawZeroOrderOnTheFloor) {
  // At yaw 0 the pattern's top row faces +x (the heading); seen from above (x right, y up), its
  // left side is +y. Size 0.08 m, centre (1, 2):
  //   p0 bottom-left  = (1 - 0.04, 2 + 0.04)      p1 bottom-right = (1 - 0.04, 2 - 0.04)
  //   p2 top-right    = (1 + 0.04, 2 - 0.04)      p3 top-left     = (1 + 0.04, 2 + 0.04)
  const RobotState r = robot_at(1.0, 2.0, 0.0);
  const auto c = floor_corners(r);
  const Vector3d expected[4] = {{0.96, 2.04, 0.08}, {0.96, 1.96, 0.08}, {1.04, 1.96, 0.08}, {1.04, 2.04, 0.08}};
  for (int k = 0; k < 4; ++k) EXPECT_LT((c[k] - expected[k]).norm(), 1e-12) << k << ": " << c[k].transpose();
  EXPECT_NEAR((c[1] - c[0]).norm(), 0.08, 1e-12);
  EXPECT_GT(signed_area2(c), 0.0);  // counter-clockwise on the floor
  EXPECT_NEAR(signed_area2(c), 2.0 * 0.08 * 0.08, 1e-12);
}

TEST(TagCorners, YawHalfPiOrderOnTheFloor) {
  // At yaw pi/2 the top row faces +y and the pattern's left side is -x:
  //   p0 = (1 - 0.04, 2 - 0.04), p1 = (1 + 0.04, 2 - 0.04), p2 = (1 + 0.04, 2 + 0.04), p3 = (1 - 0.04, 2 + 0.04)
  const RobotState r = robot_at(1.0, 2.0, kPi / 2.0);
  const auto c = floor_corners(r);
  const Vector3d expected[4] = {{0.96, 1.96, 0.08}, {1.04, 1.96, 0.08}, {1.04, 2.04, 0.08}, {0.96, 2.04, 0.08}};
  for (int k = 0; k < 4; ++k) EXPECT_LT((c[k] - expected[k]).norm(), 1e-12) << k << ": " << c[k].transpose();
  EXPECT_NEAR((c[1] - c[0]).norm(), 0.08, 1e-12);
  EXPECT_GT(signed_area2(c), 0.0);
}

TEST(TagCorners, SizeOrientationOffsetAndHeightOnRandomPoses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), ang(-kPi, kPi), sz(0.02, 0.2), off(-0.05, 0.05);
  for (int i = 0; i < 200; ++i) {
    RobotState r = robot_at(pos(rng), pos(rng), ang(rng));
    r.look.tag.size = sz(rng);
    r.look.tag.yaw = ang(rng);
    r.look.tag.offset = Vector2d(off(rng), off(rng));
    r.look.height = 0.05 + 0.1 * (i % 3);
    const auto c = floor_corners(r);
    const double s = r.look.tag.size;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR((c[(k + 1) % 4] - c[k]).norm(), s, 1e-12);  // every edge is the tag's size
      EXPECT_DOUBLE_EQ(c[k].z(), r.look.height);
    }
    EXPECT_NEAR((c[2] - c[0]).norm(), s * std::numbers::sqrt2, 1e-12);
    EXPECT_NEAR(signed_area2(c), 2.0 * s * s, 1e-12);  // counter-clockwise, square
    // The centre is the offset turned by the robot's yaw.
    const Vector3d centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);
    const double cy = std::cos(r.pose.yaw), sy = std::sin(r.pose.yaw);
    const Vector2d o = r.look.tag.offset;
    EXPECT_NEAR(centre.x(), r.pose.x + cy * o.x() - sy * o.y(), 1e-12);
    EXPECT_NEAR(centre.y(), r.pose.y + sy * o.x() + cy * o.y(), 1e-12);
    // The top edge (p3 -> p2) lies toward heading + tag yaw from the centre.
    const Vector2d up = (0.5 * (c[2] + c[3]) - centre).head<2>() / (s / 2.0);
    const double a = r.pose.yaw + r.look.tag.yaw;
    EXPECT_NEAR(up.x(), std::cos(a), 1e-9);
    EXPECT_NEAR(up.y(), std::sin(a), 1e-9);
  }
}

// libapriltag on the rendered frame agrees with tag_corners_px(), corner by corner: the order is
// libapriltag's for every robot and tag yaw, and the image pixel convention matches.
TEST(TagCorners, DetectorFindsTheCornersInTheSameOrder) {
  RigOptions o;
  o.width = 800;
  o.height_px = 600;
  o.hfov = 1.1;
  const auto cam = overhead(o);
  const Renderer r(cam, clean());
  const World w = empty_world();
  std::vector<RobotState> robots;
  const double yaws[] = {0.0, kPi / 2.0, 2.5, -1.2};
  const double tag_yaws[] = {0.0, 0.0, kPi / 4.0, -kPi / 2.0};
  for (int i = 0; i < 4; ++i) {
    RobotState rs = robot_at(0.7 + 0.6 * (i % 2), 0.7 + 0.6 * (i / 2), yaws[i], 10 + i);
    rs.look.tag.yaw = tag_yaws[i];
    robots.push_back(rs);
  }
  const cv::Mat img = r.render(w, 0.0, robots, 0);
  calibration::TagDetectorParams dp;
  dp.quad_decimate = 1.0;
  const calibration::TagDetector det(dp);
  const auto found = det.detect(img);
  ASSERT_EQ(found.size(), robots.size());
  for (const RobotState& rs : robots) {
    const auto it = std::find_if(found.begin(), found.end(), [&](const auto& d) { return d.id == rs.look.tag.id; });
    ASSERT_NE(it, found.end()) << "tag " << rs.look.tag.id;
    const auto truth = r.tag_corners_px(rs);
    for (int k = 0; k < 4; ++k)
      EXPECT_LT((it->corners[k] - truth[k]).norm(), 0.5)
          << "tag " << rs.look.tag.id << " corner " << k << ": detected " << it->corners[k].transpose() << ", truth "
          << truth[k].transpose();
  }
}

TEST(TagCorners, PixelCornersAreTheProjectedFloorCorners) {
  RigOptions o;
  o.distortion = {-0.1, 0.01, 0.0, 0.0, 0.0};
  const auto cam = overhead(o);
  const Renderer r(cam, clean());
  RobotState rs = robot_at(1.3, 0.8, 0.9, 4);
  rs.look.tag.offset = Vector2d(0.01, -0.02);
  const auto px = r.tag_corners_px(rs);
  const auto floor = floor_corners(rs);
  for (int k = 0; k < 4; ++k) {
    const auto p = cam.project(floor[k]);
    ASSERT_TRUE(p);
    EXPECT_LT((px[k] - *p).norm(), 1e-9);
  }
  // In the image (v down) libapriltag's order is counter-clockwise as one looks at the picture:
  // a negative shoelace sum in (u, v).
  EXPECT_LT(core::signed_area2(px), 0.0);
}

// ---------------------------------------------------------------------------------------------
// 4. Validation.

TEST(ValidateTagFits, TagMustFitOnTheBody) {
  // tag36h11: 10 cells across with the pattern's white ring, + 2 quiet cells = 12 cells; the cell
  // is size / 8. A 0.08 m tag: half-diagonal 12 * 0.01 / 2 * sqrt 2 = 0.085 m <= 0.1 m: fits.
  // A 0.15 m tag: 12 * 0.01875 / 2 * sqrt 2 = 0.159 m > 0.1 m: does not.
  RobotLook look;
  look.tag.size = 0.08;
  EXPECT_NO_THROW(validate_tag_fits(look, 0.1, "robots[0].tag"));
  look.tag.size = 0.15;
  try {
    validate_tag_fits(look, 0.1, "robots[0].tag");
    ADD_FAILURE() << "a 0.15 m tag fits on a 0.1 m robot";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robots[0].tag"), std::string::npos) << e.what();
  }
  // The offset counts: 0.08 m fits at the centre (0.085 m), not 2 cm off it (0.105 m).
  look.tag.size = 0.08;
  look.tag.offset = Vector2d(0.02, 0.0);
  EXPECT_THROW(validate_tag_fits(look, 0.1, "robots[0].tag"), std::invalid_argument);
  // Bad sizes, families and ids.
  RobotLook bad;
  bad.tag.size = 0.0;
  EXPECT_THROW(validate_tag_fits(bad, 0.1, "t"), std::invalid_argument);
  bad.tag.size = std::nan("");
  EXPECT_THROW(validate_tag_fits(bad, 0.1, "t"), std::invalid_argument);
  bad = RobotLook{};
  bad.tag.family = "nope";
  EXPECT_THROW(validate_tag_fits(bad, 0.1, "t"), std::invalid_argument);
  bad = RobotLook{};
  bad.tag.id = calibration::tag_family_size("tag36h11");
  EXPECT_THROW(validate_tag_fits(bad, 0.1, "t"), std::invalid_argument);
  bad.tag.id = -1;
  EXPECT_THROW(validate_tag_fits(bad, 0.1, "t"), std::invalid_argument);
}

TEST(ValidateRenderParams, DefaultsAreValid) {
  EXPECT_NO_THROW(validate(RenderParams{}));
  EXPECT_NO_THROW(validate(clean()));
}

TEST(ValidateRenderParams, ErrorsNameTheField) {
  struct Case {
    std::string field;
    std::function<void(RenderParams&)> spoil;
  };
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases{
      {"supersample", [](RenderParams& p) { p.supersample = 0; }},
      {"supersample", [](RenderParams& p) { p.supersample = 5; }},
      {"grid_spacing", [](RenderParams& p) { p.grid_spacing = -0.5; }},
      {"grid_spacing", [&](RenderParams& p) { p.grid_spacing = inf; }},
      {"light_gradient", [](RenderParams& p) { p.light_gradient = 1.0; }},
      {"light_gradient", [&](RenderParams& p) { p.light_gradient = nan; }},
      {"vignetting", [](RenderParams& p) { p.vignetting = -0.1; }},
      {"vignetting", [](RenderParams& p) { p.vignetting = 1.0; }},
      {"noise_std", [](RenderParams& p) { p.noise_std = -1.0; }},
      {"noise_std", [&](RenderParams& p) { p.noise_std = nan; }},
      {"defocus_sigma", [](RenderParams& p) { p.defocus_sigma = -0.1; }},
      {"defocus_sigma", [&](RenderParams& p) { p.defocus_sigma = inf; }},
      {"exposure", [](RenderParams& p) { p.exposure = -0.01; }},
      {"exposure", [](RenderParams& p) { p.exposure = 1.0; }},
      {"motion_samples", [](RenderParams& p) { p.motion_samples = 0; }},
      {"motion_samples", [](RenderParams& p) { p.motion_samples = 33; }},
      {"jpeg_quality", [](RenderParams& p) { p.jpeg_quality = -1; }},
      {"jpeg_quality", [](RenderParams& p) { p.jpeg_quality = 101; }},
      {"distractors", [](RenderParams& p) { p.distractors = -1; }},
      {"distractors", [](RenderParams& p) { p.distractors = 1001; }},
  };
  for (const Case& c : cases) {
    RenderParams p;
    c.spoil(p);
    try {
      validate(p);
      ADD_FAILURE() << "render." << c.field << ": a bad value passes";
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("render." + c.field + ": ", 0), 0u) << m;
    }
    // The renderer checks its parameters too.
    EXPECT_THROW(Renderer(overhead(), p), std::invalid_argument) << c.field;
  }
  // The edges that are allowed.
  RenderParams p;
  p.supersample = 1;
  p.motion_samples = 1;
  p.jpeg_quality = 100;
  p.distractors = 1000;
  p.exposure = 0.0;
  EXPECT_NO_THROW(validate(p));
  p.supersample = 4;
  p.motion_samples = 32;
  p.jpeg_quality = 1;
  EXPECT_NO_THROW(validate(p));
}

// ---------------------------------------------------------------------------------------------
// 5. Image effects.

// Pixels in the box around a robot (1, 1) whose colour is neither the floor's, nor the body's,
// nor the tag's black or white: what a smeared edge is made of.
int intermediate_pixels(const cv::Mat& img, const calibration::CameraModel& cam, const RenderParams& p,
                        const RobotState& r) {
  const auto lo = cam.project(Vector3d(r.pose.x - 0.25, r.pose.y + 0.25, 0.0));
  const auto hi = cam.project(Vector3d(r.pose.x + 0.25, r.pose.y - 0.25, 0.0));
  EXPECT_TRUE(lo && hi);
  int n = 0;
  for (int v = static_cast<int>(lo->y()); v <= static_cast<int>(hi->y()); ++v) {
    for (int u = static_cast<int>(lo->x()); u <= static_cast<int>(hi->x()); ++u) {
      const cv::Vec3b px = img.at<cv::Vec3b>(v, u);
      const double g = grey(px);
      if (max_channel_diff(px, p.floor_colour) > 12.0 && max_channel_diff(px, r.look.colour) > 12.0 && g > 15.0 &&
          g < 240.0)
        ++n;
    }
  }
  return n;
}

TEST(RendererEffects, MotionBlurSmearsAMovingRobotBackwards) {
  const auto cam = overhead();
  const World w = empty_world();
  RobotState moving = robot_at(1.0, 1.0, 0.0);
  moving.velocity = {1.0, 0.0};  // 1 m/s along +x: 5 cm in a 50 ms exposure, about 20 px
  const std::vector<RobotState> robots{moving};
  const RenderParams sharp_p = clean();
  RenderParams blur_p = clean();
  blur_p.exposure = 0.05;
  blur_p.motion_samples = 8;
  const cv::Mat sharp = Renderer(cam, sharp_p).render(w, 1.0, robots, 0);
  const cv::Mat blurred = Renderer(cam, blur_p).render(w, 1.0, robots, 0);
  const int n_sharp = intermediate_pixels(sharp, cam, sharp_p, moving);
  const int n_blur = intermediate_pixels(blurred, cam, blur_p, moving);
  EXPECT_GT(n_blur, 2 * n_sharp) << "sharp " << n_sharp << ", blurred " << n_blur;

  // Behind the robot (x = 0.88, 2 cm behind its rim at 0.9): the robot covered it during 5 of
  // the 8 samples (those at least 20 ms back): darker than the floor. Ahead (x = 1.12): the
  // floor in both, the robot has not been there yet.
  const auto behind_sharp = pixel_at(sharp, cam, Vector3d(0.88, 1.0, 0.0));
  const auto behind_blur = pixel_at(blurred, cam, Vector3d(0.88, 1.0, 0.0));
  const auto ahead_blur = pixel_at(blurred, cam, Vector3d(1.12, 1.0, 0.0));
  ASSERT_TRUE(behind_sharp && behind_blur && ahead_blur);
  EXPECT_LE(max_channel_diff(*behind_sharp, sharp_p.floor_colour), 1.0) << *behind_sharp;
  EXPECT_LT(grey(*behind_blur), grey(*behind_sharp) - 30.0) << *behind_blur;
  EXPECT_LE(max_channel_diff(*ahead_blur, blur_p.floor_colour), 1.0) << *ahead_blur;

  // A robot at rest is not blurred by a long exposure: the same image as without one.
  RobotState still = moving;
  still.velocity = {0.0, 0.0};
  const std::vector<RobotState> still_robots{still};
  EXPECT_EQ(differing_pixels(Renderer(cam, blur_p).render(w, 1.0, still_robots, 0),
                             Renderer(cam, sharp_p).render(w, 1.0, still_robots, 0)),
            0);
}

// Per image column, the centroid row of the red band (weights: redness above the floor's).
struct Band {
  std::vector<double> u, v;
};
Band red_band(const cv::Mat& img, int margin) {
  Band b;
  for (int u = margin; u < img.cols - margin; ++u) {
    double sw = 0.0, sv = 0.0;
    for (int v = 0; v < img.rows; ++v) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      const double redness = p[2] - 0.5 * (p[0] + p[1]) - 7.5;  // the floor (175, 170, 165): 7.5
      if (redness > 3.0) {
        sw += redness;
        sv += redness * v;
      }
    }
    if (sw > 100.0) {
      b.u.push_back(u);
      b.v.push_back(sv / sw);
    }
  }
  return b;
}

// Least-squares line v = a + b u; RMS of the residuals.
double line_fit_rms(const Band& b) {
  const double n = static_cast<double>(b.u.size());
  double su = 0, sv = 0, suu = 0, suv = 0;
  for (std::size_t i = 0; i < b.u.size(); ++i) {
    su += b.u[i];
    sv += b.v[i];
    suu += b.u[i] * b.u[i];
    suv += b.u[i] * b.v[i];
  }
  const double slope = (n * suv - su * sv) / (n * suu - su * su);
  const double icpt = (sv - slope * su) / n;
  double r2 = 0.0;
  for (std::size_t i = 0; i < b.u.size(); ++i) r2 += std::pow(b.v[i] - icpt - slope * b.u[i], 2);
  return std::sqrt(r2 / n);
}

TEST(RendererEffects, BarrelLensBendsAStraightFloorLine) {
  // A 6 m long, 5 cm wide, 2 mm high red strip along x at y = 1.5, 0.5 m off the image centre
  // (about 195 px above it), across the whole view; and one through the centre (y = 1.0).
  auto strip_world = [](double y) {
    World w = empty_world();
    w.obstacles.push_back(Box{Vector2d(1.0, y), Vector2d(6.0, 0.05), 0.0});
    w.obstacle_looks.push_back(ObstacleLook{0.002, {40, 40, 200}});
    return w;
  };
  RigOptions straight_o, barrel_o;
  barrel_o.distortion = {-0.2, 0.0, 0.0, 0.0, 0.0};
  const auto straight_cam = overhead(straight_o);
  const auto barrel_cam = overhead(barrel_o);
  const Renderer straight(straight_cam, clean()), barrel(barrel_cam, clean());

  const World off_centre = strip_world(1.5);
  const Band s = red_band(straight.render(off_centre, 0.0, {}, 0), 8);
  const Band b = red_band(barrel.render(off_centre, 0.0, {}, 0), 8);
  ASSERT_GT(s.u.size(), 500u);
  ASSERT_GT(b.u.size(), 500u);
  const double rms_straight = line_fit_rms(s), rms_barrel = line_fit_rms(b);
  EXPECT_LT(rms_straight, 0.1) << "a straight line without distortion";
  EXPECT_GT(rms_barrel, 1.0) << "the barrel lens does not bend the line";
  // Barrel: the ends are pulled toward the centre more than the middle, so the line bulges away
  // from the centre (upward, v smaller, in its middle).
  const double chord_mid = 0.5 * (b.v.front() + b.v.back());
  const double mid = b.v[b.v.size() / 2];
  EXPECT_LT(mid, chord_mid - 3.0) << "middle " << mid << ", chord " << chord_mid;
  // The band's centre follows the camera model's projection of the strip's centre line.
  int compared = 0;
  for (std::size_t i = 0; i < b.u.size(); i += 20) {
    // Find x on the centre line (top, z = 0.002) that projects onto column b.u[i] (bisection).
    double lo = -3.0, hi = 5.0;
    for (int it = 0; it < 60; ++it) {
      const double mid_x = 0.5 * (lo + hi);
      const auto p = barrel_cam.project(Vector3d(mid_x, 1.5, 0.002));
      if (!p || p->x() < b.u[i])
        lo = mid_x;
      else
        hi = mid_x;
    }
    const auto p = barrel_cam.project(Vector3d(0.5 * (lo + hi), 1.5, 0.002));
    ASSERT_TRUE(p);
    EXPECT_NEAR(b.v[i], p->y(), 0.35) << "column " << b.u[i];
    ++compared;
  }
  EXPECT_GT(compared, 20);

  // A line through the principal point stays straight through a radial lens.
  const World centred = strip_world(1.0);
  const Band c = red_band(barrel.render(centred, 0.0, {}, 0), 8);
  ASSERT_GT(c.u.size(), 500u);
  EXPECT_LT(line_fit_rms(c), 0.1);
}

TEST(RendererEffects, JpegQualityChangesPixels) {
  const auto cam = overhead();
  const Scene s;
  RenderParams q = clean();
  q.jpeg_quality = 30;
  const cv::Mat raw = Renderer(cam, clean()).render(s.world, 0.0, s.robots, 0);
  const cv::Mat jpg = Renderer(cam, q).render(s.world, 0.0, s.robots, 0);
  const cv::Mat jpg2 = Renderer(cam, q).render(s.world, 0.0, s.robots, 0);
  ASSERT_EQ(jpg.type(), CV_8UC3);
  ASSERT_EQ(jpg.size(), raw.size());
  EXPECT_EQ(differing_pixels(jpg, jpg2), 0);  // deterministic
  EXPECT_GT(differing_pixels(raw, jpg), 1000);
  double sum = 0.0, worst = 0.0;
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(raw.at<cv::Vec3b>(y, x)[c] - jpg.at<cv::Vec3b>(y, x)[c]);
        sum += d;
        worst = std::max(worst, d);
      }
  const double mean = sum / (raw.total() * 3.0);
  EXPECT_GT(worst, 10.0);  // artefacts at the tags' edges
  EXPECT_LT(mean, 5.0);    // but the picture is still the picture
}

// Largest absolute difference between horizontal or vertical neighbours, over channels.
double max_gradient(const cv::Mat& img) {
  double g = 0.0;
  for (int y = 0; y + 1 < img.rows; ++y)
    for (int x = 0; x + 1 < img.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        const int p = img.at<cv::Vec3b>(y, x)[c];
        g = std::max({g, std::abs(static_cast<double>(p - img.at<cv::Vec3b>(y, x + 1)[c])),
                      std::abs(static_cast<double>(p - img.at<cv::Vec3b>(y + 1, x)[c]))});
      }
  return g;
}

TEST(RendererEffects, DefocusLowersTheLargestGradient) {
  const auto cam = overhead();
  const Scene s;
  RenderParams d = clean();
  d.defocus_sigma = 2.0;
  const cv::Mat sharp = Renderer(cam, clean()).render(s.world, 0.0, s.robots, 0);
  const cv::Mat soft = Renderer(cam, d).render(s.world, 0.0, s.robots, 0);
  const double gs = max_gradient(sharp), gd = max_gradient(soft);
  // A black-to-white tag edge is about 255 over one or two pixels; through a Gaussian of
  // sigma 2 px the steepest step is 255 / (sqrt(2 pi) 2) = 51 per pixel.
  EXPECT_GT(gs, 120.0);
  EXPECT_LT(gd, 0.5 * gs) << "sharp " << gs << ", defocused " << gd;
  EXPECT_LT(gd, 60.0);
}

TEST(RendererEffects, LightingGradientBrightensToTheRight) {
  const auto cam = overhead();
  RenderParams p = clean();
  p.light_gradient = 0.2;  // gain 0.9 at the left edge, 1.1 at the right
  const cv::Mat img = Renderer(cam, p).render(empty_world(), 0.0, {}, 0);
  const cv::Vec3b left = img.at<cv::Vec3b>(240, 0), right = img.at<cv::Vec3b>(240, 639);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(left[c], 0.9 * p.floor_colour[c], 2.0) << c;
    EXPECT_NEAR(right[c], 1.1 * p.floor_colour[c], 2.0) << c;
  }
  RenderParams v = clean();
  v.vignetting = 0.3;  // 0.7 in the corners, 1 in the centre
  const cv::Mat vig = Renderer(cam, v).render(empty_world(), 0.0, {}, 0);
  EXPECT_NEAR(vig.at<cv::Vec3b>(0, 0)[1], 0.7 * v.floor_colour[1], 2.0);
  EXPECT_NEAR(vig.at<cv::Vec3b>(240, 320)[1], v.floor_colour[1], 2.0);
}

}  // namespace
}  // namespace smbc::sim
