#include "smbc/calibration/tag_refine.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "smbc/core/input_error.hpp"

namespace smbc::calibration {

namespace {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
constexpr double kInside = 0.3;     // cells: pixels fitted lie this far inside the pattern (step 2)
constexpr double kMinContrast = 20; // grey levels between the darkest and brightest pixel
constexpr int kMinPixels = 30;
constexpr double kMaxBlur = 4.0;    // cells, the ramp's width b at most (ramp)
constexpr double kConverged = 0.01;  // px

// Step 1, one axis: the weights of the cells k-2 .. k+2 at coordinate u in cell k, and their
// derivatives with respect to u and to the ramp's width b. The edge at integer e is the smoothstep
// R(u - e) = 3 s^2 - 2 s^3, s = clamp((u - e)/b + 1/2, 0, 1); cell i spans [i, i + 1], so it weighs
// R(u - i) - R(u - i - 1). With b <= 4 no other cell weighs anything.
struct Ramp {
  double w[5], du[5], db[5];  // of cells k-2 .. k+2; only first .. last are set
  int first, last;            // the cells within half a ramp of u: the others weigh 0 and do not move
};
inline void ramp(double u, int k, double inv_b, double half_b, Ramp& r) {
  r.first = static_cast<int>(std::floor(u - half_b)) - k + 2;
  r.last = static_cast<int>(std::floor(u + half_b)) - k + 2;
  double R = 0.0, dR = 0.0, bR = 0.0;  // of the edge to the left of cell q
  for (int q = r.first; q <= r.last + 1; ++q) {
    // Clamped, the smoothstep's slope vanishes by itself.
    const double x = u - (k - 2 + q), t = std::clamp(x * inv_b + 0.5, 0.0, 1.0);
    const double Rn = t * t * (3.0 - 2.0 * t), dRn = 6.0 * t * (1.0 - t) * inv_b, bRn = -dRn * x * inv_b;
    if (q > r.first) {
      r.w[q - 1] = R - Rn;
      r.du[q - 1] = dR - dRn;
      r.db[q - 1] = bR - bRn;
    }
    R = Rn;
    dR = dRn;
    bR = bRn;
  }
}

}  // namespace

void validate(const TagRefineParams& p) {
  if (p.max_iterations < 1 || p.max_iterations > 50)
    throw core::InputError::quantity("tags.refine_iterations", "must be 1..50, got " + std::to_string(p.max_iterations));
  if (!(p.max_shift > 0.0) || !std::isfinite(p.max_shift))
    throw core::InputError::quantity("tags.refine_max_shift", "must be a positive number of cells");
}

TagRefinement refine_tag_corners(const cv::Mat& gray, const TagImage& pattern, std::array<Eigen::Vector2d, 4>& corners,
                                 const TagRefineParams& params) {
  TagRefinement result;
  if (!params.enabled || gray.type() != CV_8UC1 || pattern.total_width <= 0) return result;
  const int w = pattern.total_width;
  const double o = 0.5 * (w - pattern.width_at_border);
  // The black square's corners in the pattern (u right, v down), libapriltag's order.
  const std::array<Eigen::Vector2d, 4> square{Eigen::Vector2d(o, w - o), Eigen::Vector2d(w - o, w - o),
                                              Eigen::Vector2d(w - o, o), Eigen::Vector2d(o, o)};
  // The cells as 0..1, padded by two white cells on every side.
  const int pw = w + 4;
  std::vector<double> cells(static_cast<std::size_t>(pw * pw), 1.0);
  for (int j = 0; j < w; ++j)
    for (int i = 0; i < w; ++i) cells[static_cast<std::size_t>((j + 2) * pw + i + 2)] = pattern.at(j, i) / 255.0;

  // Step 2's start: u = M (p - c) + m through the four corners (least squares: 4 points, 3 unknowns a row).
  const Eigen::Vector2d c = (corners[0] + corners[1] + corners[2] + corners[3]) / 4.0;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> atb = Eigen::Matrix<double, 3, 2>::Zero();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d a((corners[k] - c).x(), (corners[k] - c).y(), 1.0);
    ata += a * a.transpose();
    atb += a * square[k].transpose();
  }
  const Eigen::Matrix<double, 3, 2> rows = ata.ldlt().solve(atb);  // column r: row r of [M m]
  Vec9 th;
  th << rows(0, 0), rows(1, 0), rows(2, 0), rows(0, 1), rows(1, 1), rows(2, 1), 0.0, 0.0, 0.0;
  auto cells_per_px = [](const Vec9& p) { return std::sqrt(std::abs(p(0) * p(4) - p(1) * p(3))); };
  // The pixel where the map p puts the pattern's point uv (step 1 inverted).
  auto pixel_of = [&](const Vec9& p, const Eigen::Vector2d& uv) {
    Eigen::Matrix2d m;
    m << p(0), p(1), p(3), p(4);
    return Eigen::Vector2d(c + m.inverse() * (uv - Eigen::Vector2d(p(2), p(5))));
  };
  if (!(cells_per_px(th) > 0.0)) return result;
  // The pixels that can be fitted: the box of the pattern's outline as the start maps it, and a
  // pixel more for the steps.
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const double u : {0.0, double(w)})
    for (const double v : {0.0, double(w)}) {
      const Eigen::Vector2d p = pixel_of(th, {u, v});
      xmin = std::min(xmin, p.x());
      xmax = std::max(xmax, p.x());
      ymin = std::min(ymin, p.y());
      ymax = std::max(ymax, p.y());
    }
  if (!std::isfinite(xmin + xmax + ymin + ymax)) return result;
  const int x0 = std::max(0, static_cast<int>(std::floor(xmin - 1.0)));
  const int x1 = std::min(gray.cols - 1, static_cast<int>(std::ceil(xmax + 1.0)));
  const int y0 = std::max(0, static_cast<int>(std::floor(ymin - 1.0)));
  const int y1 = std::min(gray.rows - 1, static_cast<int>(std::ceil(ymax + 1.0)));
  if (x0 > x1 || y0 > y1) return result;
  double lo = 255.0, hi = 0.0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double g = gray.at<std::uint8_t>(y, x);
      lo = std::min(lo, g);
      hi = std::max(hi, g);
    }
  if (hi - lo < kMinContrast) return result;
  th(6) = lo;
  th(7) = hi;
  th(8) = std::clamp(1.5 * cells_per_px(th), 0.05, kMaxBlur);  // a standard deviation of 0.34 px

  std::array<Eigen::Vector2d, 4> fitted = corners;
  Ramp ru, rv;
  for (int it = 0; it < params.max_iterations; ++it) {
    Mat9 h = Mat9::Zero();
    Vec9 g = Vec9::Zero();
    double sse = 0.0;
    int n = 0;
    const double inv_b = 1.0 / th(8), half_b = 0.5 * th(8), contrast = th(7) - th(6);
    for (int y = y0; y <= y1; ++y) {
      const std::uint8_t* row = gray.ptr<std::uint8_t>(y);
      const double py = y - c.y();
      for (int x = x0; x <= x1; ++x) {
        const double px = x - c.x();
        const double u = th(0) * px + th(1) * py + th(2), v = th(3) * px + th(4) * py + th(5);
        if (!(u >= kInside && v >= kInside && u <= w - kInside && v <= w - kInside)) continue;
        const int ku = static_cast<int>(u), kv = static_cast<int>(v);
        ramp(u, ku, inv_b, half_b, ru);
        ramp(v, kv, inv_b, half_b, rv);
        double t = 0.0, tu = 0.0, tv = 0.0, tb = 0.0;
        for (int q = rv.first; q <= rv.last; ++q) {
          const double* cr = &cells[static_cast<std::size_t>((kv + q) * pw + ku)];  // row kv-2+q, from ku-2
          double s = 0.0, su = 0.0, sb = 0.0;
          for (int p = ru.first; p <= ru.last; ++p) {
            s += cr[p] * ru.w[p];
            su += cr[p] * ru.du[p];
            sb += cr[p] * ru.db[p];
          }
          t += s * rv.w[q];
          tu += su * rv.w[q];
          tv += s * rv.du[q];
          tb += sb * rv.w[q] + s * rv.db[q];
        }
        const double r = row[x] - (th(6) + contrast * t);
        sse += r * r;
        ++n;
        if (tu == 0.0 && tv == 0.0 && tb == 0.0) {  // inside a cell: only lo and hi
          h(6, 6) += (1.0 - t) * (1.0 - t);
          h(7, 6) += (1.0 - t) * t;
          h(6, 7) += (1.0 - t) * t;
          h(7, 7) += t * t;
          g(6) += r * (1.0 - t);
          g(7) += r * t;
          continue;
        }
        Vec9 j;
        j << contrast * tu * px, contrast * tu * py, contrast * tu, contrast * tv * px, contrast * tv * py,
            contrast * tv, 1.0 - t, t, contrast * tb;
        h.noalias() += j * j.transpose();
        g += r * j;
      }
    }
    if (n < kMinPixels) return result;
    result.pixels = n;
    result.rms = std::sqrt(sse / n);
    const Vec9 step = h.ldlt().solve(g);
    if (!step.allFinite()) return result;
    th += step;
    th(8) = std::clamp(th(8), 0.05, kMaxBlur);
    if (!(cells_per_px(th) > 0.0)) return result;
    double moved = 0.0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d next = pixel_of(th, square[k]);
      moved = std::max(moved, (next - fitted[k]).norm());
      fitted[k] = next;
    }
    if (!(moved >= kConverged)) break;
  }
  const double cell = 1.0 / cells_per_px(th);
  for (int k = 0; k < 4; ++k)
    if (!fitted[k].allFinite() || (fitted[k] - corners[k]).norm() > params.max_shift * cell) return result;
  corners = fitted;
  result.refined = true;
  result.blur = th(8) * cell / std::sqrt(20.0);
  return result;
}

}  // namespace smbc::calibration
