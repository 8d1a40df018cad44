#include "smbc/calibration/tag_page.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "smbc/calibration/tag_family.hpp"

namespace smbc::calibration {

namespace {

constexpr double kMmPerInch = 25.4;

}  // namespace

int tag_page_cell_px(int width_at_border, double size_mm, int dpi) {
  const double px_per_mm = dpi / kMmPerInch;
  return std::max(1, static_cast<int>(std::lround(size_mm * px_per_mm / width_at_border)));
}

namespace {

struct PageLayout {
  int cell = 0, pattern = 0, margin = 0, text_h = 0;
  double width = 0.0, height = 0.0;  // px, as doubles: computed before the page is known to fit
};

PageLayout layout(const TagPageParams& p, const TagImage& t) {
  if (!(p.size_mm > 0.0 && std::isfinite(p.size_mm)))
    throw std::invalid_argument("tag page: size_mm must be positive and finite");
  if (p.dpi <= 0) throw std::invalid_argument("tag page: dpi must be positive");
  PageLayout l;
  l.cell = tag_page_cell_px(t.width_at_border, p.size_mm, p.dpi);
  l.pattern = (t.total_width + 2) * l.cell;  // with the quiet border
  l.margin = std::max(40, l.cell);
  l.text_h = std::max(40, p.dpi / 6);
  l.width = static_cast<double>(l.pattern) + 2.0 * l.margin;
  l.height = l.width + l.text_h;
  return l;
}

}  // namespace

cv::Size2d tag_page_size(const TagPageParams& p) {
  const PageLayout l = layout(p, tag_image(p.family, p.id));
  return {l.width, l.height};
}

cv::Mat tag_page(const TagPageParams& p) {
  const TagImage t = tag_image(p.family, p.id);
  const auto [cell, pattern, margin, text_h, width, height] = layout(p, t);
  if (width * height > kMaxTagPagePixels)
    throw std::invalid_argument("tag page: " + std::to_string(width) + " x " + std::to_string(height) +
                                " px is more than kMaxTagPagePixels");
  const double px_per_mm = p.dpi / kMmPerInch;
  const double printed_mm = cell * t.width_at_border / px_per_mm;
  cv::Mat page(static_cast<int>(height), static_cast<int>(width), CV_8UC1, cv::Scalar(255));
  for (int r = 0; r < t.total_width; ++r)
    for (int c = 0; c < t.total_width; ++c)
      if (t.at(r, c) == 0)
        cv::rectangle(page, cv::Rect(margin + (c + 1) * cell, margin + (r + 1) * cell, cell, cell), cv::Scalar(0),
                      cv::FILLED);
  // A thin grey frame just outside the quiet border, to cut along.
  cv::rectangle(page, cv::Rect(margin - 1, margin - 1, pattern + 2, pattern + 2), cv::Scalar(200), 1);
  std::ostringstream label;
  label << p.family << " id " << p.id << "  |  " << std::fixed << std::setprecision(1) << printed_mm
        << " mm black square at " << p.dpi << " dpi (print at 100 %)";
  const double scale = std::max(0.4, text_h / 60.0);
  cv::putText(page, label.str(), cv::Point(margin, pattern + 2 * margin + text_h / 2), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(0), std::max(1, static_cast<int>(scale * 1.5)), cv::LINE_AA);
  return page;
}

}  // namespace smbc::calibration
