// Intrinsic calibration from views of a planar board (see intrinsics.hpp for the steps).
//   1. Detection, per board kind:
//      chessboard: cv::findChessboardCorners (default flags), the whole board or nothing, then
//        cv::cornerSubPix (window 5x5, no zero zone, 30 iterations or 0.1 px), as OpenCV's own
//        calibration test (modules/python/test/test_calibration.py); board point of corner (r, c)
//        = (c, r) * square.
//      ChArUco: cv::aruco::detectMarkers, cv::aruco::interpolateCornersCharuco (local homographies,
//        then OpenCV's sub-pixel refinement); board points = the board's chessboardCorners.
//      tag grid: the project's TagDetector (libapriltag at full resolution, edge refinement,
//        corners in OpenCV's pixel-centre convention); every tag of the grid gives its 4
//        corners. Tag i sits at row (i - first_id) / cols, column (i - first_id) % cols;
//        its black square's top-left corner at (col, row) * (size + spacing), x right, y down the
//        board, z = 0. libapriltag's corner order is the tag's bottom-left, bottom-right, top-right,
//        top-left.
//   2. cv::calibrateCameraExtended (flags 0, or CALIB_RATIONAL_MODEL), default termination; for
//      fisheye lenses cv::fisheye::calibrate (no standard deviations: reported as 0).
//   3. While the worst view's error exceeds max(view_error_factor * median, min_view_error_px) and
//      dropping it leaves at least min_views: drop it (the worst first, one at a time, since one
//      bad view inflates its neighbours' errors) and calibrate again.
#include "smbc/calibration/intrinsics.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "smbc/calibration/tag_detector.hpp"
#include "smbc/calibration/tag_family.hpp"

