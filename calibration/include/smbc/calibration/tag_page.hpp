// A printable AprilTag (`smbc tags`): one tag on a white page, sized so that it prints at its
// stated size.
//   1. Pixels per cell are whole: cell = round(size_mm / 25.4 * dpi / width_at_border), at least 1,
//      so that every cell prints as the same number of printer dots and the square whose edge is
//      the tag's size (tag_family.hpp; for tag36h11 the black border) is cell * width_at_border
//      pixels: size_mm to within width_at_border / 2 pixels (4 px, 0.34 mm at 300 dpi, for tag36h11).
//   2. The pattern gets a one-cell white quiet border, and the page a white margin of
//      max(40 px, one cell) round it, with a thin grey frame just outside the quiet border to cut along.
//   3. Below it, a strip of max(40 px, dpi / 6) holds the label: family, id, the size the square
//      really prints at, and the dpi it is made for.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace smbc::calibration {

struct TagPageParams {
  std::string family = "tag36h11";  // a libapriltag family (tag_families())
  int id = 0;                       // in [0, tag_family_size(family))
  double size_mm = 80.0;            // mm, printed edge of the square at width_at_border cells, > 0
  int dpi = 300;                    // printer dots per inch the page is made for, > 0
};

// Pixels per cell of the page (step 1).
int tag_page_cell_px(int width_at_border, double size_mm, int dpi);

// The page's size in pixels (steps 1 to 3), computed without drawing it; inputs as for tag_page.
cv::Size2d tag_page_size(const TagPageParams& p);

// Pages are drawn in memory, one byte a pixel: a 1 m tag at 400 dpi is about this.
inline constexpr double kMaxTagPagePixels = 250e6;

// The page, 8-bit grey (CV_8UC1). Throws std::invalid_argument for an unknown family, an id out of
// range, a size that is not positive and finite, or a dpi that is not positive.
cv::Mat tag_page(const TagPageParams& p);

}  // namespace smbc::calibration
