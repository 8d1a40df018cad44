#include "smbc/vision/regions_of_interest.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "smbc/calibration/tag_family.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::vision {

void validate(const RoiParams& p) {
  if (p.full_frame_every < 1)
    throw core::InputError::quantity("roi.full_frame_every", "must be at least 1, got " + std::to_string(p.full_frame_every));
  if (p.lost_search_every < 1)
    throw core::InputError::quantity("roi.lost_search_every",
                                     "must be at least 1, got " + std::to_string(p.lost_search_every));
  if (!(p.margin >= 0.0) || !std::isfinite(p.margin))
    throw core::InputError::quantity("roi.margin", "must be a non-negative number");
  if (p.pad_px < 0) throw core::InputError::quantity("roi.pad_px", "must not be negative");
  if (!(p.quad_decimate >= 1.0)) throw core::InputError::quantity("roi.quad_decimate", "must be at least 1");
  if (p.upsample < 1 || p.upsample > 4)
    throw core::InputError::quantity("roi.upsample", "must be 1, 2, 3 or 4, got " + std::to_string(p.upsample));
}

cv::Rect search_window(const calibration::CameraModel& camera, const control::Pose2& robot, const TagMount& mount,
                       const RoiParams& params) {
  const auto corners = calibration::tag_corners(tag_centre_of(robot, mount), robot.yaw + mount.yaw,
                                                mount.size + 2.0 * params.margin, mount.height);
  double umin = INFINITY, vmin = INFINITY, umax = -INFINITY, vmax = -INFINITY;
  for (const auto& c : corners) {
    const auto px = camera.project(c);
    if (!px || !px->allFinite()) return {};
    umin = std::min(umin, px->x());
    umax = std::max(umax, px->x());
    vmin = std::min(vmin, px->y());
    vmax = std::max(vmax, px->y());
  }
  const auto& k = camera.intrinsics();
  const double lo_u = std::max(0.0, std::floor(umin) - params.pad_px);
  const double lo_v = std::max(0.0, std::floor(vmin) - params.pad_px);
  const double hi_u = std::min<double>(k.width, std::ceil(umax) + 1 + params.pad_px);
  const double hi_v = std::min<double>(k.height, std::ceil(vmax) + 1 + params.pad_px);
  if (hi_u <= lo_u || hi_v <= lo_v) return {};
  return {static_cast<int>(lo_u), static_cast<int>(lo_v), static_cast<int>(hi_u - lo_u), static_cast<int>(hi_v - lo_v)};
}

std::vector<cv::Rect> merge_windows(std::vector<cv::Rect> windows) {
  std::erase_if(windows, [](const cv::Rect& r) { return r.empty(); });
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < windows.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < windows.size(); ++j)
        if ((windows[i] & windows[j]).area() > 0) {
          windows[i] |= windows[j];
          windows.erase(windows.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
  }
  return windows;
}

int sweep_overlap_px(const calibration::CameraModel& camera, std::span<const TagMount> mounts, const RoiParams& params) {
  const auto& k = camera.intrinsics();
  const bool across_u = k.width >= k.height;  // the bands' edges cross the long side
  constexpr int kSamples = 9;                 // per image side, corners and edges included
  int widest = 0;
  for (const TagMount& m : mounts) {
    RoiParams border = params;
    border.margin = m.size / 8.0;
    const TagMount centred{m.id, m.size, Eigen::Vector2d::Zero(), 0.0, m.height};
    for (int i = 0; i < kSamples; ++i)
      for (int j = 0; j < kSamples; ++j) {
        const Eigen::Vector2d px(k.width * i / (kSamples - 1.0), k.height * j / (kSamples - 1.0));
        const auto at = camera.backproject(px, m.height);
        if (!at) continue;
        const cv::Rect w = search_window(camera, {at->x(), at->y(), M_PI / 4.0}, centred, border);
        widest = std::max(widest, across_u ? w.width : w.height);
      }
  }
  return widest;
}

cv::Rect sweep_band(cv::Size image, int every, std::uint64_t frame, int overlap_px) {
  const bool across_u = image.width >= image.height;
  const int side = across_u ? image.width : image.height;
  const int bands = std::clamp(side / std::max(overlap_px, 1), 1, std::max(every, 1));
  const int b = static_cast<int>(frame % static_cast<std::uint64_t>(std::max(every, 1)));
  if (b >= bands) return {};
  const int lo = std::max(0, static_cast<int>(static_cast<std::int64_t>(side) * b / bands) - overlap_px);
  const int hi = static_cast<int>(static_cast<std::int64_t>(side) * (b + 1) / bands);
  return across_u ? cv::Rect(lo, 0, hi - lo, image.height) : cv::Rect(0, lo, image.width, hi - lo);
}

std::vector<calibration::TagDetection> detect_in_windows(const calibration::TagDetector& detector, const cv::Mat& gray,
                                                         std::span<const cv::Rect> windows, int upsample) {
  if (upsample < 1) throw std::invalid_argument("detect_in_windows: upsample must be at least 1");
  std::vector<calibration::TagDetection> out;
  cv::Mat enlarged;
  const double s = upsample;
  for (const cv::Rect& w : windows) {
    // cv::resize puts the centre of enlarged pixel u at (u + 0.5) / s - 0.5 of the window's.
    const auto back = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d {
      return {(p.x() + 0.5) / s - 0.5 + w.x, (p.y() + 0.5) / s - 0.5 + w.y};
    };
    if (upsample > 1) cv::resize(gray(w), enlarged, cv::Size(), s, s, cv::INTER_CUBIC);
    for (auto d : detector.detect(upsample > 1 ? enlarged : gray(w))) {
      for (auto& c : d.corners) c = back(c);
      d.centre = back(d.centre);
      out.push_back(d);
    }
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

void merge_detections(std::vector<calibration::TagDetection>& base,
                      const std::vector<calibration::TagDetection>& extra) {
  const std::size_t n = base.size();
  for (const auto& e : extra) {
    const bool known = std::any_of(base.begin(), base.begin() + static_cast<std::ptrdiff_t>(n), [&](const auto& b) {
      return b.id == e.id && (b.centre - e.centre).norm() < 2.0;
    });
    if (!known) base.push_back(e);
  }
  std::stable_sort(base.begin(), base.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
}

}  // namespace smbc::vision