namespace smbc::calibration {

namespace {

constexpr const char* kChessboardFormat = "chessboard:COLSxROWS:SQUARE_M";
constexpr const char* kCharucoFormat = "charuco:COLSxROWS:SQUARE_M:MARKER_M:DICT";
constexpr const char* kTagGridFormat = "tag-grid:COLSxROWS:TAG_M:SPACING_M[:FAMILY[:FIRST_ID]]";
constexpr std::size_t kMinPoints = 6;

struct DictionaryName {
  const char* name;
  cv::aruco::PREDEFINED_DICTIONARY_NAME id;
};

const DictionaryName kDictionaries[] = {
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
    {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
    {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
    {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
    {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
    {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
    {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
    {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},
    {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
    {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},
    {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
    {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10},
    {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
};

const DictionaryName* find_dictionary(const std::string& name) {
  for (const auto& d : kDictionaries)
    if (name == d.name) return &d;
  return nullptr;
}

cv::Ptr<cv::aruco::Dictionary> dictionary_of(const BoardSpec& board) {
  const DictionaryName* d = find_dictionary(board.dictionary);
  if (!d) throw std::invalid_argument("unknown ArUco dictionary '" + board.dictionary + "'");
  return cv::aruco::getPredefinedDictionary(d->id);
}

std::vector<std::string_view> split(std::string_view text, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(sep, start);
    out.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) return out;
    start = end + 1;
  }
}

bool parse_int(std::string_view s, int& value) {
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool parse_double(std::string_view s, double& value) {
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(value);
}

std::string format_px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

cv::Mat to_gray(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("board detection: empty image");
  if (image.depth() != CV_8U)
    throw std::invalid_argument("board detection: needs an 8-bit grey or BGR image");
  cv::Mat gray;
  switch (image.channels()) {
    case 1: gray = image; break;
    case 3: cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY); break;
    default: throw std::invalid_argument("board detection: needs an 8-bit grey or BGR image");
  }
  return gray;
}

bool detect_chessboard(const cv::Mat& gray, const BoardSpec& board, BoardView& view) {
  const cv::Size pattern(board.cols, board.rows);
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(gray, pattern, corners)) return false;  // default flags: whole board
  cv::cornerSubPix(gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.1));
  view.image_points = std::move(corners);
  view.board_points.clear();
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      view.board_points.emplace_back(static_cast<float>(c * board.square), static_cast<float>(r * board.square), 0.0f);
  return true;
}

cv::Ptr<cv::aruco::CharucoBoard> charuco_board(const BoardSpec& board, const cv::Ptr<cv::aruco::Dictionary>& dict) {
  return cv::aruco::CharucoBoard::create(board.cols, board.rows, static_cast<float>(board.square),
                                         static_cast<float>(board.marker), dict);
}

bool detect_charuco(const cv::Mat& gray, const BoardSpec& board, BoardView& view) {
  const cv::Ptr<cv::aruco::Dictionary> dict = dictionary_of(board);
  const cv::Ptr<cv::aruco::CharucoBoard> charuco = charuco_board(board, dict);
  std::vector<std::vector<cv::Point2f>> marker_corners;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(gray, dict, marker_corners, marker_ids);
  if (marker_ids.empty()) return false;
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, gray, charuco, corners, ids);
  if (ids.size() < kMinPoints) return false;
  view.image_points = std::move(corners);
  view.board_points.clear();
  for (int id : ids) view.board_points.push_back(charuco->chessboardCorners.at(static_cast<std::size_t>(id)));
  return true;
}

bool detect_tag_grid(const cv::Mat& gray, const BoardSpec& board, BoardView& view) {
  TagDetectorParams params;
  params.family = board.family;
  params.quad_decimate = 1.0;  // full resolution: corner accuracy matters more than speed here
  const std::vector<TagDetection> dets = TagDetector(params).detect(gray);

  const int n_tags = board.cols * board.rows;
  std::vector<int> seen(static_cast<std::size_t>(n_tags), 0);
  std::vector<std::pair<int, std::array<cv::Point2f, 4>>> found;
  for (const TagDetection& d : dets) {
    const int index = d.id - board.first_id;
    if (index < 0 || index >= n_tags) continue;
    ++seen[static_cast<std::size_t>(index)];
    std::array<cv::Point2f, 4> corners;
    bool inside = true;  // a tag cut by the image border has its outer corners extrapolated, not seen
    for (std::size_t k = 0; k < 4; ++k) {
      corners[k] = {static_cast<float>(d.corners[k].x()), static_cast<float>(d.corners[k].y())};
      const cv::Point2f& c = corners[k];
      inside &= c.x >= 1.0f && c.y >= 1.0f && c.x <= gray.cols - 2.0f && c.y <= gray.rows - 2.0f;
    }
    if (inside) found.emplace_back(index, corners);
  }

  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const float s = static_cast<float>(board.square);
  const float pitch = static_cast<float>(board.square + board.spacing);
  view.image_points.clear();
  view.board_points.clear();
  for (const auto& [index, corners] : found) {
    if (seen[static_cast<std::size_t>(index)] != 1) continue;  // an id seen twice: one is false, trust neither
    const float x0 = static_cast<float>(index % board.cols) * pitch;
    const float y0 = static_cast<float>(index / board.cols) * pitch;
    // libapriltag's order: bottom-left, bottom-right, top-right, top-left (y down the board).
    const cv::Point3f board_corners[4] = {{x0, y0 + s, 0.0f}, {x0 + s, y0 + s, 0.0f}, {x0 + s, y0, 0.0f}, {x0, y0, 0.0f}};
    for (std::size_t k = 0; k < 4; ++k) {
      view.image_points.push_back(corners[k]);
      view.board_points.push_back(board_corners[k]);
    }
  }
  return view.image_points.size() >= 8;  // at least 2 tags
}

struct Calibration {
  double rms = 0.0;
  cv::Mat K, dist, std_intrinsics, per_view;
};

Calibration run_calibration(const std::vector<const BoardView*>& views, cv::Size image_size, DistortionModel model) {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const BoardView* v : views) {
    object.push_back(v->board_points);
    image.push_back(v->image_points);
  }
  const int flags = model == DistortionModel::Rational ? cv::CALIB_RATIONAL_MODEL : 0;
  Calibration c;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_extrinsics;
  try {
    if (model == DistortionModel::Fisheye) {
      // cv::fisheye gives neither standard deviations nor per-view errors: the per-view RMS is
      // computed here from its own reprojection.
      std::vector<std::vector<cv::Point3d>> object_d;
      std::vector<std::vector<cv::Point2d>> image_d;
      for (std::size_t v = 0; v < object.size(); ++v) {
        object_d.emplace_back(object[v].begin(), object[v].end());
        image_d.emplace_back(image[v].begin(), image[v].end());
      }
      c.rms = cv::fisheye::calibrate(object_d, image_d, image_size, c.K, c.dist, rvecs, tvecs,
                                     cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW,
                                     cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12));
      c.per_view.create(static_cast<int>(object.size()), 1, CV_64F);
      for (std::size_t v = 0; v < object_d.size(); ++v) {
        std::vector<cv::Point2d> projected;
        cv::fisheye::projectPoints(object_d[v], projected, rvecs[v], tvecs[v], c.K, c.dist);
        double e2 = 0.0;
        for (std::size_t i = 0; i < projected.size(); ++i) {
          const cv::Point2d d = projected[i] - image_d[v][i];
          e2 += d.dot(d);
        }
        c.per_view.at<double>(static_cast<int>(v)) = std::sqrt(e2 / projected.size());
      }
      return c;
    }
    c.rms = cv::calibrateCamera(object, image, image_size, c.K, c.dist, rvecs, tvecs, c.std_intrinsics,
                                std_extrinsics, c.per_view, flags);  // calibrateCameraExtended in Python
  } catch (const cv::Exception& e) {
    throw std::runtime_error("intrinsic calibration failed on " + std::to_string(views.size()) +
                             " views: " + e.what());
  }
  if (!std::isfinite(c.rms))
    throw std::runtime_error("intrinsic calibration did not converge on " + std::to_string(views.size()) + " views");
  return c;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void check_image_size(cv::Size image_size, const char* what) {
  if (image_size.width <= 0 || image_size.height <= 0)
    throw std::invalid_argument(std::string(what) + ": image size must be positive, got " +
                                std::to_string(image_size.width) + "x" + std::to_string(image_size.height));
}

}  // namespace

BoardSpec parse_board(const std::string& text) {
  const std::string where = "board '" + text + "': ";
  const std::vector<std::string_view> f = split(text, ':');
  BoardSpec b;
  const char* format = nullptr;
  if (f[0] == "chessboard") {
    b.kind = BoardKind::Chessboard;
    format = kChessboardFormat;
    if (f.size() != 3) throw std::invalid_argument(where + "expected " + format);
  } else if (f[0] == "charuco") {
    b.kind = BoardKind::Charuco;
    format = kCharucoFormat;
    if (f.size() != 5) throw std::invalid_argument(where + "expected " + format);
  } else if (f[0] == "tag-grid") {
    b.kind = BoardKind::TagGrid;
    format = kTagGridFormat;
    if (f.size() < 4 || f.size() > 6) throw std::invalid_argument(where + "expected " + format);
  } else {
    throw std::invalid_argument(where + "unknown board kind '" + std::string(f[0]) +
                                "' (expected chessboard, charuco or tag-grid)");
  }

  const std::vector<std::string_view> size = split(f[1], f[1].find('x') != std::string_view::npos ? 'x' : 'X');
  if (size.size() != 2 || !parse_int(size[0], b.cols) || !parse_int(size[1], b.rows))
    throw std::invalid_argument(where + "size '" + std::string(f[1]) + "' is not COLSxROWS (expected " + format + ")");
  auto number = [&](std::string_view s, const char* name) {
    double v = 0.0;
    if (!parse_double(s, v))
      throw std::invalid_argument(where + name + " '" + std::string(s) + "' is not a number (expected " + format + ")");
    return v;
  };
  // Sizes go to OpenCV as floats: below a micrometre they round to 0 there.
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0)) throw std::invalid_argument(where + name + " must be positive, got " + format_g(v));
    if (v < 1e-6) throw std::invalid_argument(where + name + " must be at least 1e-06, got " + format_g(v));
  };

