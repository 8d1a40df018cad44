// The overlay of `smbc run`; what it draws, in which order, is described in overlay.hpp.
#include "smbc/vision/overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace smbc::vision {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr int kShift = 4;  // sub-pixel bits of every line and polygon: 1/16 px
constexpr double kOne = 1 << kShift;
constexpr int kCircleSegments = 48;
constexpr int kRaySegments = 8;  // a ray of up to a metre bends visibly with the lens

const cv::Scalar kTracked{0, 220, 0};
const cv::Scalar kPredicted{0, 220, 255};
const cv::Scalar kRed{0, 0, 255};
const cv::Scalar kMiss{150, 150, 150};
const cv::Scalar kOa{255, 0, 255};   // F_obs and A
const cv::Scalar kDtg{255, 255, 0};  // F_atr and B
const cv::Scalar kWhite{255, 255, 255};
const cv::Scalar kBlack{0, 0, 0};
const cv::Scalar kTag{0, 165, 255};
const cv::Scalar kWindow{110, 110, 110};
const std::array<cv::Scalar, 4> kObstacleColours{{{255, 80, 0}, {0, 255, 255}, {200, 0, 120}, {0, 120, 255}}};
// Trails, goals and names: none of the colours above, so that a robot is not read as a status.
const std::array<cv::Scalar, 6> kRobotColours{
    {{180, 105, 255}, {255, 170, 110}, {255, 130, 200}, {140, 230, 240}, {114, 128, 250}, {170, 255, 170}}};

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("overlay: " + what);
}

cv::Point fixed(const Vector2d& px) {
  return {static_cast<int>(std::lround(px.x() * kOne)), static_cast<int>(std::lround(px.y() * kOne))};
}
cv::Point whole(const Vector2d& px) {
  return {static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))};
}

// A floor-frame point's distorted pixel. Points whose ideal pixel is far outside the image are
// refused: there the distortion polynomial may fold them back into it, and fixed-point pixels
// would overflow.
std::optional<Vector2d> pixel(const calibration::CameraModel& camera, const Vector3d& world) {
  const auto ideal = camera.project_ideal(world);
  if (!ideal) return std::nullopt;
  const auto& k = camera.intrinsics();
  const double margin = 0.5 * std::max(k.width, k.height);
  if (!(ideal->x() > -margin && ideal->x() < k.width + margin && ideal->y() > -margin &&
        ideal->y() < k.height + margin))
    return std::nullopt;
  return camera.distort(*ideal);
}

Vector3d at(const Vector2d& p, double z) { return {p.x(), p.y(), z}; }
Vector2d heading(double angle) { return {std::cos(angle), std::sin(angle)}; }

// The floor polyline through `points` at height z, broken where a point cannot be drawn.
void floor_polyline(cv::Mat& img, const calibration::CameraModel& camera, const std::vector<Vector2d>& points, double z,
                    const cv::Scalar& colour, int thickness, bool closed = false) {
  std::vector<cv::Point> run;
  std::vector<std::vector<cv::Point>> runs;
  for (const Vector2d& p : points) {
    if (const auto px = pixel(camera, at(p, z))) {
      run.push_back(fixed(*px));
    } else if (!run.empty()) {
      runs.push_back(std::move(run));
      run.clear();
    }
  }
  if (!run.empty()) runs.push_back(std::move(run));
  closed = closed && runs.size() == 1 && runs.front().size() == points.size();
  for (const auto& r : runs) {
    if (r.size() == 1)
      cv::line(img, r.front(), r.front(), colour, thickness, cv::LINE_AA, kShift);
    else
      cv::polylines(img, r, closed, colour, thickness, cv::LINE_AA, kShift);
  }
}

void floor_segment(cv::Mat& img, const calibration::CameraModel& camera, const Vector2d& a, const Vector2d& b, double z,
                   const cv::Scalar& colour, int thickness, int segments = 1) {
  std::vector<Vector2d> points;
  for (int i = 0; i <= segments; ++i) points.push_back(a + (b - a) * (static_cast<double>(i) / segments));
  floor_polyline(img, camera, points, z, colour, thickness);
}

// Arrows are short: drawn straight between their projected ends.
void floor_arrow(cv::Mat& img, const calibration::CameraModel& camera, const Vector2d& from, const Vector2d& to,
                 double z, const cv::Scalar& colour, int thickness) {
  const auto a = pixel(camera, at(from, z));
  const auto b = pixel(camera, at(to, z));
  if (a && b) cv::arrowedLine(img, fixed(*a), fixed(*b), colour, thickness, cv::LINE_AA, kShift, 0.25);
}

std::vector<Vector2d> circle(const Vector2d& centre, double radius) {
  std::vector<Vector2d> points;
  for (int i = 0; i < kCircleSegments; ++i)
    points.push_back(centre + radius * heading(2.0 * std::numbers::pi * i / kCircleSegments));
  return points;
}

