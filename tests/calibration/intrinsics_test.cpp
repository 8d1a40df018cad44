#include "smbc/calibration/intrinsics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "smbc/calibration/tag_family.hpp"
#include "smbc/sim/renderer.hpp"

using namespace smbc::calibration;
namespace fs = std::filesystem;

namespace {

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

const fs::path kData = fs::path(SMBC_SOURCE_DIR) / ".." / "shared" / "data" / "calibration";

std::string invalid_argument_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

std::string runtime_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no std::runtime_error)";
}

// Detects the board in every listed image of a folder; names are the file names.
std::vector<BoardView> detect_all(const fs::path& dir, const std::vector<std::string>& files, const BoardSpec& board,
                                  cv::Size& size) {
  std::vector<BoardView> views;
  for (const std::string& f : files) {
    const cv::Mat image = cv::imread((dir / f).string(), cv::IMREAD_COLOR);
    if (image.empty()) ADD_FAILURE() << "cannot read " << (dir / f);
    if (image.empty()) continue;
    size = image.size();
    BoardView v;
    v.name = f;
    if (detect_board(image, board, v)) views.push_back(v);
  }
  return views;
}

}  // namespace

TEST(ParseBoard, Chessboard) {
  const BoardSpec b = parse_board("chessboard:9x6:0.025");
  EXPECT_EQ(b.kind, BoardKind::Chessboard);
  EXPECT_EQ(b.cols, 9);
  EXPECT_EQ(b.rows, 6);
  EXPECT_DOUBLE_EQ(b.square, 0.025);
}

TEST(ParseBoard, Charuco) {
  const BoardSpec b = parse_board("charuco:5x7:0.04:0.02:DICT_6X6_250");
  EXPECT_EQ(b.kind, BoardKind::Charuco);
  EXPECT_EQ(b.cols, 5);
  EXPECT_EQ(b.rows, 7);
  EXPECT_DOUBLE_EQ(b.square, 0.04);
  EXPECT_DOUBLE_EQ(b.marker, 0.02);
  EXPECT_EQ(b.dictionary, "DICT_6X6_250");
}

TEST(ParseBoard, TagGridDefaultsAndOptionalFields) {
  BoardSpec b = parse_board("tag-grid:6x4:0.05:0.01");
  EXPECT_EQ(b.kind, BoardKind::TagGrid);
  EXPECT_EQ(b.cols, 6);
  EXPECT_EQ(b.rows, 4);
  EXPECT_DOUBLE_EQ(b.square, 0.05);
  EXPECT_DOUBLE_EQ(b.spacing, 0.01);
  EXPECT_EQ(b.family, "tag36h11");
  EXPECT_EQ(b.first_id, 0);
  b = parse_board("tag-grid:3x2:0.04:0:tag25h9:7");
  EXPECT_EQ(b.family, "tag25h9");
  EXPECT_EQ(b.first_id, 7);
  EXPECT_DOUBLE_EQ(b.spacing, 0.0);
}

