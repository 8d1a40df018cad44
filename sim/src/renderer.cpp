#include "smbc/sim/renderer.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/core/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace smbc::sim {

using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr int kShift = 4;  // fillPoly sub-pixel bits: 1/16 px
constexpr double kOne = 1 << kShift;
// canvas px: cv::fillPoly with LINE_AA draws a polygon as if each edge lay this much farther out
// (measured on OpenCV 4.6: a 10 px wide band comes out with 11.4 px of coverage at every sub-pixel
// phase). Polygons are drawn this much inside their outline, so that obstacles, bodies and tags'
// quiet squares have their true size in the image.
constexpr double kAntialiasGrowth = 0.70;
constexpr double kGainOne = 160.0;  // 8-bit gain that means 1
constexpr int kNoiseMargin = 97;     // noise pool border: offsets per frame in [0, 97)^2

cv::Scalar scalar(const Bgr& c, double gain = 1.0) {
  return {std::clamp(c[0] * gain, 0.0, 255.0), std::clamp(c[1] * gain, 0.0, 255.0), std::clamp(c[2] * gain, 0.0, 255.0)};
}

// Counter-clockwise outline on the floor.
std::vector<Vector2d> ccw(std::vector<Vector2d> pts) {
  if (core::signed_area2(pts) < 0.0) std::reverse(pts.begin(), pts.end());
  return pts;
}

struct Item {
  double key = 0.0;  // squared distance to the camera: larger first
  std::vector<Vector2d> outline;
  double height = 0.0;
  Bgr colour{};
  const RobotState* robot = nullptr;
};

}  // namespace

void validate(const RenderParams& p) {
  auto bad = [](const std::string& key, const std::string& what) {
    throw core::InputError::quantity("render." + key, what);
  };
  if (p.supersample < 1 || p.supersample > 4) bad("supersample", "must be 1..4, got " + std::to_string(p.supersample));
  if (!(p.grid_spacing >= 0.0) || !std::isfinite(p.grid_spacing)) bad("grid_spacing", "must be a non-negative number");
  // Finer lines would take forever to draw and be a grey floor.
  if (p.grid_spacing > 0.0 && p.grid_spacing < 0.01) bad("grid_spacing", "must be 0 (no lines) or at least 0.01 m");
  if (!(p.light_gradient >= 0.0 && p.light_gradient < 1.0)) bad("light_gradient", "must be in [0, 1)");
  if (!(p.vignetting >= 0.0 && p.vignetting < 1.0)) bad("vignetting", "must be in [0, 1)");
  if (!(p.noise_std >= 0.0) || !std::isfinite(p.noise_std)) bad("noise_std", "must be a non-negative number");
  if (!(p.defocus_sigma >= 0.0) || !std::isfinite(p.defocus_sigma)) bad("defocus_sigma", "must be a non-negative number");
  if (!(p.exposure >= 0.0 && p.exposure < 1.0)) bad("exposure", "must be in [0, 1) s");
  if (p.motion_samples < 1 || p.motion_samples > 32) bad("motion_samples", "must be 1..32");
  if (p.jpeg_quality < 0 || p.jpeg_quality > 100) bad("jpeg_quality", "must be 0 (off) or 1..100");
  if (p.distractors < 0 || p.distractors > 1000) bad("distractors", "must be 0..1000");
}

namespace {

// Pattern coordinates (col, row in cells, from the pattern's top-left corner) to the floor frame.
struct TagFrame {
  Vector2d centre, right, up;
  double cell = 0.0;
  int width = 0;  // total_width
  double z = 0.0;
  Vector3d at(double col, double row) const {
    const Vector2d p = centre + right * (col - width / 2.0) * cell + up * (width / 2.0 - row) * cell;
    return {p.x(), p.y(), z};
  }
};

// A tag of `size` (at width_at_border) centred at `centre` on the plane z, its top row facing up_yaw.
TagFrame tag_frame(const Vector2d& centre, double up_yaw, double size, const calibration::TagImage& t, double z) {
  TagFrame f;
  f.centre = centre;
  f.up = Vector2d(std::cos(up_yaw), std::sin(up_yaw));
  f.right = Vector2d(std::sin(up_yaw), -std::cos(up_yaw));
  f.cell = size / t.width_at_border;
  f.width = t.total_width;
  f.z = z;
  return f;
}

// The centre of a robot's tag on the floor: its offset turned with the robot.
Vector2d tag_centre(const RobotState& r) {
  const double c = std::cos(r.pose.yaw), s = std::sin(r.pose.yaw);
  const Vector2d off = r.look.tag.offset;
  return {r.pose.x + c * off.x() - s * off.y(), r.pose.y + s * off.x() + c * off.y()};
}

}  // namespace

