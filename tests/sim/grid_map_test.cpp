#include "smbc/sim/grid_map.hpp"

#include "smbc/core/input_error.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace smbc::sim {
namespace {

namespace fs = std::filesystem;

// Pixels row by row from the top of the image; channels 1 (gray) or 3 (RGB).
struct Image {
  int width = 0, height = 0, channels = 1;
  std::vector<std::uint8_t> data;
};

void write_pgm(const fs::path& path, const Image& img) {
  std::ofstream out(path, std::ios::binary);
  out << "P5\n" << img.width << " " << img.height << "\n255\n";
  out.write(reinterpret_cast<const char*>(img.data.data()), static_cast<std::streamsize>(img.data.size()));
}

// A minimal PNG: 8-bit gray or RGB, no filtering, zlib "stored" (uncompressed) blocks.
std::uint32_t crc32(const std::vector<std::uint8_t>& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

void put32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>(x >> s));
}

void write_png(const fs::path& path, const Image& img) {
  std::vector<std::uint8_t> raw;
  const std::size_t row_bytes = static_cast<std::size_t>(img.width * img.channels);
  for (int r = 0; r < img.height; ++r) {
    raw.push_back(0);  // filter: none
    raw.insert(raw.end(), img.data.begin() + static_cast<std::ptrdiff_t>(r * row_bytes),
               img.data.begin() + static_cast<std::ptrdiff_t>((r + 1) * row_bytes));
  }
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + n == raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(static_cast<std::uint8_t>(n & 0xFF));
    z.push_back(static_cast<std::uint8_t>(n >> 8));
    z.push_back(static_cast<std::uint8_t>(~n & 0xFF));
    z.push_back(static_cast<std::uint8_t>((~n >> 8) & 0xFF));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos), raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
  } while (pos < raw.size());
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t x : raw) {
    a = (a + x) % 65521;
    b = (b + a) % 65521;
  }
  put32(z, (b << 16) | a);

  std::vector<std::uint8_t> file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  auto chunk = [&](const char* type, const std::vector<std::uint8_t>& body) {
    put32(file, static_cast<std::uint32_t>(body.size()));
    std::vector<std::uint8_t> typed(type, type + 4);
    typed.insert(typed.end(), body.begin(), body.end());
    file.insert(file.end(), typed.begin(), typed.end());
    put32(file, crc32(typed));
  };
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(img.width));
  put32(ihdr, static_cast<std::uint32_t>(img.height));
  ihdr.insert(ihdr.end(), {8, static_cast<std::uint8_t>(img.channels == 3 ? 2 : 0), 0, 0, 0});
  chunk("IHDR", ihdr);
  chunk("IDAT", z);
  chunk("IEND", {});
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
}

class GridMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("smbc_grid_map_test_" + std::to_string(rd()));
    fs::create_directories(dir_ / "maps");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write_yaml(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / "maps" / name;
    std::ofstream(p) << text;
    return p;
  }
  // Loads, expecting a core::InputError; returns its message.
  static std::string error_of(const fs::path& yaml) {
    try {
      load_ros_map(yaml);
    } catch (const smbc::core::InputError& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path dir_;
};

// 3 x 2 image, white (free) but for the top-left pixel, black (occupied).
Image top_left_black() {
  Image img{3, 2, 1, std::vector<std::uint8_t>(6, 255)};
  img.data[0] = 0;
  return img;
}

const char* kBasicYaml =
    "image: a.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

TEST_F(GridMapTest, TopLeftPixelLandsAtHighYLowX) {
  write_pgm(dir_ / "maps" / "a.pgm", top_left_black());
  const auto g = load_ros_map(write_yaml("a.yaml", kBasicYaml));
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  EXPECT_EQ(g.resolution, 0.5);
  EXPECT_EQ(g.origin_x, -1.0);
  EXPECT_EQ(g.origin_y, 2.0);
  // The image's top row is the grid's top row (row 1 of 2); its first column is column 0.
  EXPECT_TRUE(g.occupied(0, 1));
  int occupied = 0;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) occupied += g.occupied(c, r);
  EXPECT_EQ(occupied, 1);
  // On the floor: x in [-1, -0.5], y in [2.5, 3]: the high-y, low-x corner of the map.
  EXPECT_EQ(g.col_of(-0.75), 0);
  EXPECT_EQ(g.row_of(2.75), 1);
}

TEST_F(GridMapTest, PngGrayAndRgb) {
  write_png(dir_ / "maps" / "g.png", top_left_black());
  auto g = load_ros_map(write_yaml("g.yaml", "image: g.png\nresolution: 0.1\norigin: [0, 0, 0]\n"));
  EXPECT_TRUE(g.occupied(0, 1));
  EXPECT_FALSE(g.occupied(0, 0));

  // RGB: the mean of the channels. (0, 0, 90) -> value 30 -> p = 225 / 255 = 0.88, occupied;
  // (255, 255, 0) -> value 170 -> p = 0.33, free.
  Image rgb{2, 1, 3, {0, 0, 90, 255, 255, 0}};
  write_png(dir_ / "maps" / "c.png", rgb);
  g = load_ros_map(write_yaml("c.yaml", "image: c.png\nresolution: 0.1\norigin: [0, 0, 0]\nmode: scale\n"));
  EXPECT_TRUE(g.occupied(0, 0));
  EXPECT_FALSE(g.occupied(1, 0));
}