int text_thickness(double scale) { return std::max(1, static_cast<int>(std::lround(scale / 0.45))); }

// Outlined in black, so that it reads on any floor.
void text(cv::Mat& img, const std::string& s, cv::Point origin, const cv::Scalar& colour, double scale) {
  const int t = text_thickness(scale);
  cv::putText(img, s, origin, cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, t + 2, cv::LINE_AA);
  cv::putText(img, s, origin, cv::FONT_HERSHEY_SIMPLEX, scale, colour, t, cv::LINE_AA);
}

// px, of a line of text above its baseline, and the gap below the baseline.
int text_height(double scale) {
  int baseline = 0;
  return cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, scale, text_thickness(scale), &baseline).height;
}
int text_descent(double scale) {
  int baseline = 0;
  cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, scale, text_thickness(scale), &baseline);
  return baseline;
}
int line_height(double scale) { return text_height(scale) + text_descent(scale) + text_thickness(scale) + 2; }

std::string fixed_text(const char* format, double v) {
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), format, v);
  return buf.data();
}

// Step 2: the fill mixed into the frame inside the outline only.
void draw_obstacle(cv::Mat& img, const ObstacleBlob& blob, double alpha) {
  if (blob.outline_px.size() < 3) return;
  const cv::Scalar colour = kObstacleColours[static_cast<std::size_t>(blob.colour_class) % kObstacleColours.size()];
  std::vector<cv::Point> poly, corners;
  for (const Vector2d& p : blob.outline_px) {
    poly.push_back(fixed(p));
    corners.push_back(whole(p));
  }
  const cv::Rect box =
      (cv::boundingRect(corners) + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect(0, 0, img.cols, img.rows);
  if (box.area() > 0 && alpha > 0.0) {
    cv::Mat roi = img(box);
    cv::Mat mask = cv::Mat::zeros(box.size(), CV_8UC1);
    const cv::Point offset(-box.x * static_cast<int>(kOne), -box.y * static_cast<int>(kOne));
    std::vector<cv::Point> local;
    for (const cv::Point& p : poly) local.push_back(p + offset);
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{local}, 255, cv::LINE_8, kShift);
    cv::Mat mixed;
    cv::addWeighted(roi, 1.0 - alpha, cv::Mat(box.size(), CV_8UC3, colour), alpha, 0.0, mixed);
    mixed.copyTo(roi, mask);
  }
  cv::polylines(img, poly, true, colour, 1, cv::LINE_AA, kShift);
}

// Step 3.
void draw_detection(cv::Mat& img, const calibration::TagDetection& d, double scale) {
  std::vector<cv::Point> quad;
  for (const Vector2d& c : d.corners) quad.push_back(fixed(c));
  cv::polylines(img, quad, true, kTag, 1, cv::LINE_AA, kShift);
  cv::circle(img, quad.front(), static_cast<int>(2 * kOne), kTag, cv::FILLED, cv::LINE_AA, kShift);
  text(img, std::to_string(d.id), whole(d.centre) + cv::Point(-4, 4), kTag, 0.8 * scale);
}

// Step 4: the range rays, from the pose the controller read them at.
void draw_rays(cv::Mat& img, const calibration::CameraModel& camera, const RobotOutput& r, double max_range, double z) {
  const Vector2d origin = r.command_pose.position();
  for (const control::RangeReading& ray : r.scan) {
    const Vector2d end = origin + (ray.hit ? ray.range : max_range) * heading(r.command_pose.yaw + ray.bearing);
    floor_segment(img, camera, origin, end, z, ray.hit ? kRed : kMiss, 1, kRaySegments);
    if (ray.hit)
      if (const auto px = pixel(camera, at(end, z)))
        cv::circle(img, fixed(*px), static_cast<int>(2 * kOne), kRed, cv::FILLED, cv::LINE_AA, kShift);
  }
}

void draw_goal(cv::Mat& img, const calibration::CameraModel& camera, const Vector2d& goal, const cv::Scalar& colour,
               double scale) {
  const auto px = pixel(camera, at(goal, 0.0));
  if (!px) return;
  const int arm = static_cast<int>(std::lround(14.0 * scale * kOne));
  const cv::Point c = fixed(*px);
  const int t = text_thickness(scale) + 1;
  for (const cv::Point d : {cv::Point(arm, arm), cv::Point(arm, -arm)}) {
    cv::line(img, c - d, c + d, kBlack, t + 2, cv::LINE_AA, kShift);
    cv::line(img, c - d, c + d, colour, t, cv::LINE_AA, kShift);
  }
}

