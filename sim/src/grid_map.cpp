// ROS map_server map loading; the steps are described in grid_map.hpp.
#include "smbc/sim/grid_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "smbc/core/format.hpp"
#include "smbc/core/yaml_reader.hpp"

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

enum class MapMode { Trinary, Scale };
constexpr core::Names<MapMode, 2> kMapModes({{{MapMode::Trinary, "trinary"}, {MapMode::Scale, "scale"}}});

}  // namespace

core::OccupancyGrid load_ros_map(const fs::path& yaml_file) {
  const std::string file = yaml_file.string();

  // 1. The YAML keys.
  core::MapReader r(core::load_yaml_file(yaml_file), "", file);
  const std::string image_key = r.string("image");
  if (image_key.empty()) r.fail("image", "must be a file name");

  const double resolution = r.number("resolution");
  if (resolution <= 0.0) r.fail("resolution", "must be a positive number, got " + core::format_number(resolution));

  const YAML::Node origin = r.node("origin");
  if (!origin.IsSequence() || origin.size() != 3)
    r.fail("origin", "must be a sequence [x, y, yaw]" +
                         (origin.IsSequence() ? ", got " + std::to_string(origin.size()) + " items" : std::string()));
  const std::string ok = r.key_path("origin");
  const double origin_x = core::as_number(origin[0], file, ok + "[0]");
  const double origin_y = core::as_number(origin[1], file, ok + "[1]");
  const double origin_yaw = core::as_number(origin[2], file, ok + "[2]");
  if (origin_yaw != 0.0)
    r.fail("origin", "rotated maps are not supported (yaw must be 0, got " + core::format_number(origin_yaw) + ")");

  const bool negate = negate_flag(r);
  const double occupied_thresh = threshold(r, "occupied_thresh", 0.65);
  const double free_thresh = threshold(r, "free_thresh", 0.196);
  if (free_thresh > occupied_thresh)
    r.fail("free_thresh", "must not exceed occupied_thresh (" + core::format_number(occupied_thresh) + "), got " +
                              core::format_number(free_thresh));

  // Both modes give the same occupied cells: scale differs from trinary only in the
  // in-between (here free) cells and in reading alpha as unknown (here free too).
  r.choice("mode", kMapModes, MapMode::Trinary);
  r.done();

  // 2. The image, one value per pixel.
  const fs::path image_name = image_key;
  const fs::path image_path = image_name.is_absolute() ? image_name : yaml_file.parent_path() / image_name;
  // Read the bytes here and decode them: cv::imread would log a missing file to stderr.
  cv::Mat image;
  {
    std::ifstream in(image_path, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      if (!bytes.empty()) image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      image.release();
    }
  }
  if (image.empty()) r.fail("image", "cannot read image '" + image_path.string() + "'");
  if (image.depth() != CV_8U) r.fail("image", "image '" + image_path.string() + "' must have 8 bits per channel");
  const int channels = image.channels();
  const int colour_channels = channels == 4 ? 3 : channels == 2 ? 1 : channels;

  // 3 and 4. Threshold, flipping the rows.
  core::OccupancyGrid grid;
  grid.origin_x = origin_x;
  grid.origin_y = origin_y;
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
      const double p = negate ? value / 255.0 : (255.0 - value) / 255.0;
      grid.set(c, grid_row, p > occupied_thresh);
    }
  }
  return grid;
}

}  // namespace smbc::sim
