// Intrinsic calibration from views of a planar board.
//   1. Detect the board in every view: chessboard (cv::findChessboardCorners + cornerSubPix),
//      ChArUco (cv::aruco), or a grid of AprilTags (libapriltag: OpenCV has no such board), giving
//      matched image points (OpenCV pixel-centre convention) and board points (m, z = 0).
//   2. cv::calibrateCameraExtended for the chosen model (plumb_bob: 5 coefficients; rational: 8),
//      with per-view RMS errors and the standard deviations of the intrinsics; cv::fisheye::calibrate
//      for fisheye lenses (4 coefficients; OpenCV gives no standard deviations there: they read 0).
//   3. Views whose error exceeds max(view_error_factor * median, min_view_error_px) are dropped,
//      named, and the calibration repeated, while at least min_views remain (the worst view first,
//      one per round: one bad view inflates its neighbours' errors).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "smbc/calibration/camera_model.hpp"

namespace smbc::calibration {

enum class BoardKind { Chessboard, Charuco, TagGrid };

// Parsed from "chessboard:COLSxROWS:SQUARE_M", "charuco:COLSxROWS:SQUARE_M:MARKER_M:DICT" (DICT an
// OpenCV predefined dictionary name, e.g. DICT_6X6_250; COLSxROWS counts squares) or
// "tag-grid:COLSxROWS:TAG_M:SPACING_M[:FAMILY[:FIRST_ID]]" (tags row-major from the top-left,
// ids from FIRST_ID (default 0), family default tag36h11, SPACING_M between tag edges).
struct BoardSpec {
  BoardKind kind = BoardKind::Chessboard;
  int cols = 9, rows = 6;  // chessboard: inner corners; charuco: squares; tag-grid: tags
  double square = 0.025;   // m: chessboard/charuco square, tag-grid tag size (black square edge)
  double marker = 0.0;     // m: charuco marker side
  double spacing = 0.0;    // m: tag-grid gap between neighbouring tags
  std::string dictionary;  // charuco
  std::string family = "tag36h11";
  int first_id = 0;
};

// Throws std::invalid_argument with the text and what is wrong in it.
BoardSpec parse_board(const std::string& text);

struct BoardView {
  std::string name;                      // file name or "frame N"
  std::vector<cv::Point2f> image_points;  // px
  std::vector<cv::Point3f> board_points;  // m, z = 0
};

// Finds the board in one image (grey or BGR); false when it is not there (or too little of it:
// fewer than 6 points, or for a chessboard, not the whole board).
bool detect_board(const cv::Mat& image, const BoardSpec& board, BoardView& view);

struct IntrinsicsParams {
  DistortionModel model = DistortionModel::PlumbBob;
  int min_views = 5;                // fewer usable views is an error
  double view_error_factor = 3.0;   // drop views with error > factor * median ...
  double min_view_error_px = 0.5;   // ... and above this
};

struct IntrinsicsResult {
  Intrinsics intrinsics;
  double rms = 0.0;                  // px, over the kept views
  std::vector<std::string> used;     // view names, in order
  std::vector<double> view_errors;   // px, per used view
  std::vector<std::string> dropped;  // with their errors, e.g. "left02.jpg (1.22 px)"
  std::vector<std::string> dropped_names;  // the same views' names, in the order dropped ...
  std::vector<double> dropped_errors;      // ... and their errors (px) when dropped, unrounded (for report.json)
  double std_fx = 0, std_fy = 0, std_cx = 0, std_cy = 0;  // px, 1-sigma
  std::vector<double> std_distortion;
};

// Throws std::runtime_error with the cause: too few views with the board, mixed image sizes (a point
// outside image_size), a view whose image and board point counts differ or with fewer than 6 points;
// std::invalid_argument for a non-positive image_size or bad params.
IntrinsicsResult calibrate_intrinsics(const std::vector<BoardView>& views, cv::Size image_size,
                                      const IntrinsicsParams& params = {});

// Where in the frame corners were seen (BGR: a heat map of corner density on black, with the
// corners as dots), and an image undistorted with the result.
cv::Mat coverage_image(const std::vector<BoardView>& views, cv::Size image_size);
cv::Mat undistortion_preview(const cv::Mat& image, const IntrinsicsResult& result);

}  // namespace smbc::calibration
