// The camera model: pinhole + OpenCV lens distortion + the camera's pose over the floor.
//
//   1. project: X_c = R X_w + t (camera_from_world); x = X_c.x / X_c.z, y = X_c.y / X_c.z;
//      distort with OpenCV's formulas (the same as cv::projectPoints, "Camera Calibration and
//      3D Reconstruction" in the OpenCV docs):
//        r2 = x^2 + y^2
//        radial = (1 + k1 r2 + k2 r2^2 + k3 r2^3) / (1 + k4 r2 + k5 r2^2 + k6 r2^3)
//        x' = x radial + 2 p1 x y + p2 (r2 + 2 x^2)
//        y' = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
//      u = fx x' + cx, v = fy y' + cy. Plumb bob is the rational model with k4 = k5 = k6 = 0.
//   2. undistort: the fixed-point iteration of cv::undistortPoints,
//        x <- (x_d - tangential(x)) / radial(x),
//      started at the distorted point and run until the step is below 1e-14 (normalised units,
//      about 1e-11 px) instead of cv's fixed 5 iterations.
//   3. backproject: the ray from the camera centre C = -R^T t along R^T (x, y, 1) meets the plane
//      z = h at s = (h - C.z) / d.z, kept if s > 0.
// Written out here rather than calling OpenCV per point: the renderer projects many points.
#include "smbc/calibration/camera_model.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace smbc::calibration {
namespace {

[[noreturn]] void invalid(const std::string& key, const std::string& what) {
  throw core::InputError::quantity("camera." + key, what);
}

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

const char* model_name(DistortionModel m) {
  switch (m) {
    case DistortionModel::Rational:
      return "rational";
    case DistortionModel::Fisheye:
      return "fisheye";
    case DistortionModel::PlumbBob:
      break;
  }
  return "plumb_bob";
}

void check_distortion(DistortionModel model, const std::vector<double>& d) {
  if (d.size() != distortion_count(model)) {
    invalid("distortion", std::string("the ") + model_name(model) + " model needs " +
                              std::to_string(distortion_count(model)) + " coefficients, got " +
                              std::to_string(d.size()));
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!std::isfinite(d[i]))
      invalid("distortion", "coefficient " + std::to_string(i) + " must be finite, got " + core::format_number(d[i]));
  }
}

// The lens: its model and all eight coefficients (plumb_bob/rational: k1 k2 p1 p2 k3 k4 k5 k6;
// fisheye: k1 k2 k3 k4), zeros past the model's count.
struct Lens {
  DistortionModel model = DistortionModel::PlumbBob;
  std::array<double, 8> c{};
  bool none() const {
    for (double v : c)
      if (v != 0.0) return false;
    return model != DistortionModel::Fisheye;  // a fisheye with zero coefficients still bends rays
  }
};

Lens lens_of(const Intrinsics& k) {
  Lens l;
  l.model = k.model;
  for (std::size_t i = 0; i < k.distortion.size() && i < l.c.size(); ++i) l.c[i] = k.distortion[i];
  return l;
}

// The equidistant (fisheye) model, as cv::fisheye: theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8),
// theta the angle of the ray from the optical axis; the point moves radially to theta_d.
double fisheye_theta_d(const std::array<double, 8>& c, double t) {
  const double t2 = t * t;
  return t * (1.0 + t2 * (c[0] + t2 * (c[1] + t2 * (c[2] + t2 * c[3]))));
}

// Normalised ideal coordinates -> normalised distorted coordinates (cv::projectPoints,
// cv::fisheye::projectPoints).
Eigen::Vector2d distort_normalised(const Lens& lens, const Eigen::Vector2d& p) {
  const std::array<double, 8>& c = lens.c;
  if (lens.model == DistortionModel::Fisheye) {
    const double r = p.norm();
    if (r < 1e-15) return p;
    return p * (fisheye_theta_d(c, std::atan(r)) / r);
  }
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = (1.0 + c[0] * r2 + c[1] * r4 + c[4] * r6) / (1.0 + c[5] * r2 + c[6] * r4 + c[7] * r6);
  return {x * radial + 2.0 * c[2] * x * y + c[3] * (r2 + 2.0 * x * x),
          y * radial + c[2] * (r2 + 2.0 * y * y) + 2.0 * c[3] * x * y};
}

