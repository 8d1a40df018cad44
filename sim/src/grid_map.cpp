// ROS map_server map loading; the steps are described in grid_map.hpp.
#include "smbc/sim/grid_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "smbc/core/format.hpp"
#include "smbc/core/input_file.hpp"
#include "smbc/core/yaml_reader.hpp"
#include "smbc/sim/world.hpp"

namespace smbc::sim {
namespace {

namespace fs = std::filesystem;

// map_server's negate: 0 or 1 (true and false are accepted too).
bool negate_flag(core::MapReader& r) {
  const YAML::Node node = r.optional_node("negate");
  if (!node) return false;
  int i = 0;
  bool b = false;
  if (node.IsScalar() && YAML::convert<int>::decode(node, i) && (i == 0 || i == 1)) return i == 1;
  if (node.IsScalar() && YAML::convert<bool>::decode(node, b)) return b;
  r.fail("negate", "must be 0 or 1, got '" + (node.IsScalar() ? node.Scalar() : std::string("a collection")) + "'");
}

double threshold(core::MapReader& r, const char* key, double fallback) {
  const double v = r.number(key, fallback);
  if (v < 0.0 || v > 1.0) r.fail(key, "must be between 0 and 1, got " + core::format_number(v));
  return v;
}

enum class MapMode { Trinary, Scale, Raw };
constexpr core::Names<MapMode, 3> kMapModes(
    {{{MapMode::Trinary, "trinary"}, {MapMode::Scale, "scale"}, {MapMode::Raw, "raw"}}});

// m per cell: a micrometre. Finer is no floor a robot drives on, and cell indices lose precision.
constexpr double kMinMapResolution = 1e-6;

// Cells of a rotated map once resampled axis-aligned: its bounding box can be twice its area.
constexpr double kMaxRotatedCells = 2.0 * static_cast<double>(core::kMaxInputImagePixels);

// Step 5: the grid (origin at 0, 0) turned by yaw about its lower-left corner and moved to origin,
// resampled onto an axis-aligned grid of the same resolution. An occupied cell marks the cells
// under its centre, corners and edge midpoints: the obstacles keep their extent, give or take
// slivers of a cell.
core::OccupancyGrid rotated(const core::OccupancyGrid& src, double origin_x, double origin_y, double yaw,
                            core::MapReader& r) {
  const double res = src.resolution, c = std::cos(yaw), s = std::sin(yaw);
  auto to_floor = [&](double u, double v) { return core::Vec2(origin_x + c * u - s * v, origin_y + s * u + c * v); };
  const double w = src.width * res, h = src.height * res;
  core::Vec2 lo = to_floor(0, 0), hi = lo;
  for (const auto& p : {to_floor(w, 0), to_floor(0, h), to_floor(w, h)}) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double cols = std::max(1.0, std::ceil((hi.x() - lo.x()) / res));
  const double rows = std::max(1.0, std::ceil((hi.y() - lo.y()) / res));
  if (cols * rows > kMaxRotatedCells)
    r.fail("origin", "turned by its yaw, the map would be " + core::format_number(cols) + " x " +
                         core::format_number(rows) + " cells; at most " + core::format_number(kMaxRotatedCells) +
                         " are made");
  core::OccupancyGrid out =
      core::make_grid(lo.x(), lo.y(), res, static_cast<int>(cols), static_cast<int>(rows));
  for (int row = 0; row < src.height; ++row)
    for (int col = 0; col < src.width; ++col) {
      if (!src.occupied(col, row)) continue;
      for (double du : {0.0, 0.5, 1.0})
        for (double dv : {0.0, 0.5, 1.0}) {
          const core::Vec2 p = to_floor((col + du) * res, (row + dv) * res);
          const int oc = std::clamp(out.col_of(p.x()), 0, out.width - 1);
          const int orow = std::clamp(out.row_of(p.y()), 0, out.height - 1);
          out.set(oc, orow, true);
        }
    }
  return out;
}

}  // namespace

core::OccupancyGrid load_ros_map(const fs::path& yaml_file) {
  const std::string file = yaml_file.string();

  // 1. The YAML keys.
  core::MapReader r(core::load_yaml_file(yaml_file), "", file);
  const std::string image_key = r.string("image");
  if (image_key.empty()) r.fail("image", "must be a file name");

  const double resolution = r.number("resolution");
  if (resolution <= 0.0) r.fail("resolution", "must be a positive number, got " + core::format_number(resolution));
  if (resolution < kMinMapResolution)
    r.fail("resolution", "must be at least " + core::format_number(kMinMapResolution) + " m, got " +
                             core::format_number(resolution));

  const YAML::Node origin = r.node("origin");
  if (!origin.IsSequence() || origin.size() != 3)
    r.fail("origin", "must be a sequence [x, y, yaw]" +
                         (origin.IsSequence() ? ", got " + std::to_string(origin.size()) + " items" : std::string()));
  const std::string ok = r.key_path("origin");
  const double origin_x = core::as_number(origin[0], file, ok + "[0]");
  const double origin_y = core::as_number(origin[1], file, ok + "[1]");
  const double origin_yaw = core::as_number(origin[2], file, ok + "[2]");
  if (std::abs(origin_x) > kMaxCoordinate || std::abs(origin_y) > kMaxCoordinate)
    r.fail("origin", "must lie within +-" + core::format_number(kMaxCoordinate) + " m of the floor's origin");

  const bool negate = negate_flag(r);
  const double occupied_thresh = threshold(r, "occupied_thresh", 0.65);
  const double free_thresh = threshold(r, "free_thresh", 0.196);
  if (free_thresh > occupied_thresh)
    r.fail("free_thresh", "must not exceed occupied_thresh (" + core::format_number(occupied_thresh) + "), got " +
                              core::format_number(free_thresh));

  // Trinary and scale give the same occupied cells: scale differs only in the in-between (here
  // free) cells and in reading alpha as unknown (here free too).
  const MapMode mode = r.choice("mode", kMapModes, MapMode::Trinary);
  r.done();

  // 2. The image, one value per pixel.
  const fs::path image_name = image_key;
  const fs::path image_path = image_name.is_absolute() ? image_name : yaml_file.parent_path() / image_name;
  // Read the bytes here and decode them: cv::imread would log a missing file to stderr. The size in
  // the header is checked before the pixels are decoded.
  const std::string where = "image '" + image_path.string() + "'";
  std::string bytes;
  try {
    bytes = core::read_input_file(image_path, core::kMaxImageFileBytes);
  } catch (const core::InputError& e) {
    r.fail("image", "cannot read " + where + ": " + e.problem());
  }
  const core::ImageSize header = core::image_header_size(bytes);
  if (const auto big = core::image_size_problem(header.width, header.height)) r.fail("image", where + " " + *big);
  cv::Mat image;
  try {
    if (!bytes.empty())
      image = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, bytes.data()), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) r.fail("image", "cannot read " + where + ": not an image OpenCV decodes");
  if (const auto big = core::image_size_problem(image.cols, image.rows)) r.fail("image", where + " " + *big);
  if (image.depth() != CV_8U) r.fail("image", "image '" + image_path.string() + "' must have 8 bits per channel");
  const int channels = image.channels();
  const int colour_channels = channels == 4 ? 3 : channels == 2 ? 1 : channels;

