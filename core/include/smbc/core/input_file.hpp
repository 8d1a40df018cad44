// Input files are read only when they are what they claim to be: a regular file (a folder is not
// one; a FIFO or a device such as /dev/zero could block or never end), no larger than a cap fixed
// by its kind. The check comes before any read, and its error names the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace smbc::core {

// Caps by kind of file: text (YAML, CSV) and images. Far above any real configuration or map.
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{64} << 20;
inline constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t{512} << 20;
// Pixels of an image read from a file (a map, a calibration view), checked on its header before
// it is decoded: a small compressed file can hold a huge image. 10000 x 10000.
inline constexpr std::uint64_t kMaxInputImagePixels = 100'000'000;

// Throws InputError naming `file`: "cannot read: no such file", "cannot read: a FIFO, not a regular
// file", "is 80 MB; at most 64 MB is read". Symbolic links are followed.
void check_input_file(const std::filesystem::path& file, std::uintmax_t max_bytes);

// The whole file, after check_input_file.
std::string read_input_file(const std::filesystem::path& file, std::uintmax_t max_bytes);

// Width and height from a PNG's or a PNM's (PGM, PPM, PBM) header, before it is decoded: what
// the image will cost. {0, 0} for other formats or a header that cannot be read.
struct ImageSize {
  std::uint64_t width = 0, height = 0;
};
ImageSize image_header_size(const std::string& bytes);
// "is W x H px; at most N px are read" when the header or the decoded size is above
// kMaxInputImagePixels, else nullopt.
std::optional<std::string> image_size_problem(std::uint64_t width, std::uint64_t height);

}  // namespace smbc::core
