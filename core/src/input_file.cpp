#include "smbc/core/input_file.hpp"

#include <sys/stat.h>

#include <cctype>
#include <fstream>
#include <sstream>

#include "smbc/core/input_error.hpp"

namespace smbc::core {

namespace {

std::string megabytes(std::uintmax_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB"; }

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

void check_input_file(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) fail_file(file.string(), "cannot read: no such file");
  if (!S_ISREG(st.st_mode))
    fail_file(file.string(), std::string("cannot read: ") + kind_of(st.st_mode) + ", not a regular file");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    fail_file(file.string(), "is " + megabytes(static_cast<std::uintmax_t>(st.st_size)) + "; at most " +
                                 megabytes(max_bytes) + " is read");
}

std::string read_input_file(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  check_input_file(file, max_bytes);
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  if (in) s << in.rdbuf();
  if (!in || in.bad()) fail_file(file.string(), "cannot read");
  return s.str();
}

ImageSize image_header_size(const std::string& b) {
  auto u32 = [&](std::size_t at) {
    return (std::uint64_t(std::uint8_t(b[at])) << 24) | (std::uint64_t(std::uint8_t(b[at + 1])) << 16) |
           (std::uint64_t(std::uint8_t(b[at + 2])) << 8) | std::uint64_t(std::uint8_t(b[at + 3]));
  };
  // PNG: the 8-byte signature, then the IHDR chunk (length, "IHDR", width, height).
  if (b.size() >= 24 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 && b.compare(12, 4, "IHDR") == 0)
    return {u32(16), u32(20)};
  // PNM: "P1".."P6", then width and height as decimal words, with '#' comments to the line's end.
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') {
    std::size_t i = 2;
    std::uint64_t dims[2] = {0, 0};
    for (auto& d : dims) {
      while (i < b.size() && (std::isspace(static_cast<unsigned char>(b[i])) || b[i] == '#')) {
        if (b[i] == '#')
          while (i < b.size() && b[i] != '\n') ++i;
        else
          ++i;
      }
      const std::size_t start = i;
      while (i < b.size() && std::isdigit(static_cast<unsigned char>(b[i])) && i - start < 12) d = d * 10 + (b[i++] - '0');
      if (i == start) return {};
    }
    return {dims[0], dims[1]};
  }
  return {};
}

std::optional<std::string> image_size_problem(std::uint64_t width, std::uint64_t height) {
  if (static_cast<double>(width) * static_cast<double>(height) <= static_cast<double>(kMaxInputImagePixels))
    return std::nullopt;
  return "is " + std::to_string(width) + " x " + std::to_string(height) + " px; at most " +
         std::to_string(kMaxInputImagePixels) + " px are read";
}

}  // namespace smbc::core