// Fisheye inverse: Newton's method on theta_d(theta) = |pd|; NaN where no ray in front maps there.
Eigen::Vector2d undistort_fisheye(const std::array<double, 8>& c, const Eigen::Vector2d& pd) {
  const double rd = pd.norm();
  if (rd < 1e-15) return pd;
  double t = std::min(rd, 1.5);
  for (int i = 0; i < 50; ++i) {
    const double t2 = t * t;
    const double slope = 1.0 + t2 * (3.0 * c[0] + t2 * (5.0 * c[1] + t2 * (7.0 * c[2] + t2 * 9.0 * c[3])));
    if (!(slope > 0.0)) break;
    const double step = (fisheye_theta_d(c, t) - rd) / slope;
    t -= step;
    if (std::abs(step) < 1e-15) break;
  }
  if (!(t >= 0.0 && t < std::numbers::pi / 2.0) || std::abs(fisheye_theta_d(c, t) - rd) > 1e-10)
    return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  return pd * (std::tan(t) / rd);
}

// Normalised distorted coordinates -> normalised ideal coordinates (cv::undistortPoints'
// fixed-point iteration, run to convergence). NaN if it diverges.
Eigen::Vector2d undistort_normalised(const Lens& lens, const Eigen::Vector2d& pd) {
  if (lens.model == DistortionModel::Fisheye) return undistort_fisheye(lens.c, pd);
  const std::array<double, 8>& c = lens.c;
  constexpr int kMaxIterations = 200;
  constexpr double kTolerance = 1e-14;
  Eigen::Vector2d p = pd;
  for (int i = 0; i < kMaxIterations; ++i) {
    const double x = p.x(), y = p.y();
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double inv_radial = (1.0 + c[5] * r2 + c[6] * r4 + c[7] * r6) / (1.0 + c[0] * r2 + c[1] * r4 + c[4] * r6);
    const double dx = 2.0 * c[2] * x * y + c[3] * (r2 + 2.0 * x * x);
    const double dy = c[2] * (r2 + 2.0 * y * y) + 2.0 * c[3] * x * y;
    const Eigen::Vector2d next((pd.x() - dx) * inv_radial, (pd.y() - dy) * inv_radial);
    if (!next.allFinite()) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    const double step = (next - p).cwiseAbs().maxCoeff();
    p = next;
    if (step < kTolerance) return p;
  }
  // Not converged: accept only if the forward model reproduces the input (slow convergence).
  if ((distort_normalised(lens, p) - pd).cwiseAbs().maxCoeff() < 1e-10) return p;
  return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
}

void check_pose(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) throw core::InputError::quantity("camera_from_world", "must be finite");
  const Eigen::Matrix3d R = T.linear();
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (err > 1e-6 || R.determinant() < 0.0) {
    throw core::InputError::quantity(
        "camera_from_world", "rotation must be orthonormal with determinant +1 (|R^T R - I| = " +
                                 core::format_number(err) + ", det = " + core::format_number(R.determinant()) + ")");
  }
}

}  // namespace

std::size_t distortion_count(DistortionModel m) {
  switch (m) {
    case DistortionModel::Rational:
      return 8;
    case DistortionModel::Fisheye:
      return 4;
    case DistortionModel::PlumbBob:
      break;
  }
  return 5;
}

void validate(const Intrinsics& k) {
  if (k.width <= 0) invalid("width", "must be positive, got " + std::to_string(k.width));
  if (k.height <= 0) invalid("height", "must be positive, got " + std::to_string(k.height));
  if (!std::isfinite(k.fx) || k.fx <= 0.0) invalid("fx", "must be positive, got " + core::format_number(k.fx));
  if (!std::isfinite(k.fy) || k.fy <= 0.0) invalid("fy", "must be positive, got " + core::format_number(k.fy));
  if (!std::isfinite(k.cx)) invalid("cx", "must be finite, got " + core::format_number(k.cx));
  if (!std::isfinite(k.cy)) invalid("cy", "must be finite, got " + core::format_number(k.cy));
  check_distortion(k.model, k.distortion);
}

CameraModel::CameraModel(const Intrinsics& k, const Eigen::Isometry3d& camera_from_world)
    : k_(k), T_cw_(camera_from_world) {
  validate(k_);
  check_pose(T_cw_);
}

