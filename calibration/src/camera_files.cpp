// Calibration files.
//
//   1. Ours: OpenCV FileStorage YAML with the keys of OpenCV's calibration sample (image_width,
//      image_height, camera_matrix, distortion_coefficients, avg_reprojection_error) plus the floor
//      pose (camera_from_world_rotation 3x3, camera_from_world_translation 3x1, m). The distortion
//      model follows from the coefficient count: 5 = plumb_bob, 8 = rational.
//   2. ROS camera_info YAML (the format camera_calibration writes and camera_info_manager reads),
//      read and written with yaml-cpp; intrinsics only. Written with rectification_matrix = I and
//      projection_matrix = [K | 0] (a monocular, unrectified camera); on load both are ignored.
//   3. Every load checks every key and throws core::InputError "FILE: key 'KEY': what is wrong";
//      every save goes through core::AtomicFile, so a reader never sees a half-written file.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/core/atomic_file.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/core/input_file.hpp"
#include "smbc/core/yaml_reader.hpp"
#include "smbc/core/format.hpp"

namespace smbc::calibration {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const std::string& key, const std::string& what) {
  core::fail_key(file.string(), key, what);
}

[[noreturn]] void fail_file(const fs::path& file, const std::string& what) { core::fail_file(file.string(), what); }

std::string read_text(const fs::path& file) { return core::read_input_file(file, core::kMaxTextFileBytes); }

// The checks of validate(Intrinsics), phrased with the file's keys. K is row-major 3x3.
Intrinsics make_intrinsics(const fs::path& file, int width, int height, const std::array<double, 9>& K,
                           const std::vector<double>& dist, DistortionModel model, const std::string& dist_key) {
  const std::string km = "camera_matrix";
  for (double v : K) {
    if (!std::isfinite(v)) fail(file, km, "must be finite, got " + core::format_number(v));
  }
  if (!(K[0] > 0.0)) fail(file, km, "fx (element 0,0) must be positive, got " + core::format_number(K[0]));
  if (!(K[4] > 0.0)) fail(file, km, "fy (element 1,1) must be positive, got " + core::format_number(K[4]));
  if (std::abs(K[1]) > 1e-9 * K[0]) fail(file, km, "skew (element 0,1) must be 0, got " + core::format_number(K[1]));
  if (K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0) {
    fail(file, km, "must have the form [fx 0 cx; 0 fy cy; 0 0 1]");
  }
  for (std::size_t i = 0; i < dist.size(); ++i) {
    if (!std::isfinite(dist[i]))
      fail(file, dist_key, "coefficient " + std::to_string(i) + " must be finite, got " + core::format_number(dist[i]));
  }
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = K[0];
  k.fy = K[4];
  k.cx = K[2];
  k.cy = K[5];
  k.model = model;
  k.distortion = dist;
  try {
    validate(k);
  } catch (const core::InputError& e) {
    throw e.located(file.string());  // not reached after the checks above; kept as a guard
  }
  return k;
}

// ---- OpenCV FileStorage ----------------------------------------------------------------------

cv::FileNode cv_required(const cv::FileStorage& fs, const fs::path& file, const char* key) {
  cv::FileNode n = fs[key];
  if (n.empty() || n.isNone()) fail(file, key, "is required");
  return n;
}

int cv_positive_int(const cv::FileStorage& fs, const fs::path& file, const char* key) {
  const cv::FileNode n = cv_required(fs, file, key);
  if (!n.isInt()) fail(file, key, "must be an integer");
  const int v = static_cast<int>(n);
  if (v <= 0) fail(file, key, "must be positive, got " + std::to_string(v));
  return v;
}

