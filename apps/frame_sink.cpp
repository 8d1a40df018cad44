#include "frame_sink.hpp"

#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include "smbc/core/atomic_file.hpp"


namespace smbc::apps {

namespace fs = std::filesystem;

FrameSink::FrameSink(const fs::path& dir, const std::string& name, const std::string& format, double fps, cv::Size size)
    : format_(format) {
  const std::string tag = core::temp_suffix();
  if (format == "mp4") {
    target_ = dir / (name + ".mp4");
    temp_ = dir / (name + tag + ".mp4");
    for (const char* cc : {"avc1", "mp4v"}) {
      writer_.open(temp_.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc(cc[0], cc[1], cc[2], cc[3]), fps, size);
      if (writer_.isOpened()) break;
    }
    if (!writer_.isOpened())
      throw std::runtime_error("cannot open an mp4 writer (OpenCV's FFmpeg backend) for '" + target_.string() + "'");
  } else {
    target_ = dir / "frames";
    temp_ = dir / ("frames" + tag);
    fs::create_directories(temp_);
  }
}

FrameSink::~FrameSink() {
  if (!done_) {
    writer_.release();
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
}

void FrameSink::write(const cv::Mat& frame, std::uint64_t index) {
  if (format_ == "mp4") {
    writer_.write(frame);
  } else {
    std::ostringstream name;
    name << "frame_" << std::setw(6) << std::setfill('0') << index << ".png";
    if (!cv::imwrite((temp_ / name.str()).string(), frame)) throw std::runtime_error("cannot write frame " + name.str());
  }
}

void FrameSink::commit() {
  writer_.release();
  std::error_code ec;
  fs::remove_all(target_, ec);
  fs::rename(temp_, target_);
  done_ = true;
}

}  // namespace smbc::apps