TEST(ParseBoard, BadTextSaysWhatIsWrong) {
  auto err = [](const std::string& t) { return invalid_argument_of([&] { parse_board(t); }); };
  EXPECT_EQ(err("chessboard:9x6"), "board 'chessboard:9x6': expected chessboard:COLSxROWS:SQUARE_M");
  EXPECT_TRUE(Contains(err("chessboard:9x6:0.025:1"), "expected chessboard:COLSxROWS:SQUARE_M"));
  EXPECT_TRUE(Contains(err("chessboard:9x6:0"), "square size must be positive"));
  EXPECT_TRUE(Contains(err("chessboard:9x6:-0.02"), "square size must be positive"));
  EXPECT_TRUE(Contains(err("chessboard:9x6:abc"), "square size 'abc' is not a number"));
  EXPECT_TRUE(Contains(err("chessboard:9x6:0.02m"), "is not a number"));
  EXPECT_TRUE(Contains(err("chessboard:9by6:0.02"), "size '9by6' is not COLSxROWS"));
  EXPECT_TRUE(Contains(err("chessboard:9x:0.02"), "is not COLSxROWS"));
  EXPECT_TRUE(Contains(err("chessboard:2x6:0.02"), "at least 3x3 inner corners"));
  EXPECT_TRUE(Contains(err("checkerboard:9x6:0.02"), "unknown board kind 'checkerboard'"));
  EXPECT_TRUE(Contains(err(""), "unknown board kind"));
  EXPECT_TRUE(Contains(err("charuco:5x7:0.04:0.02"), "expected charuco:COLSxROWS:SQUARE_M:MARKER_M:DICT"));
  const std::string dict = err("charuco:5x7:0.04:0.02:DICT_6X6_25");
  EXPECT_TRUE(Contains(dict, "unknown dictionary 'DICT_6X6_25'"));
  EXPECT_TRUE(Contains(dict, "DICT_6X6_250"));
  EXPECT_TRUE(Contains(dict, "DICT_4X4_50"));
  EXPECT_TRUE(Contains(err("charuco:5x7:0.04:0.04:DICT_6X6_250"), "marker size must be smaller"));
  EXPECT_TRUE(Contains(err("charuco:5x7:0.04:0:DICT_6X6_250"), "marker size must be positive"));
  EXPECT_TRUE(Contains(err("charuco:20x20:0.04:0.02:DICT_4X4_50"), "DICT_4X4_50 has 50 markers, the board needs 200"));
  EXPECT_TRUE(Contains(err("tag-grid:6x4:0.05"), "expected tag-grid:COLSxROWS:TAG_M:SPACING_M[:FAMILY[:FIRST_ID]]"));
  EXPECT_TRUE(Contains(err("tag-grid:6x4:0:0.01"), "tag size must be positive"));
  EXPECT_TRUE(Contains(err("tag-grid:6x4:0.05:-0.01"), "spacing must not be negative"));
  EXPECT_TRUE(Contains(err("tag-grid:6x4:0.05:0.01:tag99h1"), "unknown tag family 'tag99h1'"));
  EXPECT_TRUE(Contains(err("tag-grid:6x4:0.05:0.01:tag36h11:x"), "first id 'x' is not an integer"));
  EXPECT_TRUE(Contains(err("tag-grid:6x4:0.05:0.01:tag36h11:580"), "ids 580..603 do not fit in tag36h11"));
  EXPECT_TRUE(Contains(err("tag-grid:1x1:0.05:0.01"), "at least 2 tags"));
}

