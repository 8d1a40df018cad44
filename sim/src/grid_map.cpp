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

namespace smbc::sim {
namespace {

namespace fs = std::filesystem;

class MapFile {
 public:
  explicit MapFile(const fs::path& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(file_.string() + ": " + what); }
  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    fail("key '" + std::string(key) + "': " + what);
  }

  const fs::path& path() const { return file_; }

 private:
  fs::path file_;
};

// How a node looks, for messages: its text as written, or its kind.
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  return node.Scalar();
}

double number(const MapFile& f, std::string_view key, const YAML::Node& node) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v))
    f.fail(key, "must be a number, got " + describe(node));
  if (!std::isfinite(v)) f.fail(key, "must be a finite number, got " + describe(node));
  return v;
}

double required_number(const MapFile& f, const YAML::Node& root, std::string_view key) {
  const YAML::Node node = root[std::string(key)];
  if (!node.IsDefined()) f.fail(key, "missing");
  return number(f, key, node);
}

double threshold(const MapFile& f, const YAML::Node& root, std::string_view key, double fallback) {
  const YAML::Node node = root[std::string(key)];
  if (!node.IsDefined()) return fallback;
  const double v = number(f, key, node);
  if (v < 0.0 || v > 1.0) f.fail(key, "must be between 0 and 1, got " + describe(node));
  return v;
}

bool negate_flag(const MapFile& f, const YAML::Node& root) {
  const YAML::Node node = root["negate"];
  if (!node.IsDefined()) return false;
  int i = 0;
  bool b = false;
  if (node.IsScalar() && YAML::convert<int>::decode(node, i) && (i == 0 || i == 1)) return i == 1;
  if (node.IsScalar() && YAML::convert<bool>::decode(node, b)) return b;
  f.fail("negate", "must be 0 or 1, got " + describe(node));
}

}  // namespace

core::OccupancyGrid load_ros_map(const fs::path& yaml_file) {
  const MapFile f(yaml_file);

  // 1. The YAML keys.
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_file.string());
  } catch (const YAML::BadFile&) {
    f.fail("cannot open the file");
  } catch (const YAML::Exception& e) {
    f.fail("line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1) + ": " +
           e.msg);
  }
  if (!root.IsMap()) f.fail("must be a YAML mapping of map_server keys, got " + describe(root));

  const YAML::Node image_node = root["image"];
  if (!image_node.IsDefined()) f.fail("image", "missing");
  if (!image_node.IsScalar() || image_node.Scalar().empty())
    f.fail("image", "must be a file name, got " + describe(image_node));

  const double resolution = required_number(f, root, "resolution");
  if (resolution <= 0.0) f.fail("resolution", "must be a positive number, got " + describe(root["resolution"]));

  const YAML::Node origin = root["origin"];
  if (!origin.IsDefined()) f.fail("origin", "missing");
  if (!origin.IsSequence() || origin.size() != 3)
    f.fail("origin", "must be a sequence [x, y, yaw], got " + describe(origin) +
                         (origin.IsSequence() ? " of " + std::to_string(origin.size()) + " items" : ""));
  const double origin_x = number(f, "origin", origin[0]);
  const double origin_y = number(f, "origin", origin[1]);
  const double origin_yaw = number(f, "origin", origin[2]);
  if (origin_yaw != 0.0)
    f.fail("origin", "rotated maps are not supported (yaw must be 0, got " + describe(origin[2]) + ")");

  const bool negate = negate_flag(f, root);
  const double occupied_thresh = threshold(f, root, "occupied_thresh", 0.65);
  const double free_thresh = threshold(f, root, "free_thresh", 0.196);
  if (free_thresh > occupied_thresh)
    f.fail("free_thresh", "must not exceed occupied_thresh (" + describe(root["occupied_thresh"]) + "), got " +
                              describe(root["free_thresh"]));

  // Both modes give the same occupied cells: scale differs from trinary only in the
  // in-between (here free) cells and in reading alpha as unknown (here free too).
  if (const YAML::Node mode = root["mode"]; mode.IsDefined()) {
    if (!mode.IsScalar() || (mode.Scalar() != "trinary" && mode.Scalar() != "scale"))
      f.fail("mode", "must be 'trinary' or 'scale', got '" + describe(mode) + "'");
  }

  // 2. The image, one value per pixel.
  const fs::path image_name = image_node.Scalar();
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
  if (image.empty()) f.fail("image", "cannot read image '" + image_path.string() + "'");
  if (image.depth() != CV_8U)
    f.fail("image", "image '" + image_path.string() + "' must have 8 bits per channel");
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