std::array<Vector3d, 4> tag_corners(const RobotState& robot) {
  return calibration::tag_corners(tag_centre(robot), robot.pose.yaw + robot.look.tag.yaw, robot.look.tag.size,
                                  robot.look.height);
}

void validate_tag_fits(const RobotLook& look, double body_radius, const std::string& what) {
  const calibration::TagImage t = calibration::tag_image(look.tag.family, look.tag.id);
  if (!(look.tag.size > 0.0) || !std::isfinite(look.tag.size))
    throw core::InputError::quantity(what + ".size", "must be positive");
  const double cell = look.tag.size / t.width_at_border;
  const double half_diagonal = (t.total_width + 2) * cell / 2.0 * std::numbers::sqrt2;  // with the quiet border
  if (half_diagonal + look.tag.offset.norm() > body_radius + 1e-12)
    throw core::InputError::quantity(
        what, "a " + std::to_string(look.tag.size) + " m " + look.tag.family +
                  " tag with its quiet border does not fit on a robot of radius " + std::to_string(body_radius) +
                  " m (largest: " +
                  std::to_string((body_radius - look.tag.offset.norm()) / std::numbers::sqrt2 * 2.0 /
                                 (t.total_width + 2) * t.width_at_border) +
                  " m)");
}

Renderer::Renderer(const calibration::CameraModel& camera, const RenderParams& params)
    : camera_(camera), params_(params) {
  validate(params_);
  const auto& k = camera_.intrinsics();
  const bool distorted = k.model == calibration::DistortionModel::Fisheye ||
                         std::any_of(k.distortion.begin(), k.distortion.end(), [](double d) { return d != 0.0; });
  if (!distorted) {
    canvas_origin_ = {0.0, 0.0};
    ideal_size_ = {k.width, k.height};
  } else {
    // Ideal pixels of every output pixel; their bounding box is the ideal image to draw, but at
    // most half an image beyond each edge: a wide fisheye sends its periphery toward infinity on
    // the ideal plane. Pixels past that (or whose ray does not exist) show the floor colour.
    const double lo_u = -0.5 * k.width, hi_u = 1.5 * k.width, lo_v = -0.5 * k.height, hi_v = 1.5 * k.height;
    cv::Mat mx(k.height, k.width, CV_32FC1), my(k.height, k.width, CV_32FC1);
    double umin = 1e18, vmin = 1e18, umax = -1e18, vmax = -1e18;
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        Vector2d u = camera_.undistort(Vector2d(x, y));
        if (!u.allFinite() || u.x() < lo_u || u.x() > hi_u || u.y() < lo_v || u.y() > hi_v) u = Vector2d(-1e6, -1e6);
        else {
          umin = std::min(umin, u.x());
          umax = std::max(umax, u.x());
          vmin = std::min(vmin, u.y());
          vmax = std::max(vmax, u.y());
        }
        mx.at<float>(y, x) = static_cast<float>(u.x());
        my.at<float>(y, x) = static_cast<float>(u.y());
      }
    }
    if (umin > umax)
      throw core::InputError::quantity("render", "the camera's lens maps no pixel to a ray in front of it");
    canvas_origin_ = {std::floor(umin) - 2.0, std::floor(vmin) - 2.0};
    ideal_size_ = {static_cast<int>(std::ceil(umax) - canvas_origin_.x) + 3,
                   static_cast<int>(std::ceil(vmax) - canvas_origin_.y) + 3};
    mx -= canvas_origin_.x;
    my -= canvas_origin_.y;
    cv::convertMaps(mx, my, map1_, map2_, CV_16SC2);
  }
  // Gain: a left-to-right gradient times a radial vignetting, in 8 bits with kGainOne = 1 (the
  // gain stays within [0.6, 1.5]): multiplying 8-bit images is an order of magnitude faster than float.
  gain_.create(k.height, k.width, CV_8UC3);
  const double cx = (k.width - 1) / 2.0, cy = (k.height - 1) / 2.0;
  const double r2max = cx * cx + cy * cy;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      const double grad = 1.0 + params_.light_gradient * (k.width > 1 ? x / double(k.width - 1) - 0.5 : 0.0);
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max;
      const auto g = cv::saturate_cast<std::uint8_t>(kGainOne * grad * (1.0 - params_.vignetting * r2));
      gain_.at<cv::Vec3b>(y, x) = {g, g, g};
    }
  }
  if (params_.noise_std > 0.0) {
    noise_.create(k.height + kNoiseMargin, k.width + kNoiseMargin, CV_16SC3);
    cv::RNG rng(params_.seed * 104729u + 3u);
    rng.fill(noise_, cv::RNG::NORMAL, 0.0, params_.noise_std);
  }
}

