// Output video for synth and run: frames go to a temporary file or folder beside the target and
// are renamed into place at the end, so that an interrupted or failed run leaves no half-written
// video behind.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

namespace smbc::apps {

class FrameSink {
 public:
  // mp4: DIR/NAME.mp4 (H.264 where OpenCV's FFmpeg has an encoder, else MPEG-4 part 2);
  // png: DIR/frames/frame_NNNNNN.png.
  FrameSink(const std::filesystem::path& dir, const std::string& name, const std::string& format, double fps,
            cv::Size size);
  ~FrameSink();  // removes the temporary file or folder unless committed
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  void write(const cv::Mat& frame, std::uint64_t index);
  void commit();
  const std::filesystem::path& target() const { return target_; }

 private:
  std::string format_;
  std::filesystem::path target_, temp_;
  cv::VideoWriter writer_;
  bool done_ = false;
};

}  // namespace smbc::apps
