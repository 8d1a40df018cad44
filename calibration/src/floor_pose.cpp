#include "smbc/calibration/floor_pose.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

#include "smbc/core/angle.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/yaml_reader.hpp"

namespace smbc::calibration {

namespace fs = std::filesystem;

FloorTags load_floor_tags(const fs::path& path) {
  const std::string file = path.string();
  core::MapReader root(core::load_yaml_file(path), "", file);
  FloorTags out;
  out.family = root.string("family", out.family);
  const YAML::Node tags = root.node("tags");
  if (!tags.IsSequence() || tags.size() == 0)
    root.fail("tags", "must be a non-empty list of {id, x, y, yaw_deg, size}");
  root.done();
  for (std::size_t i = 0; i < tags.size(); ++i) {
    core::MapReader t(tags[i], core::index_key("tags", i), file);
    FloorTag tag;
    const double id = t.number("id");
    if (id < 0 || id != std::floor(id) || id > 1e9) t.fail("id", "must be a non-negative integer");
    tag.id = static_cast<int>(id);
    tag.centre = {t.number("x"), t.number("y")};
    tag.yaw = core::deg_to_rad(t.number("yaw_deg", 0.0));
    tag.size = t.number("size");
    if (!(tag.size > 0.0)) t.fail("size", "must be positive, got " + core::format_number(tag.size));
    t.done();
    for (const auto& other : out.tags)
      if (other.id == tag.id) t.fail("id", "id " + std::to_string(tag.id) + " is listed twice");
    out.tags.push_back(tag);
  }
  return out;
}

std::vector<FloorCorrespondence> load_point_pairs(const fs::path& path) {
  const std::string file = path.string();
  core::MapReader root(core::load_yaml_file(path), "", file);
  const YAML::Node pts = root.node("points");
  if (!pts.IsSequence()) root.fail("points", "must be a list of {pixel: [u, v], floor: [x, y]}");
  root.done();
  std::vector<FloorCorrespondence> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    core::MapReader r(pts[i], core::index_key("points", i), file);
    const YAML::Node px = r.node("pixel"), fl = r.node("floor");
    if (!px.IsSequence() || px.size() != 2) r.fail("pixel", "must be [u, v] in pixels");
    if (!fl.IsSequence() || (fl.size() != 2 && fl.size() != 3))
      r.fail("floor", "must be [x, y] or [x, y, z] in metres");
    r.done();
    const std::string pk = r.key_path("pixel"), fk = r.key_path("floor");
    FloorCorrespondence c;
    c.pixel = core::read_point(px, file, pk);
    c.floor = {core::as_number(fl[0], file, fk + "[0]"), core::as_number(fl[1], file, fk + "[1]"),
               fl.size() == 3 ? core::as_number(fl[2], file, fk + "[2]") : 0.0};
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