const calibration::TagImage& Renderer::tag(const TagSpec& spec) const {
  for (const auto& t : tags_)
    if (t.family == spec.family && t.id == spec.id) return t;
  tags_.push_back(calibration::tag_image(spec.family, spec.id));
  return tags_.back();
}

struct Renderer::Canvas {
  const Renderer& r;
  cv::Mat& img;
  double s;  // supersample

  // Floor-frame point to canvas coordinates (pixel centres at integers).
  std::optional<cv::Point2d> at(const Vector3d& p) const {
    const auto ideal = r.camera_.project_ideal(p);
    if (!ideal) return std::nullopt;
    const Vector2d& u = *ideal;
    return cv::Point2d(s * (u.x() - r.canvas_origin_.x + 0.5) - 0.5, s * (u.y() - r.canvas_origin_.y + 0.5) - 0.5);
  }

  void fill(const std::vector<Vector3d>& pts, const cv::Scalar& colour) const {
    std::vector<Vector2d> outline;
    outline.reserve(pts.size());
    for (const auto& p : pts) {
      const auto c = at(p);
      if (!c) return;
      outline.emplace_back(c->x, c->y);
    }
    const std::vector<Vector2d> inside = core::offset_polygon(outline, -kAntialiasGrowth);
    // Narrower than the growth (a side seen edge-on): the offset turns inside out; its coverage is
    // below a pixel's, so it is left out rather than drawn inverted.
    if (inside.size() < 3 || core::signed_area2(inside) * core::signed_area2(outline) <= 0.0) return;
    std::vector<cv::Point> poly;
    poly.reserve(inside.size());
    for (const Vector2d& c : inside)
      poly.emplace_back(static_cast<int>(std::lround(c.x() * kOne)), static_cast<int>(std::lround(c.y() * kOne)));
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, colour, cv::LINE_AA, kShift);
  }

  // A vertical prism: the sides that face the camera, shaded, then the top.
  void prism(const std::vector<Vector2d>& outline, double height, const Bgr& colour, const Vector3d& cam) const {
    const std::vector<Vector2d> o = ccw(outline);
    const std::size_t n = o.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2d& a = o[i];
      const Vector2d& b = o[(i + 1) % n];
      const Vector2d e = b - a;
      const Vector2d normal = Vector2d(e.y(), -e.x()).normalized();  // outward for ccw
      const Vector2d mid = 0.5 * (a + b);
      if (normal.dot(cam.head<2>() - mid) <= 0.0) continue;
      const double shade = 0.55 + 0.25 * normal.dot(Vector2d(-0.6, 0.8));  // light from the upper left
      fill({{a.x(), a.y(), 0.0}, {b.x(), b.y(), 0.0}, {b.x(), b.y(), height}, {a.x(), a.y(), height}},
           scalar(colour, shade));
    }
    std::vector<Vector3d> top;
    for (const auto& p : o) top.emplace_back(p.x(), p.y(), height);
    fill(top, scalar(colour));
  }

  // A tag lying on the plane of `f`: a white quiet square one cell wide, then the pattern.
  void tag(const TagFrame& f, const calibration::TagImage& t) const {
    const int w = t.total_width;
    fill({f.at(-1, w + 1), f.at(w + 1, w + 1), f.at(w + 1, -1), f.at(-1, -1)}, cv::Scalar(255, 255, 255));
    // Texture of the pattern at about one texel per canvas pixel, mapped by the plane's homography.
    const auto c0 = at(f.at(0, 0)), c1 = at(f.at(w, 0)), c2 = at(f.at(w, w)), c3 = at(f.at(0, w));
    if (!c0 || !c1 || !c2 || !c3) return;
    const double cell_px = cv::norm(*c1 - *c0) / w;
    const int k = std::clamp(static_cast<int>(std::lround(cell_px)), 1, 32);
    cv::Mat cells(w, w, CV_8UC1, const_cast<std::uint8_t*>(t.cells.data()));
    cv::Mat tex1, tex;
    cv::resize(cells, tex1, cv::Size(w * k, w * k), 0, 0, cv::INTER_NEAREST);
    cv::cvtColor(tex1, tex, cv::COLOR_GRAY2BGR);
    const double e = w * k - 0.5;
    const std::vector<cv::Point2f> src{{-0.5f, -0.5f}, {float(e), -0.5f}, {float(e), float(e)}, {-0.5f, float(e)}};
    const std::vector<cv::Point2f> dst{*c0, *c1, *c2, *c3};
    cv::Rect roi = cv::boundingRect(dst) & cv::Rect(0, 0, img.cols, img.rows);
    if (roi.empty()) return;
    cv::Mat h = cv::getPerspectiveTransform(src, dst);
    const cv::Mat shift = (cv::Mat_<double>(3, 3) << 1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1);
    cv::Mat patch = img(roi);
    cv::warpPerspective(tex, patch, shift * h, roi.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  }
};