// A matrix of one channel, as CV_64F; `shape` names the expected size in errors.
cv::Mat cv_matrix(const cv::FileStorage& fs, const fs::path& file, const char* key, const std::string& shape) {
  const cv::FileNode n = cv_required(fs, file, key);
  const std::string what = "must be a " + shape + " matrix";
  if (!n.isMap()) fail(file, key, what);
  // OpenCV allocates rows x cols before it reads the data: a damaged size is refused first (found
  // by tests/fuzz: "rows: 3" made 3 billion asked for 48 GB). No matrix here has more than 12.
  for (const char* side : {"rows", "cols"}) {
    const cv::FileNode v = n[side];
    if (!v.isInt() || static_cast<int>(v) < 1 || static_cast<int>(v) > 16) fail(file, key, what);
  }
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception&) {
    fail(file, key, what);
  }
  if (m.empty() || m.channels() != 1 || m.dims != 2) fail(file, key, what);
  cv::Mat d;
  m.convertTo(d, CV_64F);
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) {
      if (!std::isfinite(d.at<double>(r, c)))
        fail(file, key, "must be finite, got " + core::format_number(d.at<double>(r, c)));
    }
  }
  return d;
}

std::string mat_size(const cv::Mat& m) { return std::to_string(m.rows) + "x" + std::to_string(m.cols); }

}  // namespace

namespace {

// The keys of an opened calibration file (load_calibration_yaml).
CalibrationFile read_calibration(const cv::FileStorage& store, const fs::path& file) {
  const int width = cv_positive_int(store, file, "image_width");
  const int height = cv_positive_int(store, file, "image_height");

  const cv::Mat Km = cv_matrix(store, file, "camera_matrix", "3x3");
  if (Km.rows != 3 || Km.cols != 3) fail(file, "camera_matrix", "must be a 3x3 matrix, got " + mat_size(Km));
  std::array<double, 9> K{};
  for (int i = 0; i < 9; ++i) K[static_cast<std::size_t>(i)] = Km.at<double>(i / 3, i % 3);

  const cv::Mat Dm = cv_matrix(store, file, "distortion_coefficients", "1x5 or 1x8");
  const int count = static_cast<int>(Dm.total());
  if (!((Dm.rows == 1 || Dm.cols == 1) && (count == 4 || count == 5 || count == 8))) {
    fail(file, "distortion_coefficients",
         "must be a 1x5 (plumb_bob), 1x8 (rational) or 1x4 (fisheye) matrix, got " + mat_size(Dm));
  }
  std::vector<double> dist(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) dist[static_cast<std::size_t>(i)] = Dm.at<double>(Dm.rows == 1 ? 0 : i, Dm.rows == 1 ? i : 0);
  const DistortionModel model = count == 8   ? DistortionModel::Rational
                                : count == 4 ? DistortionModel::Fisheye
                                             : DistortionModel::PlumbBob;

  CalibrationFile out;
  if (const cv::FileNode e = store["avg_reprojection_error"]; !e.empty() && !e.isNone()) {
    if (!e.isReal() && !e.isInt()) fail(file, "avg_reprojection_error", "must be a number");
    out.avg_reprojection_error = static_cast<double>(e);
  }

  out.intrinsics = make_intrinsics(file, width, height, K, dist, model, "distortion_coefficients");
  const bool has_r = !store["camera_from_world_rotation"].empty(), has_t = !store["camera_from_world_translation"].empty();
  if (!has_r && !has_t) return out;  // intrinsics only: the floor pose is not calibrated yet

  const cv::Mat Rm = cv_matrix(store, file, "camera_from_world_rotation", "3x3");
  if (Rm.rows != 3 || Rm.cols != 3) fail(file, "camera_from_world_rotation", "must be a 3x3 matrix, got " + mat_size(Rm));
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = Rm.at<double>(r, c);
  }
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orth > 1e-6)
    fail(file, "camera_from_world_rotation", "must be a rotation matrix: |R^T R - I| = " + core::format_number(orth));
  if (R.determinant() < 0.0) {
    fail(file, "camera_from_world_rotation",
         "must be a rotation matrix: determinant is " + core::format_number(R.determinant()) + ", not +1");
  }

  const cv::Mat tm = cv_matrix(store, file, "camera_from_world_translation", "3x1");
  if (tm.total() != 3 || (tm.rows != 1 && tm.cols != 1)) {
    fail(file, "camera_from_world_translation", "must be a 3x1 matrix, got " + mat_size(tm));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  for (int i = 0; i < 3; ++i) T.translation()(i) = tm.at<double>(tm.rows == 1 ? 0 : i, tm.rows == 1 ? i : 0);

  try {
    CameraModel(out.intrinsics, T);  // validates the pose
  } catch (const core::InputError& e) {
    throw e.located(file.string());
  }
  out.camera_from_world = T;
  return out;
}

}  // namespace