TEST_F(GridMapTest, ThresholdAndNegate) {
  // p = (255 - v) / 255: v = 89 gives 0.6510 > 0.65, occupied; v = 90 gives 0.6471, free;
  // v = 128 (unknown in trinary mode) is free.
  Image img{3, 1, 1, {89, 90, 128}};
  write_pgm(dir_ / "maps" / "t.pgm", img);
  auto g = load_ros_map(write_yaml("t.yaml", "image: t.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"));
  EXPECT_TRUE(g.occupied(0, 0));
  EXPECT_FALSE(g.occupied(1, 0));
  EXPECT_FALSE(g.occupied(2, 0));
  // negate: p = v / 255; with occupied_thresh 0.4, 128 / 255 = 0.502 is occupied, 90 / 255 = 0.353 is not.
  g = load_ros_map(write_yaml("n.yaml", "image: t.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\n"
                                        "occupied_thresh: 0.4\nfree_thresh: 0.1\n"));
  EXPECT_FALSE(g.occupied(0, 0));
  EXPECT_FALSE(g.occupied(1, 0));
  EXPECT_TRUE(g.occupied(2, 0));
}

TEST_F(GridMapTest, ImagePathIsRelativeToTheYaml) {
  fs::create_directories(dir_ / "maps" / "img");
  write_pgm(dir_ / "maps" / "img" / "a.pgm", top_left_black());
  const fs::path old = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  const auto g = load_ros_map(write_yaml("rel.yaml", "image: img/a.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"));
  fs::current_path(old);
  EXPECT_TRUE(g.occupied(0, 1));
}