  // 3 and 4. Threshold, flipping the rows.
  core::OccupancyGrid grid;
  grid.origin_x = origin_yaw == 0.0 ? origin_x : 0.0;
  grid.origin_y = origin_yaw == 0.0 ? origin_y : 0.0;
  grid.resolution = resolution;
  grid.width = image.cols;
  grid.height = image.rows;
  grid.cells.assign(static_cast<std::size_t>(image.cols) * static_cast<std::size_t>(image.rows), 0);
  for (int r = 0; r < image.rows; ++r) {
    const std::uint8_t* px = image.ptr<std::uint8_t>(r);
    const int grid_row = image.rows - 1 - r;
    for (int c = 0; c < image.cols; ++c) {
      int sum = 0;
      for (int k = 0; k < colour_channels; ++k) sum += px[c * channels + k];
      const double value = static_cast<double>(sum) / colour_channels;
      // Raw: the value is the occupancy in percent, above 100 unknown; negate does not apply.
      const double p = mode == MapMode::Raw ? (std::round(value) <= 100.0 ? std::round(value) / 100.0 : 0.0)
                       : negate         ? value / 255.0
                                        : (255.0 - value) / 255.0;
      grid.set(c, grid_row, p > occupied_thresh);
    }
  }
  if (origin_yaw == 0.0) return grid;
  return rotated(grid, origin_x, origin_y, origin_yaw, r);
}

}  // namespace smbc::sim