// OpenCV's own calibration test (modules/python/test/test_calibration.py, recipe A of the data's
// README): RMS 0.196334638034, fx 532.80992189, fy 532.93346422, cx 342.4952186, cy 233.8879292.
TEST(CalibrateIntrinsics, OpenCvLeftChessboardReproducesOpenCvsTest) {
  const fs::path dir = kData / "opencv-left";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "external data not present: " << dir;
  std::vector<std::string> files;
  for (int i = 1; i <= 14; ++i)
    if (i != 10) files.push_back((i < 10 ? "left0" : "left") + std::to_string(i) + ".jpg");  // upstream has no left10
  cv::Size size;
  const std::vector<BoardView> views = detect_all(dir, files, parse_board("chessboard:9x6:0.025"), size);
  ASSERT_EQ(views.size(), 13u);
  EXPECT_EQ(size, cv::Size(640, 480));
  for (const BoardView& v : views) {
    EXPECT_EQ(v.image_points.size(), 54u);
    EXPECT_EQ(v.board_points.size(), 54u);
  }

  const IntrinsicsResult r = calibrate_intrinsics(views, size);
  // With recipe A every view fits: left02, the 1.2 px outlier of OpenCV's calibration.cpp recipe
  // (left_intrinsics.yml), is an ordinary 0.17 px view here, the worst (left08) is 0.25 px, all
  // under the rule's 0.5 px floor; nothing is dropped and the result is OpenCV's test's.
  EXPECT_TRUE(r.dropped.empty()) << ::testing::PrintToString(r.dropped);
  EXPECT_TRUE(r.dropped_names.empty());
  EXPECT_TRUE(r.dropped_errors.empty());
  ASSERT_EQ(r.used.size(), 13u);
  ASSERT_EQ(r.view_errors.size(), 13u);
  EXPECT_EQ(r.used[1], "left02.jpg");
  EXPECT_LT(r.view_errors[1], 0.3);
  EXPECT_LT(*std::max_element(r.view_errors.begin(), r.view_errors.end()), 0.5);
  EXPECT_NEAR(r.rms, 0.196334638034, 0.01);
  EXPECT_NEAR(r.intrinsics.fx, 532.80992189, 1.0);
  EXPECT_NEAR(r.intrinsics.fy, 532.93346422, 1.0);
  EXPECT_NEAR(r.intrinsics.cx, 342.4952186, 1.0);
  EXPECT_NEAR(r.intrinsics.cy, 233.8879292, 1.0);
  EXPECT_EQ(r.intrinsics.width, 640);
  EXPECT_EQ(r.intrinsics.height, 480);
  EXPECT_EQ(r.intrinsics.model, DistortionModel::PlumbBob);
  ASSERT_EQ(r.intrinsics.distortion.size(), 5u);
  EXPECT_NEAR(r.intrinsics.distortion[0], -0.281325576, 0.01);  // k1
  ASSERT_EQ(r.std_distortion.size(), 5u);
  EXPECT_GT(r.std_fx, 0.0);
  EXPECT_LT(r.std_fx, 5.0);
  EXPECT_GT(r.std_cy, 0.0);

  // A view with 1.5 px of noise on its corners is dropped, named with its error, and the rest
  // calibrate back to OpenCV's result.
  std::vector<BoardView> noisy = views;
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 1.5f);
  for (cv::Point2f& p : noisy[4].image_points) p += cv::Point2f(noise(rng), noise(rng));
  const IntrinsicsResult d = calibrate_intrinsics(noisy, size);
  ASSERT_EQ(d.dropped.size(), 1u) << ::testing::PrintToString(d.dropped);
  EXPECT_TRUE(std::regex_match(d.dropped[0], std::regex(R"(left05\.jpg \([0-9]+\.[0-9]{2} px\))"))) << d.dropped[0];
  // The same, as name and number (report.json): the error is the one the text rounds to 2 decimals.
  ASSERT_EQ(d.dropped_names.size(), 1u);
  ASSERT_EQ(d.dropped_errors.size(), 1u);
  EXPECT_EQ(d.dropped_names[0], "left05.jpg");
  EXPECT_NEAR(d.dropped_errors[0], std::stod(d.dropped[0].substr(d.dropped[0].find('(') + 1)), 0.005 + 1e-9);
  EXPECT_GT(d.dropped_errors[0], 0.5);  // above the rule's floor, or it would not have been dropped
  EXPECT_EQ(d.used.size(), 12u);
  EXPECT_EQ(std::find(d.used.begin(), d.used.end(), "left05.jpg"), d.used.end());
  EXPECT_NEAR(d.rms, 0.1963, 0.02);
  EXPECT_NEAR(d.intrinsics.fx, 532.81, 3.0);
  // ... unless dropping it would leave fewer than min_views.
  IntrinsicsParams all13;
  all13.min_views = 13;
  EXPECT_TRUE(calibrate_intrinsics(noisy, size, all13).dropped.empty());

  // The rational model: 8 coefficients and their deviations.
  IntrinsicsParams rational;
  rational.model = DistortionModel::Rational;
  const IntrinsicsResult q = calibrate_intrinsics(views, size, rational);
  EXPECT_EQ(q.intrinsics.model, DistortionModel::Rational);
  EXPECT_EQ(q.intrinsics.distortion.size(), 8u);
  EXPECT_EQ(q.std_distortion.size(), 8u);
  EXPECT_LE(q.rms, r.rms + 1e-6);

  const cv::Mat cover = coverage_image(views, size);
  EXPECT_EQ(cover.size(), size);
  EXPECT_EQ(cover.type(), CV_8UC3);
  EXPECT_EQ(cover.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));  // no corner near the top-left pixel
  const cv::Mat image = cv::imread((dir / "left01.jpg").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat flat = undistortion_preview(image, r);
  EXPECT_EQ(flat.size(), image.size());
  EXPECT_EQ(flat.type(), image.type());
  EXPECT_THROW(undistortion_preview(cv::Mat(100, 100, CV_8UC1), r), std::invalid_argument);
}