TEST_F(GridMapTest, ErrorsNameFileAndKey) {
  write_pgm(dir_ / "maps" / "a.pgm", top_left_black());
  const std::string base = "image: a.pgm\norigin: [0, 0, 0]\n";
  fs::path y = write_yaml("e.yaml", base + "resolution: -1\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'resolution': must be a positive number, got -1");

  y = write_yaml("e.yaml", base);
  EXPECT_EQ(error_of(y), y.string() + ": key 'resolution': is required");

  y = write_yaml("e.yaml", base + "resolution: fine\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'resolution': must be a number, got 'fine'");

  y = write_yaml("e.yaml", base + "resolution: .inf\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'resolution': must be a finite number, got '.inf'");

  y = write_yaml("e.yaml", "image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'image': cannot read image '" + (dir_ / "maps" / "missing.pgm").string() +
                            "': cannot read: no such file");

  y = write_yaml("e.yaml", "resolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'image': is required");

  y = write_yaml("e.yaml", "image: a.pgm\nresolution: 0.1\norigin: [0, 0]\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'origin': must be a sequence [x, y, yaw], got 2 items");

  // Found by the fuzzer: so far out that the turned map's corners round to one point.
  y = write_yaml("e.yaml", "image: a.pgm\nresolution: 0.1\norigin: [-1e308, 0, 0.2]\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'origin': must lie within +-1e+06 m of the floor's origin");

  y = write_yaml("e.yaml", "image: a.pgm\nresolution: 0.1\norigin: [0, .nan, 0]\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'origin[1]': must be a finite number, got '.nan'");

  y = write_yaml("e.yaml", base + "resolution: 0.1\noccupied_thresh: 1.5\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'occupied_thresh': must be between 0 and 1, got 1.5");

  y = write_yaml("e.yaml", base + "resolution: 0.1\nfree_thresh: -0.1\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'free_thresh': must be between 0 and 1, got -0.1");

  y = write_yaml("e.yaml", base + "resolution: 0.1\nfree_thresh: 0.7\noccupied_thresh: 0.6\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'free_thresh': must not exceed occupied_thresh (0.6), got 0.7");

  y = write_yaml("e.yaml", base + "resolution: 0.1\nnegate: 2\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'negate': must be 0 or 1, got '2'");

  y = write_yaml("e.yaml", base + "resolution: 0.1\nmode: rare\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'mode': must be trinary, scale or raw, got 'rare'");

  y = write_yaml("e.yaml", "image: [a, b\n");
  const std::string parse = error_of(y);
  EXPECT_EQ(parse.rfind(y.string() + ": not valid YAML: ", 0), 0u) << parse;
  EXPECT_NE(parse.find("(line 2)"), std::string::npos) << parse;
  EXPECT_EQ(parse.find('\n'), std::string::npos) << parse;

  y = write_yaml("e.yaml", "- 1\n- 2\n");
  EXPECT_EQ(error_of(y), y.string() + ": must be a YAML map of keys");

  const fs::path none = dir_ / "maps" / "none.yaml";
  EXPECT_EQ(error_of(none), none.string() + ": cannot read: no such file");

  // Not an image at all.
  std::ofstream(dir_ / "maps" / "junk.pgm") << "not an image";
  y = write_yaml("e.yaml", "image: junk.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_EQ(error_of(y), y.string() + ": key 'image': cannot read image '" + (dir_ / "maps" / "junk.pgm").string() +
                            "': not an image OpenCV decodes");

  // Not a regular file: a folder, a FIFO (reading it would block).
  fs::create_directory(dir_ / "maps" / "folder.pgm");
  y = write_yaml("e.yaml", "image: folder.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(y).find("key 'image': cannot read image"), std::string::npos) << error_of(y);
  EXPECT_NE(error_of(y).find("a folder, not a regular file"), std::string::npos) << error_of(y);
  ASSERT_EQ(::mkfifo((dir_ / "maps" / "fifo.pgm").c_str(), 0600), 0);
  y = write_yaml("e.yaml", "image: fifo.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(y).find("a FIFO, not a regular file"), std::string::npos) << error_of(y);
  y = write_yaml("e.yaml", "image: /dev/zero\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(y).find("a character device, not a regular file"), std::string::npos) << error_of(y);

  // A header that promises more pixels than are read is refused before decoding: a 12-byte file.
  std::ofstream(dir_ / "maps" / "huge.pgm") << "P5 200000 200000 255\n";
  y = write_yaml("e.yaml", "image: huge.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(y).find("is 200000 x 200000 px; at most 100000000 px are read"), std::string::npos)
      << error_of(y);
}

// map_server's raw mode: the pixel value is the occupancy in percent; over 100 is unknown (free
// here), and negate does not apply.
TEST_F(GridMapTest, RawModeReadsPercentages) {
  Image img{4, 1, 1, {0, 65, 66, 255}};
  write_pgm(dir_ / "maps" / "raw.pgm", img);
  for (const char* negate : {"0", "1"}) {
    const auto g = load_ros_map(write_yaml(
        "raw.yaml", std::string("image: raw.pgm\nmode: raw\nresolution: 1\norigin: [0, 0, 0]\nnegate: ") + negate + "\n"));
    EXPECT_FALSE(g.occupied(0, 0)) << "negate " << negate;
    EXPECT_FALSE(g.occupied(1, 0)) << "65 % is not above occupied_thresh 0.65";
    EXPECT_TRUE(g.occupied(2, 0));
    EXPECT_FALSE(g.occupied(3, 0)) << "255 is unknown";
  }
}

// A yaw turns the map about its origin: every occupied pixel's centre, turned, lands in an
// occupied cell, and every occupied cell lies within a cell's diagonal of some turned occupied
// pixel centre; the free space between stays free.
TEST_F(GridMapTest, OriginYawTurnsTheMapAboutItsOrigin) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 12; ++trial) {
    Image img{9, 7, 1, std::vector<std::uint8_t>(63, 255)};
    for (auto& px : img.data) px = rng() % 5 == 0 ? 0 : 255;
    write_pgm(dir_ / "maps" / "t.pgm", img);
    const double yaw = -3.0 + 0.5 * trial, res = 0.1, ox = 1.5, oy = -0.5;
    const auto g = load_ros_map(write_yaml("t.yaml", "image: t.pgm\nresolution: 0.1\norigin: [1.5, -0.5, " +
                                                         std::to_string(yaw) + "]\n"));
    std::vector<core::Vec2> centres;
    for (int r = 0; r < img.height; ++r)
      for (int c = 0; c < img.width; ++c) {
        if (img.data[static_cast<std::size_t>(r * img.width + c)] != 0) continue;
        const double u = (c + 0.5) * res, v = (img.height - 1 - r + 0.5) * res;
        const core::Vec2 p(ox + std::cos(yaw) * u - std::sin(yaw) * v, oy + std::sin(yaw) * u + std::cos(yaw) * v);
        centres.push_back(p);
        EXPECT_TRUE(g.occupied(g.col_of(p.x()), g.row_of(p.y()))) << "trial " << trial;
      }
    int occupied = 0;
    for (int r = 0; r < g.height; ++r)
      for (int c = 0; c < g.width; ++c) {
        if (!g.occupied(c, r)) continue;
        ++occupied;
        const core::Vec2 centre = g.corner(c, r) + core::Vec2(res / 2, res / 2);
        double nearest = 1e9;
        for (const auto& q : centres) nearest = std::min(nearest, (q - centre).norm());
        EXPECT_LE(nearest, res * std::sqrt(2.0) + 1e-9) << "trial " << trial;
      }
    EXPECT_GE(occupied, static_cast<int>(centres.size()));
    EXPECT_LE(g.width * res, (img.width + img.height) * res + res);
  }
}

TEST_F(GridMapTest, NegateAcceptsBooleans) {
  write_pgm(dir_ / "maps" / "a.pgm", top_left_black());
  const auto g = load_ros_map(write_yaml("b.yaml", "image: a.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: true\n"));
  // Negated, the white pixels are the occupied ones.
  EXPECT_FALSE(g.occupied(0, 1));
  EXPECT_TRUE(g.occupied(1, 1));
  EXPECT_TRUE(g.occupied(0, 0));
}

}  // namespace
}  // namespace smbc::sim
