#include "smbc/core/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "smbc/core/input_error.hpp"
#include "test_support.hpp"

namespace smbc::core {
namespace {

std::string error_of(const std::filesystem::path& p, std::uintmax_t cap) {
  try {
    read_input_file(p, cap);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(InputFile, ReadsRegularFilesUpToTheCap) {
  test::TempDir dir;
  const auto f = dir.write("a.yaml", std::string(1000, 'x'));
  EXPECT_EQ(read_input_file(f, 1000), std::string(1000, 'x'));
  EXPECT_EQ(error_of(f, 999), f.string() + ": is 1 MB; at most 1 MB is read");
  const auto big = dir.write("b.yaml", std::string((3u << 20) + 1, 'x'));
  EXPECT_EQ(error_of(big, kMaxTextFileBytes >> 5), big.string() + ": is 4 MB; at most 2 MB is read");
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
  test::TempDir dir;
  EXPECT_EQ(error_of(dir.path() / "none", 10), (dir.path() / "none").string() + ": cannot read: no such file");
  EXPECT_EQ(error_of(dir.path(), 10), dir.path().string() + ": cannot read: a folder, not a regular file");
  const auto fifo = dir.path() / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of(fifo, 10), fifo.string() + ": cannot read: a FIFO, not a regular file");
  EXPECT_EQ(error_of("/dev/zero", 10), "/dev/zero: cannot read: a character device, not a regular file");
}

TEST(InputFile, ImageHeaderSizes) {
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\0\x01\0\0\0\0\x02\x03", 8);  // 65536 x 515
  EXPECT_EQ(image_header_size(png).width, 65536u);
  EXPECT_EQ(image_header_size(png).height, 515u);
  const auto pgm = image_header_size("P5\n# a comment 12 34\n 640\t480\n255\n");
  EXPECT_EQ(pgm.width, 640u);
  EXPECT_EQ(pgm.height, 480u);
  EXPECT_EQ(image_header_size("P5 640").height, 0u);  // cut short
  EXPECT_EQ(image_header_size("GIF89a").width, 0u);
  EXPECT_EQ(image_header_size("").width, 0u);
}

}  // namespace
}  // namespace smbc::core