CalibrationFile load_calibration_yaml(const fs::path& file) {
  const std::string text = read_text(file);
  // OpenCV's parser never returns from some damaged base64 blocks (found by tests/fuzz); the
  // project writes matrices as numbers, so base64 is refused before OpenCV sees it.
  if (text.find("!!binary") != std::string::npos)
    fail_file(file, "holds base64 data (!!binary), which is not read: write the matrices as numbers");
  cv::FileStorage store;
  try {
    if (!store.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML)) {
      fail_file(file, "cannot read calibration file");
    }
  } catch (const cv::Exception& e) {
    fail_file(file, "cannot parse calibration file: " + e.err);
  } catch (const std::length_error&) {  // OpenCV's parser, given a damaged length or escape
    fail_file(file, "cannot parse calibration file");
  }
  if (!store.root().isMap()) fail_file(file, "must be a YAML map of keys");
  try {
    return read_calibration(store, file);
  } catch (const cv::Exception& e) {  // a node of an unexpected kind, as OpenCV reads it
    fail_file(file, "cannot parse calibration file: " + e.err);
  }
}

CameraModel load_camera_yaml(const fs::path& file) {
  const CalibrationFile c = load_calibration_yaml(file);
  if (!c.camera_from_world)
    fail(file, "camera_from_world_rotation", "missing: the file has intrinsics only (run smbc calibrate floor)");
  return CameraModel(c.intrinsics, *c.camera_from_world);
}

void save_camera_yaml(const CameraModel& camera, const fs::path& file, double avg_reprojection_error) {
  save_calibration_yaml({camera.intrinsics(), camera.camera_from_world(), avg_reprojection_error}, file);
}

void save_calibration_yaml(const CalibrationFile& c, const fs::path& file) {
  core::write_file_atomically(file, calibration_yaml_text(c));
}

std::string calibration_yaml_text(const CalibrationFile& c) {
  const Intrinsics& k = c.intrinsics;
  validate(k);
  const double avg_reprojection_error = c.avg_reprojection_error;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
  const cv::Mat D = cv::Mat(k.distortion, true).reshape(1, 1);  // 1xN
  cv::Mat R(3, 3, CV_64F), t(3, 1, CV_64F);
  if (c.camera_from_world) {
    const Eigen::Isometry3d& T = *c.camera_from_world;
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) R.at<double>(r, col) = T.linear()(r, col);
      t.at<double>(r, 0) = T.translation()(r);
    }
  }

  std::string text;
  try {
    cv::FileStorage out(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    out << "image_width" << k.width;
    out << "image_height" << k.height;
    out << "camera_matrix" << K;
    out.writeComment(k.model == DistortionModel::Rational  ? "rational: k1 k2 p1 p2 k3 k4 k5 k6"
                     : k.model == DistortionModel::Fisheye ? "fisheye (equidistant, cv::fisheye): k1 k2 k3 k4"
                                                           : "plumb_bob: k1 k2 p1 p2 k3");
    out << "distortion_coefficients" << D;
    if (avg_reprojection_error >= 0.0) out << "avg_reprojection_error" << avg_reprojection_error;
    if (c.camera_from_world) {
      out.writeComment("floor pose: X_camera = R X_floor + t (floor: REP-103, z up; camera: OpenCV, z forward), m");
      out << "camera_from_world_rotation" << R;
      out << "camera_from_world_translation" << t;
    }
    text = out.releaseAndGetString();
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write a calibration file: " + e.err);
  }
  return text;
}

// ---- ROS camera_info -------------------------------------------------------------------------

