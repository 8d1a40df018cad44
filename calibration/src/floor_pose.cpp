#include "smbc/calibration/floor_pose.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

namespace smbc::calibration {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& key, const std::string& what) {
  throw std::runtime_error(file.string() + ": key '" + key + "': " + what);
}

double number(const YAML::Node& n, const fs::path& file, const std::string& key) {
  if (!n || !n.IsScalar()) fail(file, key, n ? "must be a number" : "is required");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(file, key, "must be a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(file, key, "must be a finite number");
  return v;
}

YAML::Node load(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw std::runtime_error(file.string() + ": cannot read: no such file");
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file.string() + ": not valid YAML: " + e.msg);
  }
}

void only_keys(const YAML::Node& map, std::initializer_list<const char*> keys, const fs::path& file, const std::string& at) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    bool known = false;
    for (const char* key : keys) known |= k == key;
    if (!known) fail(file, at.empty() ? k : at + "." + k, "unknown key");
  }
}

}  // namespace

FloorTags load_floor_tags(const fs::path& file) {
  const YAML::Node root = load(file);
  if (!root.IsMap()) throw std::runtime_error(file.string() + ": must be a YAML map with 'tags'");
  only_keys(root, {"family", "tags"}, file, "");
  FloorTags out;
  if (root["family"]) out.family = root["family"].as<std::string>();
  const YAML::Node tags = root["tags"];
  if (!tags || !tags.IsSequence() || tags.size() == 0) fail(file, "tags", "must be a non-empty list of {id, x, y, yaw_deg, size}");
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const std::string at = "tags[" + std::to_string(i) + "]";
    const YAML::Node t = tags[i];
    if (!t.IsMap()) fail(file, at, "must be a map {id, x, y, yaw_deg, size}");
    only_keys(t, {"id", "x", "y", "yaw_deg", "size"}, file, at);
    FloorTag tag;
    const double id = number(t["id"], file, at + ".id");
    if (id < 0 || id != std::floor(id)) fail(file, at + ".id", "must be a non-negative integer");
    tag.id = static_cast<int>(id);
    tag.centre = {number(t["x"], file, at + ".x"), number(t["y"], file, at + ".y")};
    tag.yaw = t["yaw_deg"] ? number(t["yaw_deg"], file, at + ".yaw_deg") * std::numbers::pi / 180.0 : 0.0;
    tag.size = number(t["size"], file, at + ".size");
    if (!(tag.size > 0.0)) fail(file, at + ".size", "must be positive, got " + std::to_string(tag.size));
    for (const auto& other : out.tags)
      if (other.id == tag.id) fail(file, at + ".id", "id " + std::to_string(tag.id) + " is listed twice");
    out.tags.push_back(tag);
  }
  return out;
}

std::vector<FloorCorrespondence> load_point_pairs(const fs::path& file) {
  const YAML::Node root = load(file);
  const YAML::Node pts = root.IsMap() ? root["points"] : YAML::Node();
  if (!pts || !pts.IsSequence()) fail(file, "points", "must be a list of {pixel: [u, v], floor: [x, y]}");
  std::vector<FloorCorrespondence> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::string at = "points[" + std::to_string(i) + "]";
    if (!pts[i].IsMap()) fail(file, at, "must be a map {pixel, floor}");
    only_keys(pts[i], {"pixel", "floor"}, file, at);
    const YAML::Node px = pts[i]["pixel"], fl = pts[i]["floor"];
    if (!px || !px.IsSequence() || px.size() != 2) fail(file, at + ".pixel", "must be [u, v] in pixels");
    if (!fl || !fl.IsSequence() || (fl.size() != 2 && fl.size() != 3)) fail(file, at + ".floor", "must be [x, y] or [x, y, z] in metres");
    FloorCorrespondence c;
    c.pixel = {number(px[0], file, at + ".pixel[0]"), number(px[1], file, at + ".pixel[1]")};
    c.floor = {number(fl[0], file, at + ".floor[0]"), number(fl[1], file, at + ".floor[1]"),
               fl.size() == 3 ? number(fl[2], file, at + ".floor[2]") : 0.0};
    out.push_back(c);
  }
  return out;
}

FloorFit evaluate_floor_pose(const CameraModel& camera, const std::vector<FloorCorrespondence>& points) {
  FloorFit fit;
  fit.camera_from_world = camera.camera_from_world();
  fit.points = points.size();
  double px2 = 0.0, mm2 = 0.0;
  for (const auto& p : points) {
    const auto proj = camera.project(p.floor);
    const auto back = camera.backproject(p.pixel, p.floor.z());
    if (!proj || !back) throw std::runtime_error("a floor point is not in front of the camera");
    px2 += (*proj - p.pixel).squaredNorm();
    const double mm = 1000.0 * (*back - p.floor).norm();
    mm2 += mm * mm;
    fit.max_mm = std::max(fit.max_mm, mm);
  }
  if (!points.empty()) {
    fit.rms_px = std::sqrt(px2 / points.size());
    fit.rms_mm = std::sqrt(mm2 / points.size());
  }
  return fit;
}

FloorFit solve_floor_pose(const Intrinsics& k, const std::vector<FloorCorrespondence>& points) {
  if (points.size() < 4) throw std::runtime_error("the floor pose needs at least 4 points, got " + std::to_string(points.size()));
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const auto& p : points) {
    object.emplace_back(p.floor.x(), p.floor.y(), p.floor.z());
    image.emplace_back(p.pixel.x(), p.pixel.y());
  }
  // All on one line: no pose.
  const Eigen::Vector3d a = points.front().floor;
  double spread = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j)
      spread = std::max(spread, (points[i].floor - a).cross(points[j].floor - a).norm());
  if (spread < 1e-8) throw std::runtime_error("the floor points are all on one line: no pose can be fitted");

  // The lens is taken out with our camera model (any of its lens models), so that OpenCV solves a
  // plain pinhole problem on ideal pixels.
  const CameraModel lens(k, Eigen::Isometry3d::Identity());
  for (auto& px : image) {
    const Eigen::Vector2d ideal = lens.undistort({px.x, px.y});
    if (!ideal.allFinite()) throw std::runtime_error("a floor point's pixel is outside the lens model's range");
    px = {ideal.x(), ideal.y()};
  }
  const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Mat D;
  cv::Mat rvec, tvec;
  // SQPnP: globally optimal for planar and non-planar points alike. (OpenCV 4.6's IPPE returned a
  // wrong rotation for a camera looking straight down, where the rotation is pi about x.)
  if (!cv::solvePnP(object, image, K, D, rvec, tvec, false, cv::SOLVEPNP_SQPNP))
    throw std::runtime_error("the floor pose could not be solved");
  cv::solvePnPRefineLM(object, image, K, D, rvec, tvec);
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R.at<double>(r, c);
    T.translation()(r) = tvec.at<double>(r);
  }
  return evaluate_floor_pose(CameraModel(k, T), points);
}

}  // namespace smbc::calibration