// The weights as a bar: A from the left in OA's colour, B after it in DTG's.
void draw_weights_bar(cv::Mat& img, cv::Point origin, double a, double b, double scale) {
  const int w = static_cast<int>(std::lround(80.0 * scale));
  const int h = std::max(3, static_cast<int>(std::lround(8.0 * scale)));
  const int wa = static_cast<int>(std::lround(w * std::clamp(a, 0.0, 1.0)));
  const int wb = static_cast<int>(std::lround(w * std::clamp(b, 0.0, 1.0)));
  cv::rectangle(img, cv::Rect(origin.x - 1, origin.y - 1, w + 2, h + 2), kBlack, cv::FILLED);
  if (wa > 0) cv::rectangle(img, cv::Rect(origin.x, origin.y, wa, h), kOa, cv::FILLED);
  if (wb > 0) cv::rectangle(img, cv::Rect(origin.x + wa, origin.y, std::min(wb, w - wa), h), kDtg, cv::FILLED);
}

struct RobotStyle {
  cv::Scalar colour;  // the robot's own
  int thickness = 1;
  double text_scale = 0.45;
  bool selected = false;
};

void draw_robot(cv::Mat& img, const calibration::CameraModel& camera, const PipelineRobot& robot, const RobotOutput& r,
                const OverlayParams& params, double max_range, const RobotStyle& style) {
  const double z = robot.tag.height;
  const double radius = robot.config.body_radius;
  const control::ControlTrace& trace = r.control.trace;
  draw_goal(img, camera, robot.goal, style.colour, style.text_scale);
  if (params.rays) draw_rays(img, camera, r, max_range, params.ray_height);

  const cv::Scalar status = r.status == TrackStatus::Tracked ? kTracked : kPredicted;
  const Vector2d centre = r.pose.position();
  if (style.selected) floor_polyline(img, camera, circle(centre, 1.3 * radius), z, kWhite, style.thickness, true);
  floor_polyline(img, camera, circle(centre, radius), z, status, style.thickness + 1, true);
  floor_segment(img, camera, centre, centre + radius * heading(r.pose.yaw), z, status, style.thickness + 1);

  // What the controller decided, from where it decided it.
  const Vector2d from = r.command_pose.position();
  if (!trace.goal_reached) {
    floor_segment(img, camera, from, from + params.phi_ref_length * heading(trace.phi_ref), z, kWhite, style.thickness);
    floor_arrow(img, camera, from, from + params.arrow_length * heading(trace.f_atr_dir), z, kDtg, style.thickness + 1);
  }
  if (trace.f_obs > 0.0)
    floor_arrow(img, camera, from, from + params.arrow_length * heading(trace.f_obs_dir), z, kOa, style.thickness + 1);

  // The label to the right of the body as the image shows it.
  const auto c = pixel(camera, at(centre, z));
  if (!c) return;
  double right = c->x();
  for (const Vector2d& p : circle(centre, radius))
    if (const auto px = pixel(camera, at(p, z))) right = std::max(right, px->x());
  const double s = style.text_scale;
  const int lh = line_height(s);
  cv::Point o(static_cast<int>(std::lround(right + 8.0 * s)), static_cast<int>(std::lround(c->y())) - lh / 2);
  const std::string name =
      robot.name + " " + std::string(kTrackStatusNames.name(r.status)) + (trace.goal_reached ? " at goal" : "");
  text(img, name, o, style.colour, s);
  o.y += lh;
  text(img, fixed_text("A %.2f", trace.a) + fixed_text("  B %.2f", trace.b), o, kWhite, s);
  draw_weights_bar(img, o + cv::Point(0, lh / 3), trace.a, trace.b, s);
  o.y += lh + lh / 2;
  text(img, fixed_text("v %.2f m/s", trace.v_ref) + fixed_text("  |F| %.3g", trace.f_obs), o, kWhite, s);
}

void draw_lost(cv::Mat& img, const calibration::CameraModel& camera, const PipelineRobot& robot,
               const control::Pose2& last, double scale) {
  const auto px = pixel(camera, at(last.position(), robot.tag.height));
  if (!px) return;
  const std::string s = robot.name + " LOST";
  int baseline = 0;
  const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, text_thickness(scale), &baseline);
  text(img, s, whole(*px) + cv::Point(-size.width / 2, size.height / 2), kRed, scale);
}

}  // namespace

void validate(const OverlayParams& p) {
  check(p.trail_length >= 0 && p.trail_length <= 100000, "trail_length: must be 0..100000");
  check(std::isfinite(p.ray_height) && p.ray_height >= 0.0, "ray_height: must be a non-negative number");
  check(std::isfinite(p.arrow_length) && p.arrow_length > 0.0, "arrow_length: must be a positive number");
  check(std::isfinite(p.phi_ref_length) && p.phi_ref_length > 0.0, "phi_ref_length: must be a positive number");
  check(p.fill_alpha >= 0.0 && p.fill_alpha <= 1.0, "fill_alpha: must be in [0, 1]");
  check(std::isfinite(p.text_scale) && p.text_scale >= 0.0, "text_scale: must be a non-negative number");
}