void Renderer::draw_scene(cv::Mat& img, const World& world, double t, std::span<const RobotState> robots) const {
  const Canvas cv_{*this, img, static_cast<double>(params_.supersample)};
  const Vector3d cam = camera_.position();
  img.setTo(scalar(params_.floor_colour));
  const Arena& a = world.arena;

  // Floor grid lines (1 cm wide), then the distractors: flat patches, the same in every frame.
  if (params_.grid_spacing > 0.0) {
    const double hw = 0.005;
    for (double x = std::ceil(a.xmin / params_.grid_spacing) * params_.grid_spacing; x <= a.xmax; x += params_.grid_spacing)
      cv_.fill({{x - hw, a.ymin, 0}, {x + hw, a.ymin, 0}, {x + hw, a.ymax, 0}, {x - hw, a.ymax, 0}}, scalar(params_.grid_colour));
    for (double y = std::ceil(a.ymin / params_.grid_spacing) * params_.grid_spacing; y <= a.ymax; y += params_.grid_spacing)
      cv_.fill({{a.xmin, y - hw, 0}, {a.xmax, y - hw, 0}, {a.xmax, y + hw, 0}, {a.xmin, y + hw, 0}}, scalar(params_.grid_colour));
  }
  if (params_.distractors > 0) {
    cv::RNG rng(params_.seed * 7919u + 17u);
    const Bgr colours[] = {{230, 230, 230}, {200, 120, 40}, {60, 170, 60}, {60, 200, 220}};  // paper, blue, green, yellow
    for (int i = 0; i < params_.distractors; ++i) {
      const Vector2d c(rng.uniform(a.xmin, a.xmax), rng.uniform(a.ymin, a.ymax));
      const double w = rng.uniform(0.05, 0.25), h = rng.uniform(0.02, 0.2), yaw = rng.uniform(0.0, std::numbers::pi);
      std::vector<Vector3d> pts;
      for (const auto& p : outline(Box{c, {w, h}, yaw})) pts.emplace_back(p.x(), p.y(), 0.0);
      cv_.fill(pts, scalar(colours[i % 4]));
    }
  }

  // Tags laid on the floor (for calibrating the floor pose).
  for (const auto& ft : world.floor_tags.tags) {
    const calibration::TagImage& t = tag(TagSpec{world.floor_tags.family, ft.id, ft.size, {}, 0.0});
    cv_.tag(tag_frame(ft.centre, ft.yaw, ft.size, t, 0.0), t);
  }

  // Everything that stands up, far to near.
  std::vector<Item> items;
  auto add = [&](const Shape& s, const ObstacleLook& look) {
    Item it;
    it.outline = outline(s, 36);
    const Aabb b = bounds(s);
    const Vector3d c(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()), look.height);
    it.key = (c - cam).squaredNorm();
    it.height = look.height;
    it.colour = look.colour;
    items.push_back(std::move(it));
  };
  auto look_of = [](const std::vector<ObstacleLook>& looks, std::size_t i) { return i < looks.size() ? looks[i] : ObstacleLook{}; };
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) add(world.obstacles[i], look_of(world.obstacle_looks, i));
  for (std::size_t i = 0; i < world.moving.size(); ++i) add(shape_at(world.moving[i], t), look_of(world.moving_looks, i));
  for (std::size_t g = 0; g < world.grids.size(); ++g) {
    const auto& grid = world.grids[g];
    const ObstacleLook look = look_of(world.grid_looks, g);
    for (int r = 0; r < grid.height; ++r) {
      for (int c = 0; c < grid.width;) {  // one block per run of occupied cells in a row
        if (!grid.occupied(c, r)) {
          ++c;
          continue;
        }
        int e = c;
        while (e < grid.width && grid.occupied(e, r)) ++e;
        const Vector2d lo = grid.corner(c, r), hi = grid.corner(e, r + 1);
        add(Box{0.5 * (lo + hi), hi - lo, 0.0}, look);
        c = e;
      }
    }
  }
  if (a.walls) {
    const double th = 0.03, hgt = ObstacleLook{}.height;
    const Bgr wall{150, 150, 150};
    const double w = a.xmax - a.xmin, h = a.ymax - a.ymin;
    for (const Box& b : {Box{{a.xmin + w / 2, a.ymin - th / 2}, {w + 2 * th, th}, 0}, Box{{a.xmin + w / 2, a.ymax + th / 2}, {w + 2 * th, th}, 0},
                         Box{{a.xmin - th / 2, a.ymin + h / 2}, {th, h}, 0}, Box{{a.xmax + th / 2, a.ymin + h / 2}, {th, h}, 0}})
      add(b, {hgt, wall});
  }
  for (const RobotState& r : robots) {
    Item it;
    it.outline = outline(Circle{r.pose.position(), r.radius}, 36);
    it.key = (Vector3d(r.pose.x, r.pose.y, r.look.height) - cam).squaredNorm();
    it.height = r.look.height;
    it.colour = r.look.colour;
    it.robot = &r;
    items.push_back(std::move(it));
  }
  std::sort(items.begin(), items.end(), [](const Item& x, const Item& y) { return x.key > y.key; });
  for (const Item& it : items) {
    cv_.prism(it.outline, it.height, it.colour, cam);
    if (it.robot) {
      const RobotState& r = *it.robot;
      const calibration::TagImage& t = tag(r.look.tag);
      cv_.tag(tag_frame(tag_centre(r), r.pose.yaw + r.look.tag.yaw, r.look.tag.size, t, r.look.height), t);
    }
  }
}

