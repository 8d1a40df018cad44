// The printable tag page: whole pixels per cell, the square at size_mm / 25.4 * dpi rounded to
// whole cells, the cells in the family's layout, a margin and a label round the tag.
#include "smbc/calibration/tag_page.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "smbc/calibration/tag_detector.hpp"
#include "smbc/calibration/tag_family.hpp"

using namespace smbc::calibration;

namespace {

struct Box {
  int x0, y0, x1, y1;  // inclusive
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
};

// The bounding box of the black pixels in the top `rows` rows (above the label).
Box black_box(const cv::Mat& img, int rows) {
  Box b{img.cols, img.rows, -1, -1};
  for (int y = 0; y < std::min(rows, img.rows); ++y)
    for (int x = 0; x < img.cols; ++x)
      if (img.at<std::uint8_t>(y, x) < 50) {
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
        b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
      }
  return b;
}

}  // namespace

TEST(TagPage, CellsAreWholePixels) {
  // 80 mm at 300 dpi: 80 / 25.4 * 300 = 944.9 px over 8 cells = 118.1, so 118 px a cell.
  EXPECT_EQ(tag_page_cell_px(8, 80.0, 300), 118);
  // 80 mm at 150 dpi: 472.4 / 8 = 59.05 -> 59.
  EXPECT_EQ(tag_page_cell_px(8, 80.0, 150), 59);
  // 1 mm at 50 dpi: 1.97 px for 8 cells: at least one pixel a cell.
  EXPECT_EQ(tag_page_cell_px(8, 1.0, 50), 1);
}

TEST(TagPage, BlackSquareIsTheStatedSizeInWholeCells) {
  for (const TagPageParams& p : {TagPageParams{"tag36h11", 5, 80.0, 300}, TagPageParams{"tag36h11", 0, 80.0, 150},
                                 TagPageParams{"tag16h5", 29, 33.3, 150}, TagPageParams{"tag25h9", 3, 40.0, 600}}) {
    SCOPED_TRACE(p.family + " " + std::to_string(p.size_mm) + " mm at " + std::to_string(p.dpi) + " dpi");
    const TagImage t = tag_image(p.family, p.id);
    // The square at width_at_border cells: size_mm / 25.4 * dpi px, rounded to whole cells.
    const int cell = static_cast<int>(std::lround(p.size_mm / 25.4 * p.dpi / t.width_at_border));
    const cv::Mat page = tag_page(p);
    ASSERT_EQ(page.type(), CV_8UC1);
    const Box b = black_box(page, page.cols);  // the page is square but for the label strip below
    EXPECT_EQ(b.width(), cell * t.width_at_border);
    EXPECT_EQ(b.height(), cell * t.width_at_border);
    // Whole cells within half a cell of the asked size.
    EXPECT_NEAR(b.width(), p.size_mm / 25.4 * p.dpi, t.width_at_border / 2.0);
    // The page is bigger than the tag: the white ring and the quiet cell, then the margin.
    const int margin = std::max(40, cell);
    const int ring = (t.total_width - t.width_at_border) / 2 + 1;  // white cells round the square
    EXPECT_EQ(b.x0, margin + ring * cell);
    EXPECT_EQ(b.y0, margin + ring * cell);
    EXPECT_EQ(page.cols, (t.total_width + 2) * cell + 2 * margin);
    EXPECT_GT(page.rows, page.cols);  // the label strip
    // The cells are the family's layout.
    int wrong = 0;
    for (int r = 0; r < t.total_width; ++r)
      for (int c = 0; c < t.total_width; ++c) {
        const int x = margin + (c + 1) * cell + cell / 2, y = margin + (r + 1) * cell + cell / 2;
        if ((page.at<std::uint8_t>(y, x) > 128) != (t.at(r, c) != 0)) ++wrong;
      }
    EXPECT_EQ(wrong, 0);
  }
}

TEST(TagPage, LabelIsInTheMarginBelow) {
  const TagPageParams p{"tag36h11", 7, 80.0, 300};
  const cv::Mat page = tag_page(p);
  // Below the pattern and its margin, the strip holds dark text pixels; the side margins are white.
  const int cell = tag_page_cell_px(8, 80.0, 300), margin = std::max(40, cell);
  const int strip_top = (10 + 2) * cell + 2 * margin;
  EXPECT_EQ(page.rows, strip_top + std::max(40, 300 / 6));
  EXPECT_LT(cv::countNonZero(page.rowRange(strip_top, page.rows) > 128), page.cols * (page.rows - strip_top));
  EXPECT_EQ(cv::countNonZero(page.colRange(0, margin - 2).rowRange(0, strip_top) < 255), 0);
}

TEST(TagPage, DetectorReadsTheId) {
  const cv::Mat page = tag_page({"tag36h11", 11, 30.0, 150});
  const TagDetector det{TagDetectorParams{}};
  const auto found = det.detect(page);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 11);
}

TEST(TagPage, BadParams) {
  EXPECT_THROW(tag_page({"nope", 0, 80.0, 300}), std::invalid_argument);
  EXPECT_THROW(tag_page({"tag16h5", 30, 80.0, 300}), std::invalid_argument);  // 30 codes: 0..29
  EXPECT_THROW(tag_page({"tag36h11", 0, 0.0, 300}), std::invalid_argument);
  EXPECT_THROW(tag_page({"tag36h11", 0, NAN, 300}), std::invalid_argument);
  EXPECT_THROW(tag_page({"tag36h11", 0, 80.0, 0}), std::invalid_argument);
}