  switch (b.kind) {
    case BoardKind::Chessboard:
      if (b.cols < 3 || b.rows < 3)
        throw std::invalid_argument(where + "a chessboard needs at least 3x3 inner corners (COLSxROWS counts inner corners)");
      b.square = number(f[2], "square size");
      positive(b.square, "square size");
      break;
    case BoardKind::Charuco: {
      if (b.cols < 2 || b.rows < 2 || (b.cols - 1) * (b.rows - 1) < static_cast<int>(kMinPoints))
        throw std::invalid_argument(where + "a ChArUco board needs at least " + std::to_string(kMinPoints) +
                                    " inner corners, (COLS-1)*(ROWS-1) (COLSxROWS counts squares)");
      b.square = number(f[2], "square size");
      positive(b.square, "square size");
      b.marker = number(f[3], "marker size");
      positive(b.marker, "marker size");
      if (!(b.marker < b.square)) throw std::invalid_argument(where + "marker size must be smaller than the square size");
      b.dictionary = std::string(f[4]);
      const DictionaryName* d = find_dictionary(b.dictionary);
      if (!d)
        throw std::invalid_argument(where + "unknown dictionary '" + b.dictionary +
                                    "' (OpenCV predefined names, e.g. DICT_4X4_50, DICT_5X5_100, DICT_6X6_250, "
                                    "DICT_7X7_1000, DICT_ARUCO_ORIGINAL, DICT_APRILTAG_36h11)");
      const int markers = b.cols * b.rows / 2;
      const int available = cv::aruco::getPredefinedDictionary(d->id)->bytesList.rows;
      if (markers > available)
        throw std::invalid_argument(where + b.dictionary + " has " + std::to_string(available) +
                                    " markers, the board needs " + std::to_string(markers));
      break;
    }
    case BoardKind::TagGrid: {
      if (b.cols < 1 || b.rows < 1 || b.cols * b.rows < 2)
        throw std::invalid_argument(where + "a tag grid needs at least 2 tags (COLSxROWS counts tags)");
      b.square = number(f[2], "tag size");
      positive(b.square, "tag size");
      b.spacing = number(f[3], "spacing");
      if (b.spacing < 0.0) throw std::invalid_argument(where + "spacing must not be negative, got " + format_g(b.spacing));
      if (f.size() >= 5) b.family = std::string(f[4]);
      if (f.size() == 6 && !parse_int(f[5], b.first_id))
        throw std::invalid_argument(where + "first id '" + std::string(f[5]) + "' is not an integer (expected " + format + ")");
      if (b.first_id < 0) throw std::invalid_argument(where + "first id must not be negative");
      int codes = 0;
      try {
        codes = tag_family_size(b.family);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where + e.what());
      }
      const long long last = static_cast<long long>(b.first_id) + static_cast<long long>(b.cols) * b.rows - 1;
      if (last >= codes)
        throw std::invalid_argument(where + "ids " + std::to_string(b.first_id) + ".." + std::to_string(last) +
                                    " do not fit in " + b.family + " (ids 0.." + std::to_string(codes - 1) + ")");
      break;
    }
  }
  return b;
}

