// The photometric corner refinement on tags drawn here by exact area sampling: each image pixel
// is the mean of 16 x 16 point samples of the pattern, so the truth is known to 1/32 px and no
// renderer of the project is involved.
#include "smbc/calibration/tag_refine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "smbc/calibration/tag_detector.hpp"
#include "smbc/core/angle.hpp"
#include "smbc/core/input_error.hpp"

using namespace smbc;
using Eigen::Vector2d;

namespace {

struct DrawnTag {
  cv::Mat gray;
  std::array<Vector2d, 4> corners;  // the black square's, libapriltag's order
};

// A tag36h11 pattern with cells of `cell` px, its centre at `centre`, its top row facing `yaw` from
// the image's -y axis (turned clockwise on the screen), on a white quiet ring of one cell and a
// grey body.
DrawnTag draw_tag(const calibration::TagImage& t, Vector2d centre, double yaw, double cell, int size = 40) {
  constexpr int kS = 16;
  const int w = t.total_width;
  const double c = std::cos(yaw), s = std::sin(yaw);
  // Pattern coordinates (u right, v down, in cells, 0 at the pattern's top-left) to pixels.
  auto to_px = [&](double u, double v) {
    const double a = (u - 0.5 * w) * cell, b = (v - 0.5 * w) * cell;
    return Vector2d(centre.x() + c * a - s * b, centre.y() + s * a + c * b);
  };
  cv::Mat big(size * kS, size * kS, CV_8UC1);
  for (int y = 0; y < big.rows; ++y)
    for (int x = 0; x < big.cols; ++x) {
      const double px = (x + 0.5) / kS - 0.5 - centre.x(), py = (y + 0.5) / kS - 0.5 - centre.y();
      const double u = (c * px + s * py) / cell + 0.5 * w, v = (-s * px + c * py) / cell + 0.5 * w;
      std::uint8_t value = 110;  // the robot's body
      if (u >= -1.0 && v >= -1.0 && u < w + 1.0 && v < w + 1.0) value = 250;
      if (u >= 0.0 && v >= 0.0 && u < w && v < w)
        value = t.at(static_cast<int>(v), static_cast<int>(u)) ? 250 : 20;
      big.at<std::uint8_t>(y, x) = value;
    }
  DrawnTag out;
  cv::resize(big, out.gray, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  const double o = 0.5 * (w - t.width_at_border);
  out.corners = {to_px(o, w - o), to_px(w - o, w - o), to_px(w - o, o), to_px(o, o)};
  return out;
}

// The direction the top row faces, every edge voting (as vision's tag_pose does on the floor; in
// the image, y down, right turns to up by -90 degrees).
double yaw_of(const std::array<Vector2d, 4>& q) {
  const Vector2d up = (q[3] - q[0]) + (q[2] - q[1]), right = (q[1] - q[0]) + (q[2] - q[3]);
  const Vector2d d = up + Vector2d(right.y(), -right.x());
  return std::atan2(d.y(), d.x());
}

double corner_rms(const std::array<Vector2d, 4>& a, const std::array<Vector2d, 4>& b) {
  double sq = 0.0;
  for (int k = 0; k < 4; ++k) sq += (a[k] - b[k]).squaredNorm();
  return std::sqrt(sq / 4.0);
}

}  // namespace

// libapriltag's corners on an 11 px tag turned 3 degrees off the pixel rows err by their
// thresholded staircase; the fitted pattern's do not, at every angle, from those corners.
TEST(TagRefine, SmallTagsYawIsRightAtEveryAngleAndBetterThanTheDetectorsOffTheAxes) {
  const auto pattern = calibration::tag_image("tag36h11", 7);
  const calibration::TagDetector detector({.quad_decimate = 1.0});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> phase(0.0, 1.0);
  for (const double deg : {0.0, 3.0, 10.0, 30.0, 45.0}) {
    double sq_detector = 0.0, sq_refined = 0.0, sq_corners = 0.0;
    int n = 0;
    for (int k = 0; k < 16; ++k) {
      const double yaw = (deg + 90.0 * (k % 4)) * M_PI / 180.0;
      const DrawnTag tag = draw_tag(pattern, {19.0 + phase(rng), 19.0 + phase(rng)}, yaw, 1.375);
      // As the pipeline finds small tags: in the window enlarged twice.
      cv::Mat up;
      cv::resize(tag.gray, up, cv::Size(), 2.0, 2.0, cv::INTER_CUBIC);
      const auto found = detector.detect(up);
      ASSERT_EQ(found.size(), 1u) << deg << " deg, case " << k;
      std::array<Vector2d, 4> corners;
      for (int c = 0; c < 4; ++c) corners[c] = (found[0].corners[c] + Vector2d(0.5, 0.5)) / 2.0 - Vector2d(0.5, 0.5);
      const double truth = yaw_of(tag.corners);
      const double before = core::wrap_angle(yaw_of(corners) - truth);
      const auto r = calibration::refine_tag_corners(tag.gray, pattern, corners);
      ASSERT_TRUE(r.refined) << deg << " deg, case " << k;
      const double after = core::wrap_angle(yaw_of(corners) - truth);
      sq_detector += before * before;
      sq_refined += after * after;
      sq_corners += std::pow(corner_rms(corners, tag.corners), 2);
      ++n;
    }
    const double detector_deg = std::sqrt(sq_detector / n) * 180.0 / M_PI;
    const double refined_deg = std::sqrt(sq_refined / n) * 180.0 / M_PI;
    EXPECT_LT(refined_deg, 0.15) << deg << " deg: detector " << detector_deg;
    EXPECT_LT(std::sqrt(sq_corners / n), 0.06) << deg << " deg";
    if (deg == 3.0) {
      EXPECT_GT(detector_deg, 3.0 * refined_deg) << "detector " << detector_deg << ", refined " << refined_deg;
    }
  }
}

// A symmetric blur widens the fitted ramp and moves no corner; a start 0.3 px off converges.
TEST(TagRefine, BlurIsFittedAndDoesNotMoveTheCorners) {
  const auto pattern = calibration::tag_image("tag36h11", 0);
  const DrawnTag sharp = draw_tag(pattern, {19.3, 18.6}, 0.2, 2.0, 48);
  cv::Mat blurred;
  cv::GaussianBlur(sharp.gray, blurred, cv::Size(0, 0), 1.0);
  std::array<double, 2> blur{};
  for (int i = 0; i < 2; ++i) {
    auto corners = sharp.corners;
    const Vector2d off[4] = {{0.3, -0.2}, {-0.25, 0.1}, {0.1, 0.3}, {-0.2, -0.3}};
    for (int k = 0; k < 4; ++k) corners[k] += off[k];
    const auto r = calibration::refine_tag_corners(i ? blurred : sharp.gray, pattern, corners, {.max_iterations = 6});
    ASSERT_TRUE(r.refined);
    // A box ramp model leaves 0.07 px here with the blur, its pattern-dependent mismatch turning the tag.
    EXPECT_LT(corner_rms(corners, sharp.corners), i ? 0.05 : 0.01) << (i ? "blurred" : "sharp");
    blur[i] = r.blur;
  }
  // The pixel's area alone has a standard deviation of 0.29 px; with the Gaussian, sqrt(1 + 0.29^2)
  // (the smoothstep matches the edge's slope, not its tails: 0.93 px measured).
  EXPECT_NEAR(blur[0], 0.29, 0.05);
  EXPECT_NEAR(blur[1], 1.04, 0.2);
}

TEST(TagRefine, RefusesAFlatPatchAFarStartAndOtherImageTypesLeavingTheCorners) {
  const auto pattern = calibration::tag_image("tag36h11", 0);
  const DrawnTag tag = draw_tag(pattern, {19.5, 19.5}, 0.3, 1.5);
  auto unchanged = [&](const cv::Mat& gray, std::array<Vector2d, 4> corners, calibration::TagRefineParams p = {}) {
    const auto before = corners;
    const bool refined = calibration::refine_tag_corners(gray, pattern, corners, p).refined;
    return !refined && corners == before;
  };
  EXPECT_TRUE(unchanged(cv::Mat(40, 40, CV_8UC1, cv::Scalar(128)), tag.corners));
  auto far = tag.corners;
  for (auto& c : far) c += Vector2d(4.0, 0.0);  // over two cells off: it would have to move too far
  EXPECT_TRUE(unchanged(tag.gray, far));
  cv::Mat wide;
  tag.gray.convertTo(wide, CV_16U, 257.0);
  EXPECT_TRUE(unchanged(wide, tag.corners));
  EXPECT_TRUE(unchanged(tag.gray, tag.corners, {.enabled = false}));
  // A tag of 3 px, its cells under half a pixel: the blur's start is clamped, nothing is read
  // outside the pattern (the sanitizers' build checks), and whatever it gives stays near.
  const DrawnTag tiny = draw_tag(pattern, {19.5, 19.5}, 0.3, 0.3);
  auto small = tiny.corners;
  calibration::refine_tag_corners(tiny.gray, pattern, small);
  EXPECT_LT(corner_rms(small, tiny.corners), 0.5);
  auto corners = tag.corners;
  EXPECT_TRUE(calibration::refine_tag_corners(tag.gray, pattern, corners).refined);
}

TEST(TagRefine, ParametersAreValidatedByName) {
  EXPECT_NO_THROW(calibration::validate(calibration::TagRefineParams{}));
  try {
    calibration::validate(calibration::TagRefineParams{.max_iterations = 0});
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tags.refine_iterations"), std::string::npos) << e.what();
  }
  try {
    calibration::validate(calibration::TagRefineParams{.max_shift = -1.0});
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tags.refine_max_shift"), std::string::npos) << e.what();
  }
}