CameraModel CameraModel::from_rig(const OverheadRig& rig) {
  if (!std::isfinite(rig.height) || rig.height <= 0.0)
    invalid("height", "must be positive, got " + core::format_number(rig.height));
  if (!std::isfinite(rig.tilt) || rig.tilt < 0.0 || rig.tilt >= std::numbers::pi / 2.0) {
    invalid("tilt_deg", "must be in [0, 90), got " + core::format_number(deg(rig.tilt)));
  }
  if (!std::isfinite(rig.yaw)) invalid("yaw_deg", "must be finite, got " + core::format_number(deg(rig.yaw)));
  if (!std::isfinite(rig.hfov) || rig.hfov <= 0.0 || rig.hfov >= std::numbers::pi) {
    invalid("hfov_deg", "must be in (0, 180), got " + core::format_number(deg(rig.hfov)));
  }
  if (rig.width <= 0) invalid("width", "must be positive, got " + std::to_string(rig.width));
  if (rig.height_px <= 0) invalid("height_px", "must be positive, got " + std::to_string(rig.height_px));
  if (!rig.target.allFinite()) invalid("target", "must be finite");
  check_distortion(rig.model, rig.distortion);

  Intrinsics k;
  k.width = rig.width;
  k.height = rig.height_px;
  k.fx = (rig.width / 2.0) / std::tan(rig.hfov / 2.0);
  k.fy = k.fx;
  k.cx = (rig.width - 1) / 2.0;  // OpenCV: (0, 0) is the centre of the top-left pixel
  k.cy = (rig.height_px - 1) / 2.0;
  k.model = rig.model;
  k.distortion = rig.distortion;

  // Camera axes in the floor frame before the yaw (columns of world_from_camera): image x along
  // floor +x; the optical axis z tilted from straight down toward +y; y = z cross x (image down,
  // i.e. floor -y at tilt 0: the mirror).
  const double st = std::sin(rig.tilt), ct = std::cos(rig.tilt);
  const Eigen::Vector3d x_c(1.0, 0.0, 0.0);
  const Eigen::Vector3d z_c(0.0, st, -ct);
  const Eigen::Vector3d y_c = z_c.cross(x_c);  // (0, -cos, -sin)
  Eigen::Matrix3d R_wc;
  R_wc.col(0) = x_c;
  R_wc.col(1) = y_c;
  R_wc.col(2) = z_c;
  R_wc = Eigen::AngleAxisd(rig.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_wc;

  // The centre sits on the optical axis through the target, `height` above the floor.
  const Eigen::Vector3d target(rig.target.x(), rig.target.y(), 0.0);
  const Eigen::Vector3d centre = target - (rig.height / ct) * R_wc.col(2);

  Eigen::Isometry3d T_cw = Eigen::Isometry3d::Identity();
  T_cw.linear() = R_wc.transpose();
  T_cw.translation() = -R_wc.transpose() * centre;
  return CameraModel(k, T_cw);
}

Eigen::Vector3d CameraModel::position() const { return -(T_cw_.linear().transpose() * T_cw_.translation()); }

std::optional<Eigen::Vector2d> CameraModel::project_ideal(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d c = T_cw_.linear() * world + T_cw_.translation();
  if (!(c.z() > 0.0)) return std::nullopt;
  return Eigen::Vector2d(k_.fx * c.x() / c.z() + k_.cx, k_.fy * c.y() / c.z() + k_.cy);
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& world) const {
  const auto ideal = project_ideal(world);
  if (!ideal) return std::nullopt;
  return distort(*ideal);
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& ideal_pixel) const {
  const Eigen::Vector2d n((ideal_pixel.x() - k_.cx) / k_.fx, (ideal_pixel.y() - k_.cy) / k_.fy);
  const Eigen::Vector2d d = distort_normalised(lens_of(k_), n);
  return {k_.fx * d.x() + k_.cx, k_.fy * d.y() + k_.cy};
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& pixel) const {
  const Lens lens = lens_of(k_);
  if (lens.none()) return pixel;
  const Eigen::Vector2d n((pixel.x() - k_.cx) / k_.fx, (pixel.y() - k_.cy) / k_.fy);
  const Eigen::Vector2d u = undistort_normalised(lens, n);
  return {k_.fx * u.x() + k_.cx, k_.fy * u.y() + k_.cy};
}

std::optional<Eigen::Vector3d> CameraModel::backproject(const Eigen::Vector2d& pixel, double plane_z) const {
  const Lens lens = lens_of(k_);
  Eigen::Vector2d n((pixel.x() - k_.cx) / k_.fx, (pixel.y() - k_.cy) / k_.fy);
  if (!lens.none()) n = undistort_normalised(lens, n);
  if (!n.allFinite() || !std::isfinite(plane_z)) return std::nullopt;
  const Eigen::Matrix3d R_wc = T_cw_.linear().transpose();
  const Eigen::Vector3d dir = R_wc * Eigen::Vector3d(n.x(), n.y(), 1.0);
  const Eigen::Vector3d centre = position();
  if (std::abs(dir.z()) < 1e-12) return std::nullopt;
  const double s = (plane_z - centre.z()) / dir.z();
  if (!(s > 0.0)) return std::nullopt;
  return Eigen::Vector3d(centre + s * dir);
}

}  // namespace smbc::calibration