bool detect_board(const cv::Mat& image, const BoardSpec& board, BoardView& view) {
  const cv::Mat gray = to_gray(image);
  switch (board.kind) {
    case BoardKind::Chessboard: return detect_chessboard(gray, board, view);
    case BoardKind::Charuco: return detect_charuco(gray, board, view);
    case BoardKind::TagGrid: return detect_tag_grid(gray, board, view);
  }
  return false;
}

IntrinsicsResult calibrate_intrinsics(const std::vector<BoardView>& views, cv::Size image_size,
                                      const IntrinsicsParams& params) {
  check_image_size(image_size, "intrinsic calibration");
  if (params.min_views < 1) throw std::invalid_argument("intrinsic calibration: min_views must be at least 1");
  if (!(params.view_error_factor > 0.0))
    throw std::invalid_argument("intrinsic calibration: view_error_factor must be positive");
  if (!(params.min_view_error_px >= 0.0))
    throw std::invalid_argument("intrinsic calibration: min_view_error_px must not be negative");
  if (static_cast<int>(views.size()) < params.min_views)
    throw std::runtime_error("board found in only " + std::to_string(views.size()) + " views, need at least " +
                             std::to_string(params.min_views));
  const float lo = -0.5f, hi_u = static_cast<float>(image_size.width) - 0.5f,
              hi_v = static_cast<float>(image_size.height) - 0.5f;
  for (const BoardView& v : views) {
    if (v.image_points.size() != v.board_points.size())
      throw std::runtime_error("view '" + v.name + "': " + std::to_string(v.image_points.size()) + " image points but " +
                               std::to_string(v.board_points.size()) + " board points");
    if (v.image_points.size() < kMinPoints)
      throw std::runtime_error("view '" + v.name + "': " + std::to_string(v.image_points.size()) +
                               " points, need at least " + std::to_string(kMinPoints));
    for (const cv::Point2f& p : v.image_points)
      if (!(p.x >= lo && p.x <= hi_u && p.y >= lo && p.y <= hi_v))
        throw std::runtime_error("view '" + v.name + "': point (" + format_px(p.x) + ", " + format_px(p.y) +
                                 ") is outside the " + std::to_string(image_size.width) + "x" +
                                 std::to_string(image_size.height) + " image (mixed image sizes?)");
  }

  IntrinsicsResult r;
  std::vector<const BoardView*> kept;
  for (const BoardView& v : views) kept.push_back(&v);
  std::vector<std::string> dropped;
  Calibration c = run_calibration(kept, image_size, params.model);
  for (;;) {
    std::vector<double> errors(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) errors[i] = c.per_view.at<double>(static_cast<int>(i));
    const double threshold = std::max(params.view_error_factor * median(errors), params.min_view_error_px);
    const auto worst = std::max_element(errors.begin(), errors.end());
    if (*worst <= threshold || static_cast<int>(kept.size()) - 1 < params.min_views) break;
    const std::size_t w = static_cast<std::size_t>(worst - errors.begin());
    dropped.push_back(kept[w]->name + " (" + format_px(*worst) + " px)");
    r.dropped_names.push_back(kept[w]->name);
    r.dropped_errors.push_back(*worst);
    kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(w));
    c = run_calibration(kept, image_size, params.model);
  }

  Intrinsics& k = r.intrinsics;
  k.width = image_size.width;
  k.height = image_size.height;
  k.fx = c.K.at<double>(0, 0);
  k.fy = c.K.at<double>(1, 1);
  k.cx = c.K.at<double>(0, 2);
  k.cy = c.K.at<double>(1, 2);
  k.model = params.model;
  const std::size_t n_dist = distortion_count(params.model);
  const cv::Mat dist = c.dist.reshape(1, 1);
  k.distortion.assign(n_dist, 0.0);
  for (std::size_t i = 0; i < n_dist && static_cast<int>(i) < dist.cols; ++i) k.distortion[i] = dist.at<double>(0, static_cast<int>(i));
  r.rms = c.rms;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    r.used.push_back(kept[i]->name);
    r.view_errors.push_back(c.per_view.at<double>(static_cast<int>(i)));
  }
  r.dropped = std::move(dropped);
  const cv::Mat sd = c.std_intrinsics.empty() ? cv::Mat() : c.std_intrinsics.reshape(1, 1);  // empty for fisheye
  auto sd_at = [&](std::size_t i) { return static_cast<int>(i) < sd.cols ? sd.at<double>(0, static_cast<int>(i)) : 0.0; };
  r.std_fx = sd_at(0);
  r.std_fy = sd_at(1);
  r.std_cx = sd_at(2);
  r.std_cy = sd_at(3);
  for (std::size_t i = 0; i < n_dist; ++i) r.std_distortion.push_back(sd_at(4 + i));
  return r;
}