// The ArUco tutorial's 4 images: a smoke test (4 views are weakly conditioned; the README measured
// fx 456.5-464.5 over pipeline variants against the published 452.51).
TEST(CalibrateIntrinsics, OpenCvCharucoTutorialSmokeTest) {
  const fs::path dir = kData / "opencv-charuco";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "external data not present: " << dir;
  cv::Size size;
  const std::vector<BoardView> views = detect_all(dir, {"img_00.jpg", "img_01.jpg", "img_02.jpg", "img_03.jpg"},
                                                  parse_board("charuco:5x7:0.04:0.02:DICT_6X6_250"), size);
  ASSERT_EQ(views.size(), 4u);
  for (const BoardView& v : views) {
    EXPECT_GE(v.image_points.size(), 20u) << v.name;  // of 4 * 6 = 24
    EXPECT_EQ(v.image_points.size(), v.board_points.size());
  }
  IntrinsicsParams p;
  p.min_views = 4;
  const IntrinsicsResult r = calibrate_intrinsics(views, size, p);
  cv::FileStorage fs((dir / "tutorial_camera_charuco.yml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K;
  fs["camera_matrix"] >> K;
  ASSERT_EQ(K.size(), cv::Size(3, 3));
  const double fx_ref = K.at<double>(0, 0);  // 452.51
  EXPECT_NEAR(r.intrinsics.fx, fx_ref, 0.03 * fx_ref);
  EXPECT_LT(r.rms, 0.25);
  EXPECT_TRUE(r.dropped.empty());
}

TEST(CalibrateIntrinsics, TooFewViewsOrBadViewsAreErrors) {
  BoardView v;
  v.name = "a";
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      v.board_points.emplace_back(0.1f * static_cast<float>(c), 0.1f * static_cast<float>(r), 0.0f);
      v.image_points.emplace_back(100.0f + 50.0f * static_cast<float>(c), 100.0f + 50.0f * static_cast<float>(r));
    }
  const std::vector<BoardView> three(3, v);
  EXPECT_EQ(runtime_error_of([&] { calibrate_intrinsics(three, {640, 480}); }),
            "board found in only 3 views, need at least 5");
  EXPECT_TRUE(Contains(runtime_error_of([&] { calibrate_intrinsics({}, {640, 480}); }), "only 0 views"));

  std::vector<BoardView> five(5, v);
  five[3].name = "d";
  five[3].board_points.pop_back();
  EXPECT_EQ(runtime_error_of([&] { calibrate_intrinsics(five, {640, 480}); }),
            "view 'd': 9 image points but 8 board points");
  five = std::vector<BoardView>(5, v);
  five[2].name = "c";
  five[2].image_points[4] = {700.0f, 10.0f};
  EXPECT_TRUE(Contains(runtime_error_of([&] { calibrate_intrinsics(five, {640, 480}); }),
                       "view 'c': point (700.00, 10.00) is outside the 640x480 image"));
  EXPECT_THROW(calibrate_intrinsics(five, {0, 480}), std::invalid_argument);
}

TEST(DetectBoard, NoBoardInABlankImage) {
  const cv::Mat blank(240, 320, CV_8UC1, cv::Scalar(200));
  BoardView v;
  EXPECT_FALSE(detect_board(blank, parse_board("chessboard:9x6:0.025"), v));
  EXPECT_FALSE(detect_board(blank, parse_board("charuco:5x7:0.04:0.02:DICT_6X6_250"), v));
  EXPECT_FALSE(detect_board(blank, parse_board("tag-grid:4x3:0.04:0.01"), v));
  EXPECT_THROW(detect_board(cv::Mat(), parse_board("chessboard:9x6:0.025"), v), std::invalid_argument);
}

namespace {

// A synthetic tag-grid board: tags drawn cell by cell (nearest neighbour) on white, the black square
// of tag 0's top-left corner at pixel-corner coordinates (margin, margin).
struct BoardImage {
  cv::Mat image;
  double px_per_m = 0.0;
  double margin = 0.0;  // px
  // Board metres -> board-image pixel (OpenCV pixel-centre convention): u = margin + X * ppm - 0.5.
  cv::Matx33d from_board() const {
    return {px_per_m, 0.0, margin - 0.5, 0.0, px_per_m, margin - 0.5, 0.0, 0.0, 1.0};
  }
};

BoardImage render_tag_grid(const BoardSpec& b, int cell_px) {
  const TagImage first = tag_image(b.family, b.first_id);
  const int border = (first.total_width - first.width_at_border) / 2;  // white cells outside the black square
  BoardImage out;
  out.px_per_m = cell_px * first.width_at_border / b.square;
  const double pitch_px = (b.square + b.spacing) * out.px_per_m;
  const int pitch = static_cast<int>(std::lround(pitch_px));
  EXPECT_NEAR(pitch, pitch_px, 1e-9) << "choose a spacing that is a whole number of board pixels";
  const int tag_px = cell_px * first.width_at_border;
  const int margin = cell_px * first.total_width;  // a generous white margin: one tag width
  out.margin = margin;
  out.image = cv::Mat(2 * margin + (b.rows - 1) * pitch + tag_px, 2 * margin + (b.cols - 1) * pitch + tag_px, CV_8UC1,
                      cv::Scalar(255));
  for (int i = 0; i < b.cols * b.rows; ++i) {
    const TagImage t = tag_image(b.family, b.first_id + i);
    cv::Mat cells(t.total_width, t.total_width, CV_8UC1);
    for (int r = 0; r < t.total_width; ++r)
      for (int c = 0; c < t.total_width; ++c) cells.at<std::uint8_t>(r, c) = t.at(r, c);
    cv::Mat big;
    cv::resize(cells, big, cv::Size(), cell_px, cell_px, cv::INTER_NEAREST);
    const int x = margin + (i % b.cols) * pitch - border * cell_px;
    const int y = margin + (i / b.cols) * pitch - border * cell_px;
    big.copyTo(out.image(cv::Rect(x, y, big.cols, big.rows)));
  }
  return out;
}

}  // namespace

// Renders a tag grid through a known pinhole camera from random poses (3x supersampled, then
// area-averaged), detects it, and recovers the camera.
TEST(CalibrateIntrinsics, SyntheticTagGridRecoversTheCamera) {
  const BoardSpec board = parse_board("tag-grid:5x4:0.04:0.01:tag36h11:3");
  const BoardImage art = render_tag_grid(board, 12);
  const cv::Size size(800, 600);
  const double fx = 820.0, fy = 815.0, cx = 405.3, cy = 296.7;
  const cv::Matx33d K(fx, 0, cx, 0, fy, cy, 0, 0, 1);
  // Supersampling by f: a low-resolution pixel centre u is at f u + (f - 1) / 2 in the high one.
  const int f = 3;
  const double o = (f - 1) / 2.0;
  const cv::Matx33d K_hi(f * fx, 0, f * cx + o, 0, f * fy, f * cy + o, 0, 0, 1);
  const double board_w = (board.cols - 1) * (board.square + board.spacing) + board.square;  // 0.24 m
  const double board_h = (board.rows - 1) * (board.square + board.spacing) + board.square;  // 0.19 m

  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<BoardView> views;
  int attempts = 0;
  while (views.size() < 10 && attempts++ < 500) {
    // Board pose: tilted up to ~40 degrees about a random in-plane axis, any roll, 0.5-0.7 m away.
    const double tilt = 0.35 + 0.35 * std::abs(uni(rng));
    const double axis_angle = std::numbers::pi * uni(rng);
    const double roll = std::numbers::pi * uni(rng);
    cv::Matx33d R_tilt, R_roll;
    cv::Rodrigues(cv::Vec3d(std::cos(axis_angle), std::sin(axis_angle), 0.0) * tilt, R_tilt);
    cv::Rodrigues(cv::Vec3d(0.0, 0.0, roll), R_roll);
    const cv::Matx33d R = R_tilt * R_roll;
    const cv::Vec3d centre(0.15 * uni(rng), 0.11 * uni(rng), 0.6 + 0.1 * uni(rng));
    const cv::Vec3d t = centre - R * cv::Vec3d(board_w / 2, board_h / 2, 0.0);
    const cv::Matx33d Rt(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
    // Every tag with its white ring (one cell wide) must be in view.
    const double ring = 1.5 * board.square / 8;  // tag36h11: the black square is 8 cells
    bool inside = true;
    for (const cv::Point2d c : {cv::Point2d(-ring, -ring), cv::Point2d(board_w + ring, -ring),
                                cv::Point2d(board_w + ring, board_h + ring), cv::Point2d(-ring, board_h + ring)}) {
      const cv::Vec3d p = K * Rt * cv::Vec3d(c.x, c.y, 1.0);
      inside = inside && p[2] > 0 && p[0] / p[2] > 2 && p[0] / p[2] < size.width - 3 && p[1] / p[2] > 2 &&
               p[1] / p[2] < size.height - 3;
    }
    if (!inside) continue;
    cv::Mat hi, frame;
    cv::warpPerspective(art.image, hi, K_hi * Rt * art.from_board().inv(), size * f, cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, cv::Scalar(90));
    cv::resize(hi, frame, size, 0, 0, cv::INTER_AREA);
    BoardView v;
    v.name = "pose " + std::to_string(views.size());
    ASSERT_TRUE(detect_board(frame, board, v)) << v.name;
    EXPECT_EQ(v.image_points.size(), 4u * board.cols * board.rows) << v.name;
    // Detected corners against their true projections: the order and the half-pixel shift.
    double worst = 0.0;
    for (std::size_t i = 0; i < v.image_points.size(); ++i) {
      const cv::Point3f& b = v.board_points[i];
      const cv::Vec3d p = K * Rt * cv::Vec3d(b.x, b.y, 1.0);
      worst = std::max(worst, std::hypot(v.image_points[i].x - p[0] / p[2], v.image_points[i].y - p[1] / p[2]));
    }
    EXPECT_LT(worst, 0.5) << v.name;
    views.push_back(v);
  }
  ASSERT_EQ(views.size(), 10u);

  const IntrinsicsResult r = calibrate_intrinsics(views, size);
  EXPECT_LT(r.rms, 0.2);
  EXPECT_NEAR(r.intrinsics.fx, fx, 0.005 * fx);
  EXPECT_NEAR(r.intrinsics.fy, fy, 0.005 * fy);
  EXPECT_NEAR(r.intrinsics.cx, cx, 0.005 * cx);
  EXPECT_NEAR(r.intrinsics.cy, cy, 0.005 * cy);
  // No lens distortion where the board was seen: distorting the true pixels moves them < 0.3 px
  // (the coefficients themselves, k3 above all, are poorly determined by 10 views).
  const cv::Matx33d K_est(r.intrinsics.fx, 0, r.intrinsics.cx, 0, r.intrinsics.fy, r.intrinsics.cy, 0, 0, 1);
  double worst_shift = 0.0;
  for (const BoardView& v : views) {
    std::vector<cv::Point3d> rays;
    for (const cv::Point2f& p : v.image_points)
      rays.emplace_back((p.x - r.intrinsics.cx) / r.intrinsics.fx, (p.y - r.intrinsics.cy) / r.intrinsics.fy, 1.0);
    std::vector<cv::Point2d> distorted;
    cv::projectPoints(rays, cv::Vec3d::all(0), cv::Vec3d::all(0), K_est, r.intrinsics.distortion, distorted);
    for (std::size_t i = 0; i < rays.size(); ++i)
      worst_shift = std::max(worst_shift, cv::norm(distorted[i] - cv::Point2d(v.image_points[i])));
  }
  EXPECT_LT(worst_shift, 0.3);
}

// The issue's check with the renderer: an AprilTag-grid board lying on the floor, filmed by a
// known camera (barrel lens) from twenty rig poses, gives back fx, fy, cx, cy within 0.3 %.
namespace {

// Twenty rendered views of a tag-grid board on the floor through `lens`, calibrated with its model.
IntrinsicsResult calibrate_rendered_board(DistortionModel model, const std::vector<double>& lens, Intrinsics& truth) {
  const BoardSpec board = parse_board("tag-grid:8x5:0.06:0.015");
  // The board on the floor: board x right, y down (z into the floor) is floor (x, -y), a proper
  // rotation; each tag's top row faces board -y, i.e. floor +y.
  smbc::sim::World world;
  world.arena = {-0.5, -1.0, 1.2, 0.5, false};  // only the board's surroundings matter
  world.floor_tags.family = board.family;
  const double pitch = board.square + board.spacing;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      world.floor_tags.tags.push_back(
          {board.first_id + r * board.cols + c, {c * pitch + board.square / 2, -(r * pitch + board.square / 2)},
           std::numbers::pi / 2, board.square});
  smbc::sim::RenderParams rp;
  rp.grid_spacing = 0.0;
  const Eigen::Vector2d centre(4 * pitch, -2.5 * pitch);
  std::vector<BoardView> views;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    OverheadRig rig;
    rig.width = 1280;
    rig.height_px = 720;
    rig.hfov = 70.0 * std::numbers::pi / 180.0;
    rig.height = 0.7 + 0.15 * u(rng);
    rig.tilt = (20.0 + 20.0 * u(rng)) * std::numbers::pi / 180.0;
    rig.yaw = std::numbers::pi * u(rng);
    rig.target = centre + Eigen::Vector2d(0.25 * u(rng), 0.15 * u(rng));  // the board toward the image's edges
    rig.model = model;
    rig.distortion = lens;
    const CameraModel cam = CameraModel::from_rig(rig);
    truth = cam.intrinsics();
    rp.seed = static_cast<std::uint64_t>(i + 1);
    const cv::Mat frame = smbc::sim::Renderer(cam, rp).render(world, 0.0, {}, 0);
    BoardView v;
    EXPECT_TRUE(detect_board(frame, board, v)) << "view " << i;
    v.name = "view " + std::to_string(i);
    views.push_back(v);
  }
  IntrinsicsParams params;
  params.model = model;
  return calibrate_intrinsics(views, cv::Size(1280, 720), params);
}

}  // namespace

TEST(Intrinsics, RenderedTagGridBoardGivesBackTheCamera) {
  Intrinsics truth;
  const IntrinsicsResult r = calibrate_rendered_board(DistortionModel::PlumbBob, {-0.15, 0.03, 0.0, 0.0, 0.0}, truth);
  RecordProperty("rms_px", std::to_string(r.rms));
  RecordProperty("fx", std::to_string(r.intrinsics.fx) + " (truth " + std::to_string(truth.fx) + ")");
  EXPECT_TRUE(r.dropped.empty());
  EXPECT_LT(r.rms, 0.3);
  EXPECT_NEAR(r.intrinsics.fx, truth.fx, 0.003 * truth.fx);
  EXPECT_NEAR(r.intrinsics.fy, truth.fy, 0.003 * truth.fy);
  EXPECT_NEAR(r.intrinsics.cx, truth.cx, 0.003 * truth.cx);
  EXPECT_NEAR(r.intrinsics.cy, truth.cy, 0.003 * truth.cy);
}

TEST(Intrinsics, RenderedBoardThroughAFisheyeLensGivesBackTheCamera) {
  Intrinsics truth;
  const IntrinsicsResult r = calibrate_rendered_board(DistortionModel::Fisheye, {0.04, -0.01, 0.0, 0.0}, truth);
  RecordProperty("rms_px", std::to_string(r.rms));
  RecordProperty("fx", std::to_string(r.intrinsics.fx) + " (truth " + std::to_string(truth.fx) + ")");
  EXPECT_EQ(r.intrinsics.model, DistortionModel::Fisheye);
  EXPECT_LT(r.rms, 0.3);
  EXPECT_NEAR(r.intrinsics.fx, truth.fx, 0.003 * truth.fx);
  EXPECT_NEAR(r.intrinsics.fy, truth.fy, 0.003 * truth.fy);
  EXPECT_NEAR(r.intrinsics.cx, truth.cx, 0.003 * truth.cx);
  EXPECT_NEAR(r.intrinsics.cy, truth.cy, 0.003 * truth.cy);
}
