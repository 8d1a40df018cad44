// The video arguments that several commands share: --size, and the live source of `smbc run`
// and `smbc calibrate` (--camera SOURCE with --size, --fps and --fourcc for a V4L2 device), opened
// through the one source parser (io/frame_source.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "smbc/io/frame_source.hpp"

namespace smbc::apps {

// --size WIDTHxHEIGHT, each side 16..8192 px; on bad input, {} and the problem in `problem`.
cv::Size parse_size(const std::string& s, std::string& problem);
// The same, throwing core::InputError for --size.
cv::Size parse_size(const std::string& s);

struct CameraArgs {
  std::string source;  // empty: not given
  std::string size;    // WIDTHxHEIGHT, empty: the device's
  double fps = 0.0;    // 0: the device's
  std::string fourcc = "MJPG";
};

// --camera SOURCE into `group` (one of the command's sources), --size, --fps and --fourcc on `app`.
void add_camera_options(CLI::App* app, CLI::Option_group* group, CameraArgs& args, const std::string& help);

// Opens args.source (throws core::InputError naming --camera or --size).
std::unique_ptr<io::FrameSource> open_camera(const CameraArgs& args);

}  // namespace smbc::apps
