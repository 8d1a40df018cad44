#include "video_arguments.hpp"

#include <regex>

#include "arguments.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::apps {

cv::Size parse_size(const std::string& s, std::string& problem) {
  std::smatch m;
  if (!std::regex_match(s, m, std::regex(R"((\d{1,5})x(\d{1,5}))"))) {
    problem = "expected WIDTHxHEIGHT, e.g. 1280x720, got '" + s + "'";
    return {};
  }
  const int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 16 || h < 16 || w > 8192 || h > 8192) {
    problem = "each side must be 16..8192 px";
    return {};
  }
  return {w, h};
}

cv::Size parse_size(const std::string& s) {
  std::string problem;
  const cv::Size size = parse_size(s, problem);
  if (!problem.empty()) core::fail_argument("--size", problem);
  return size;
}

void add_camera_options(CLI::App* app, CLI::Option_group* group, CameraArgs& a, const std::string& help) {
  group->add_option("--camera", a.source,
                    help + ": a V4L2 index N or /dev/videoN, a GStreamer pipeline ending in appsink, or a URL");
  app->add_option("--size", a.size, "Camera: frame size WIDTHxHEIGHT")
      ->check(parsed_by([](const std::string& s, std::string& problem) { parse_size(s, problem); }, "WIDTHxHEIGHT"));
  app->add_option("--fps", a.fps, "Camera: frame rate to ask for")->check(positive_number());
  app->add_option("--fourcc", a.fourcc, "Camera: pixel format (4 characters)")
      ->check(CLI::Validator(
          [](std::string& s) { return s.size() == 4 ? std::string() : "must be 4 characters, got '" + s + "'"; },
          "FOURCC"))
      ->capture_default_str();
}

std::unique_ptr<io::FrameSource> open_camera(const CameraArgs& a) {
  io::CaptureParams p;
  if (!a.size.empty()) {
    const cv::Size s = parse_size(a.size);
    p.width = s.width;
    p.height = s.height;
  }
  p.fps = a.fps;
  p.fourcc = a.fourcc;
  return std::make_unique<io::FrameSource>(io::parse_source(a.source, "--camera"), p, "--camera");
}

}  // namespace smbc::apps
