// Frame sources: where `smbc run` and `smbc calibrate` get their frames, through OpenCV's video I/O.
// One parser for every command's --camera and --video:
//   - a V4L2 camera: an index N or /dev/videoN, opened with the V4L2 backend at the size, rate
//     and FOURCC asked for (MJPG by default: a USB camera gives 30 fps at 720p only compressed);
//   - a GStreamer pipeline: any text that contains "appsink" (it must end in one);
//   - anything else: a file or URL that OpenCV's FFmpeg backend opens.
// Timing: a file's frames are timed by the container's timestamps (CAP_PROP_POS_MSEC), else by
// index / fps; live frames by the steady clock when they were grabbed, from the source's opening.
// Live sources are read by a capture thread into a one-frame slot (LiveFrames): the reader always
// gets the newest frame and the ones it never took are counted as dropped, so that a slow reader
// lags by at most one frame, never a growing queue.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <thread>

namespace smbc::io {

enum class SourceKind { Device, GStreamer, File };

struct SourceSpec {
  SourceKind kind = SourceKind::File;
  std::string text;  // as given
  int index = -1;    // Device: N of /dev/videoN
};

// Throws core::InputError::argument(arg, ...) for an empty text or a device path that is not
// /dev/videoN.
SourceSpec parse_source(const std::string& text, const std::string& arg);

struct CaptureParams {
  int width = 0, height = 0;  // px; 0: the device's default (Device only)
  double fps = 0.0;           // frames/s; Device: asked of it (0: its default); File: the rate
                              // used when the file has no timestamps (0: its container's)
  std::string fourcc = "MJPG";  // Device only
};

struct Frame {
  cv::Mat image;          // BGR
  double t = 0.0;         // s, capture time (see the top of this file)
  std::uint64_t index = 0;  // frames delivered so far, from 0
  std::uint64_t dropped = 0;  // frames the source gave that no reader took, in all, so far
};

// A source opened and read on the caller's thread (files; `calibrate`, which takes every frame).
class FrameSource {
 public:
  // Throws core::InputError::argument(arg, ...) when the source cannot be opened ("cannot open
  // /dev/video3", "cannot decode 'x.mp4'"), and when a file gives no first frame (empty, corrupt).
  FrameSource(const SourceSpec& spec, const CaptureParams& params, const std::string& arg);
  ~FrameSource();
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;

  // The next frame; false at the end of a file or when a device stops giving frames.
  bool read(Frame& out);
  bool live() const { return spec_.kind != SourceKind::File; }
  // The container's frame count (files), 0 when unknown.
  std::uint64_t frame_count() const;
  double fps() const;  // the container's or device's rate, 0 when unknown
  const SourceSpec& spec() const { return spec_; }
  cv::Size frame_size() const { return size_; }  // of the first frame
  // The source's clock now, s: what a live frame's t is measured on (0 at the opening).
  double now() const;

 private:
  SourceSpec spec_;
  CaptureParams params_;
  struct Capture;
  std::unique_ptr<Capture> cap_;
  std::optional<Frame> first_;  // read by the constructor to check the source
  std::uint64_t next_ = 0;
  double last_t_ = -1.0;
  double opened_at_ = 0.0;  // s, steady clock
  cv::Size size_;
};

// The capture thread and its one-frame slot, over a live FrameSource. The thread shares the
// source: a source that blocks in a read (a stream that stopped sending) cannot be interrupted, so
// stop() waits for it at most `stop_timeout_s` and then leaves the thread, and the source, to the
// end of the process instead of hanging the caller's shutdown.
class LiveFrames {
 public:
  explicit LiveFrames(std::shared_ptr<FrameSource> source, double stop_timeout_s = 0.25);
  ~LiveFrames();  // stop()
  LiveFrames(const LiveFrames&) = delete;
  LiveFrames& operator=(const LiveFrames&) = delete;

  // Waits up to timeout_s for a frame newer than the last one taken. false on timeout (the caller's
  // watchdog) or once the source has ended (ended() then says so).
  bool take(Frame& out, double timeout_s);
  bool ended() const;
  void stop();

 private:
  struct Slot;  // shared with the thread, which may outlive this object (see above)
  std::shared_ptr<Slot> slot_;
  double stop_timeout_s_;
  std::thread thread_;
};

// The steady clock in seconds, the time base of live frames.
double steady_seconds();

}  // namespace smbc::io