cv::Scalar robot_colour(std::size_t robot) { return kRobotColours[robot % kRobotColours.size()]; }

Overlay::Overlay(const calibration::CameraModel& camera, std::vector<PipelineRobot> robots, core::RayLayout sensor,
                 OverlayParams params)
    : camera_(camera),
      robots_(std::move(robots)),
      sensor_(std::move(sensor)),
      params_(params),
      tracks_(robots_.size()) {
  validate(params_);
  text_scale_ = params_.text_scale > 0.0 ? params_.text_scale : 0.45 * camera_.intrinsics().height / 720.0;
  header_height_ = line_height(text_scale_) + 6;  // 3 px above and below a line, its outline included
}

void Overlay::set_goal(std::size_t robot, const Eigen::Vector2d& goal) { robots_.at(robot).goal = goal; }

void Overlay::clear() {
  for (Track& t : tracks_) t = {};
}

void Overlay::draw(cv::Mat& bgr, const FrameOutput& out, int selected_robot) {
  const auto& k = camera_.intrinsics();
  check(!bgr.empty() && bgr.type() == CV_8UC3, "expected a CV_8UC3 (BGR) image");
  check(bgr.cols == k.width && bgr.rows == k.height,
        "the image is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
            " px but the calibration is for " + std::to_string(k.width) + "x" + std::to_string(k.height) + " px");
  check(out.robots.size() == robots_.size(), "the frame's output has " + std::to_string(out.robots.size()) +
                                                 " robots, the overlay " + std::to_string(robots_.size()));
  // Step 1.
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const RobotOutput& r = out.robots[i];
    if (r.status == TrackStatus::Lost) continue;
    Track& t = tracks_[i];
    t.last = r.pose;
    t.trail.push_back(r.pose.position());
    while (t.trail.size() > static_cast<std::size_t>(params_.trail_length)) t.trail.pop_front();
  }
  // Steps 2-3.
  if (params_.obstacles)
    for (const ObstacleBlob& blob : out.obstacles) draw_obstacle(bgr, blob, params_.fill_alpha);
  if (params_.windows)
    for (const auto* rects : {&out.windows, &out.bands})
      for (const cv::Rect& w : *rects) cv::rectangle(bgr, w, kWindow, 1);
  if (params_.detections)
    for (const auto& d : out.detections) draw_detection(bgr, d, text_scale_);
  // Step 4: trails under every robot, the selected robot last (on top).
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const Track& t = tracks_[i];
    const std::vector<Vector2d> trail(t.trail.begin(), t.trail.end());
    floor_polyline(bgr, camera_, trail, robots_[i].tag.height, robot_colour(i),
                   static_cast<int>(i) == selected_robot ? 2 : 1);
  }
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < robots_.size(); ++i)
    if (static_cast<int>(i) != selected_robot) order.push_back(i);
  if (selected_robot >= 0 && static_cast<std::size_t>(selected_robot) < robots_.size())
    order.push_back(static_cast<std::size_t>(selected_robot));
  for (const std::size_t i : order) {
    const RobotOutput& r = out.robots[i];
    if (r.status == TrackStatus::Lost) {
      if (tracks_[i].last) draw_lost(bgr, camera_, robots_[i], *tracks_[i].last, text_scale_);
      continue;
    }
    const bool selected = static_cast<int>(i) == selected_robot;
    draw_robot(bgr, camera_, robots_[i], r, params_, sensor_.max_range,
               {robot_colour(i), selected ? 2 : 1, text_scale_, selected});
  }
  // Step 5.
  cv::Mat band = bgr.rowRange(0, std::min(header_height_, bgr.rows));
  band.convertTo(band, -1, 0.3);
  const auto count = [&](TrackStatus s) {
    return std::to_string(
        std::count_if(out.robots.begin(), out.robots.end(), [&](const RobotOutput& r) { return r.status == s; }));
  };
  std::string header = fixed_text("t %.3f s", out.t) + "   tracked " + count(TrackStatus::Tracked) + "  predicted " +
                       count(TrackStatus::Predicted) + "  lost " + count(TrackStatus::Lost) + "   tags " +
                       std::to_string(out.detections.size()) + "   obstacles " + std::to_string(out.obstacles.size());
  if (out.whole_frame) header += "   whole frame";
  if (selected_robot >= 0 && static_cast<std::size_t>(selected_robot) < robots_.size())
    header += "   selected " + robots_[static_cast<std::size_t>(selected_robot)].name;
  text(bgr, header, cv::Point(6, 3 + text_thickness(text_scale_) + text_height(text_scale_)), kWhite, text_scale_);
}

}  // namespace smbc::vision