namespace {

int positive_integer(core::MapReader& r, const char* key) {
  r.node(key);
  const int v = r.integer(key, 0);
  if (v <= 0) r.fail(key, "must be positive, got " + std::to_string(v));
  return v;
}

// {rows: R, cols: C, data: [R*C numbers]}, row-major.
std::vector<double> ros_matrix(core::MapReader& root, const char* key, int rows, int cols) {
  const std::string shape = std::to_string(rows) + "x" + std::to_string(cols);
  const YAML::Node n = root.node(key);
  if (!n.IsMap()) root.fail(key, "must be a " + shape + " matrix {rows, cols, data}");
  core::MapReader m(n, root.key_path(key), root.file());
  m.node("rows");
  m.node("cols");
  const int r = m.integer("rows", 0), c = m.integer("cols", 0);
  if (r != rows || c != cols)
    root.fail(key, "must be a " + shape + " matrix, got rows: " + std::to_string(r) + ", cols: " + std::to_string(c));
  const YAML::Node data = m.node("data");
  m.done();
  if (!data.IsSequence()) m.fail("data", "must be a list");
  if (data.size() != static_cast<std::size_t>(rows * cols))
    m.fail("data", "must have " + std::to_string(rows * cols) + " numbers, got " + std::to_string(data.size()));
  std::vector<double> v;
  v.reserve(data.size());
  for (std::size_t i = 0; i < data.size(); ++i)
    v.push_back(core::as_number(data[i], root.file(), core::index_key(m.key_path("data"), i)));
  return v;
}

}  // namespace

Intrinsics load_camera_info(const fs::path& file) {
  core::MapReader root(core::load_yaml_file(file), "", file.string());
  const int width = positive_integer(root, "image_width");
  const int height = positive_integer(root, "image_height");
  root.string("camera_name", "");
  const DistortionModel model = root.choice("distortion_model", kRosDistortionModelNames, DistortionModel::PlumbBob);
  root.node("distortion_model");  // required, though the choice has a fallback

  const std::vector<double> Kv = ros_matrix(root, "camera_matrix", 3, 3);
  std::array<double, 9> K{};
  std::copy(Kv.begin(), Kv.end(), K.begin());

  const int n = static_cast<int>(distortion_count(model));
  const YAML::Node dn = root.node("distortion_coefficients");
  if (dn.IsMap() && dn["cols"] && dn["cols"].IsScalar() && dn["cols"].Scalar() != std::to_string(n)) {
    root.fail("distortion_coefficients", "distortion_model '" + std::string(kRosDistortionModelNames.name(model)) +
                                             "' needs " + std::to_string(n) +
                                             " coefficients, got cols: " + dn["cols"].Scalar());
  }
  const std::vector<double> dist = ros_matrix(root, "distortion_coefficients", 1, n);
  // Written as I and [K | 0] for a monocular camera; not needed to undistort.
  root.optional_node("rectification_matrix");
  root.optional_node("projection_matrix");
  root.done();
  return make_intrinsics(file, width, height, K, dist, model, "distortion_coefficients");
}

void save_camera_info(const Intrinsics& k, const fs::path& file, const std::string& camera_name) {
  core::write_file_atomically(file, camera_info_text(k, camera_name));
}

std::string camera_info_text(const Intrinsics& k, const std::string& camera_name) {
  validate(k);
  const auto matrix = [](YAML::Emitter& out, const char* key, int rows, int cols, const std::vector<double>& data) {
    out << YAML::Key << key << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "rows" << YAML::Value << rows;
    out << YAML::Key << "cols" << YAML::Value << cols;
    out << YAML::Key << "data" << YAML::Value << YAML::Flow << data;
    out << YAML::EndMap;
  };
  YAML::Emitter out;
  out.SetDoublePrecision(17);  // max_digits10: doubles round-trip exactly
  out << YAML::BeginMap;
  out << YAML::Key << "image_width" << YAML::Value << k.width;
  out << YAML::Key << "image_height" << YAML::Value << k.height;
  out << YAML::Key << "camera_name" << YAML::Value << camera_name;
  matrix(out, "camera_matrix", 3, 3, {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0});
  out << YAML::Key << "distortion_model" << YAML::Value << std::string(kRosDistortionModelNames.name(k.model));
  matrix(out, "distortion_coefficients", 1, static_cast<int>(k.distortion.size()), k.distortion);
  matrix(out, "rectification_matrix", 3, 3, {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0});
  matrix(out, "projection_matrix", 3, 4, {k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0});
  out << YAML::EndMap;
  if (!out.good()) throw std::runtime_error("cannot write camera_info: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

}  // namespace smbc::calibration