cv::Mat Renderer::render(const World& world, double t, std::span<const RobotState> robots, std::uint64_t frame) const {
  const int s = params_.supersample;
  const cv::Size canvas_size(ideal_size_.width * s, ideal_size_.height * s);
  cv::Mat canvas(canvas_size, CV_8UC3);
  const int samples = params_.exposure > 0.0 ? params_.motion_samples : 1;
  if (samples == 1) {
    draw_scene(canvas, world, t, robots);
  } else {
    cv::Mat acc = cv::Mat::zeros(canvas_size, CV_32FC3);
    std::vector<RobotState> moved(robots.begin(), robots.end());
    for (int i = 0; i < samples; ++i) {
      const double back = params_.exposure * i / (samples - 1);
      for (std::size_t k = 0; k < moved.size(); ++k)
        moved[k].pose = control::integrate_pose(robots[k].pose, robots[k].velocity, -back);
      draw_scene(canvas, world, t - back, moved);
      cv::accumulate(canvas, acc);
    }
    acc.convertTo(canvas, CV_8UC3, 1.0 / samples);
  }
  cv::Mat ideal;
  if (s == 1) {
    ideal = canvas;
  } else {
    cv::resize(canvas, ideal, ideal_size_, 0, 0, cv::INTER_AREA);  // box filter: exact for integer factors
  }
  cv::Mat out;
  if (map1_.empty()) {
    out = ideal;
  } else {
    cv::remap(ideal, out, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, scalar(params_.floor_colour));
  }
  if (params_.light_gradient > 0.0 || params_.vignetting > 0.0) cv::multiply(out, gain_, out, 1.0 / kGainOne);
  if (params_.defocus_sigma > 0.0) cv::GaussianBlur(out, out, cv::Size(0, 0), params_.defocus_sigma);
  if (params_.noise_std > 0.0) {
    // A window of the noise pool at an offset drawn for this frame: Gaussian per pixel, new in
    // every frame at the cost of an addition (drawing 2.7 M normals took 12 ms a frame at 720p).
    cv::RNG rng(params_.seed * 1000003u + frame * 7919u + 1u);
    const cv::Rect window(rng.uniform(0, kNoiseMargin), rng.uniform(0, kNoiseMargin), out.cols, out.rows);
    cv::add(out, noise_(window), out, cv::noArray(), CV_8UC3);
  }
  if (params_.jpeg_quality > 0) {
    std::vector<uchar> buf;
    cv::imencode(".jpg", out, buf, {cv::IMWRITE_JPEG_QUALITY, params_.jpeg_quality});
    out = cv::imdecode(buf, cv::IMREAD_COLOR);
  }
  return out;
}

std::array<Vector2d, 4> Renderer::tag_corners_px(const RobotState& robot) const {
  const auto world = tag_corners(robot);
  std::array<Vector2d, 4> px;
  for (int i = 0; i < 4; ++i) {
    const auto p = camera_.project(world[i]);
    px[i] = p ? *p : Vector2d(std::nan(""), std::nan(""));
  }
  return px;
}

}  // namespace smbc::sim