cv::Mat coverage_image(const std::vector<BoardView>& views, cv::Size image_size) {
  check_image_size(image_size, "coverage image");
  cv::Mat density = cv::Mat::zeros(image_size, CV_32F);
  for (const BoardView& v : views)
    for (const cv::Point2f& p : v.image_points) {
      const int u = cvRound(p.x), w = cvRound(p.y);
      if (u >= 0 && u < image_size.width && w >= 0 && w < image_size.height) density.at<float>(w, u) += 1.0f;
    }
  const double sigma = std::max(2.0, std::min(image_size.width, image_size.height) / 30.0);
  cv::GaussianBlur(density, density, cv::Size(), sigma);
  double max_density = 0.0;
  cv::minMaxLoc(density, nullptr, &max_density);
  cv::Mat level;
  density.convertTo(level, CV_8U, max_density > 0.0 ? 255.0 / max_density : 0.0);
  cv::Mat out;
  cv::applyColorMap(level, out, cv::COLORMAP_HOT);  // 0 is black
  const int radius = std::max(1, std::min(image_size.width, image_size.height) / 320);
  for (const BoardView& v : views)
    for (const cv::Point2f& p : v.image_points)
      cv::circle(out, cv::Point(cvRound(p.x), cvRound(p.y)), radius, cv::Scalar(0, 255, 0), cv::FILLED, cv::LINE_AA);
  return out;
}

cv::Mat undistortion_preview(const cv::Mat& image, const IntrinsicsResult& result) {
  if (image.empty()) throw std::invalid_argument("undistortion preview: empty image");
  const Intrinsics& k = result.intrinsics;
  if (image.cols != k.width || image.rows != k.height)
    throw std::invalid_argument("undistortion preview: the image is " + std::to_string(image.cols) + "x" +
                                std::to_string(image.rows) + " but the calibration is for " + std::to_string(k.width) +
                                "x" + std::to_string(k.height));
  const cv::Matx33d K(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
  cv::Mat out;
  if (k.model == DistortionModel::Fisheye) {
    cv::fisheye::undistortImage(image, out, K, k.distortion, K);
  } else {
    cv::undistort(image, out, K, k.distortion);
  }
  return out;
}

}  // namespace smbc::calibration
