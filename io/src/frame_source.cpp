#include "smbc/io/frame_source.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <limits>
#include <condition_variable>
#include <mutex>
#include <cmath>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>
#include <regex>

#include "smbc/core/input_file.hpp"
#include "smbc/core/input_error.hpp"

namespace smbc::io {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

SourceSpec parse_source(const std::string& text, const std::string& arg) {
  SourceSpec s;
  s.text = text;
  if (text.empty()) core::fail_argument(arg, "must name a camera, a GStreamer pipeline or a video file, got ''");
  static const std::regex index(R"(\d{1,6})"), device(R"(/dev/video(\d{1,6}))");
  std::smatch m;
  if (std::regex_match(text, index)) {
    s.kind = SourceKind::Device;
    s.index = std::stoi(text);
  } else if (std::regex_match(text, m, device)) {
    s.kind = SourceKind::Device;
    s.index = std::stoi(m[1].str());
  } else if (text.rfind("/dev/", 0) == 0) {
    core::fail_argument(arg, "a camera device must be /dev/videoN, got '" + text + "'");
  } else if (text.find("appsink") != std::string::npos) {
    s.kind = SourceKind::GStreamer;
  }
  return s;
}

struct FrameSource::Capture {
  cv::VideoCapture cap;
};

namespace {

std::string describe(const SourceSpec& s) {
  switch (s.kind) {
    case SourceKind::Device: return "/dev/video" + std::to_string(s.index);
    case SourceKind::GStreamer: return "the GStreamer pipeline '" + s.text + "'";
    case SourceKind::File: break;
  }
  return "'" + s.text + "'";
}

// stderr sent to /dev/null while it lives: FFmpeg and GStreamer print their own lines about a
// bad file or a missing device (FFmpeg's "moov atom not found"), which would come before our one
// line. Only while a source opens: later problems are ours to report.
class QuietStderr {
 public:
  QuietStderr() : saved_(::dup(STDERR_FILENO)) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    if (saved_ < 0) return;
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_;
};

}  // namespace

FrameSource::FrameSource(const SourceSpec& spec, const CaptureParams& params, const std::string& arg)
    : spec_(spec), params_(params), cap_(std::make_unique<Capture>()) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  // A path (not a URL) must be a regular file: a FIFO would block, a folder is "no such video".
  if (spec.kind == SourceKind::File && spec.text.find("://") == std::string::npos) {
    try {
      core::check_input_file(spec.text, std::numeric_limits<std::uintmax_t>::max());
    } catch (const core::InputError& e) {
      core::fail_argument(arg, "'" + spec.text + "': " + e.problem());
    }
  }
  std::optional<QuietStderr> quiet(std::in_place);
  cv::VideoCapture& cap = cap_->cap;
  bool ok = false;
  switch (spec.kind) {
    case SourceKind::Device: {
      std::vector<int> props;
      if (params.fourcc.size() == 4)
        props.insert(props.end(), {cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(params.fourcc[0], params.fourcc[1],
                                                                                 params.fourcc[2], params.fourcc[3])});
      if (params.width > 0) props.insert(props.end(), {cv::CAP_PROP_FRAME_WIDTH, params.width});
      if (params.height > 0) props.insert(props.end(), {cv::CAP_PROP_FRAME_HEIGHT, params.height});
      if (params.fps > 0) props.insert(props.end(), {cv::CAP_PROP_FPS, static_cast<int>(std::lround(params.fps))});
      ok = cap.open(spec.index, cv::CAP_V4L2, props);
      break;
    }
    case SourceKind::GStreamer: ok = cap.open(spec.text, cv::CAP_GSTREAMER); break;
    case SourceKind::File: ok = cap.open(spec.text, cv::CAP_FFMPEG); break;
  }
  if (!ok) {
    quiet.reset();
    core::fail_argument(arg, (spec.kind == SourceKind::File ? "cannot decode " : "cannot open ") + describe(spec));
  }
  opened_at_ = steady_seconds();
  Frame f;
  const bool got = read(f);
  quiet.reset();
  if (!got) core::fail_argument(arg, describe(spec) + " gives no frame (empty or corrupt)");
  size_ = f.image.size();
  first_ = std::move(f);
}

double FrameSource::now() const { return steady_seconds() - opened_at_; }

FrameSource::~FrameSource() = default;

std::uint64_t FrameSource::frame_count() const {
  if (live()) return 0;
  const double n = cap_->cap.get(cv::CAP_PROP_FRAME_COUNT);
  return n >= 1.0 && std::isfinite(n) ? static_cast<std::uint64_t>(n) : 0;
}

double FrameSource::fps() const {
  const double f = cap_->cap.get(cv::CAP_PROP_FPS);
  return f > 0.0 && std::isfinite(f) ? f : 0.0;
}

bool FrameSource::read(Frame& out) {
  if (first_) {
    out = std::move(*first_);
    first_.reset();
    return true;
  }
  cv::Mat img;
  if (!cap_->cap.read(img) || img.empty()) return false;
  out.image = img;
  out.index = next_++;
  out.dropped = 0;
  if (live()) {
    out.t = steady_seconds() - opened_at_;
  } else {
    // The container's time when it has one and it moves forward; else index / fps.
    const double ms = cap_->cap.get(cv::CAP_PROP_POS_MSEC);
    const double rate = params_.fps > 0.0 ? params_.fps : (fps() > 0.0 ? fps() : 30.0);
    double t = static_cast<double>(out.index) / rate;
    if (std::isfinite(ms) && ms >= 0.0 && (out.index == 0 || ms / 1000.0 > last_t_) && params_.fps <= 0.0) t = ms / 1000.0;
    if (t <= last_t_) t = last_t_ + 1.0 / rate;
    out.t = t;
  }
  last_t_ = out.t;
  return true;
}

struct LiveFrames::Slot {
  std::shared_ptr<FrameSource> source;
  std::mutex mutex;
  std::condition_variable ready;
  std::optional<Frame> frame;
  std::uint64_t given = 0, taken = 0;
  bool stop = false, ended = false;
};

LiveFrames::LiveFrames(std::shared_ptr<FrameSource> source, double stop_timeout_s)
    : slot_(std::make_shared<Slot>()), stop_timeout_s_(stop_timeout_s) {
  slot_->source = std::move(source);
  thread_ = std::thread([slot = slot_] {
    Frame f;
    while (true) {
      {
        std::lock_guard lock(slot->mutex);
        if (slot->stop) break;
      }
      if (!slot->source->read(f)) break;
      {
        std::lock_guard lock(slot->mutex);
        ++slot->given;
        slot->frame = std::move(f);
        slot->frame->dropped = slot->given - slot->taken - 1;
      }
      slot->ready.notify_all();
    }
    std::lock_guard lock(slot->mutex);
    slot->ended = true;
    slot->ready.notify_all();
  });
}

LiveFrames::~LiveFrames() { stop(); }

void LiveFrames::stop() {
  if (!thread_.joinable()) return;
  std::unique_lock lock(slot_->mutex);
  slot_->stop = true;
  const bool ended = slot_->ready.wait_for(lock, std::chrono::duration<double>(stop_timeout_s_), [&] { return slot_->ended; });
  lock.unlock();
  if (ended)
    thread_.join();
  else
    thread_.detach();  // blocked in a read: it holds the slot and the source until the process ends
}

bool LiveFrames::ended() const {
  std::lock_guard lock(slot_->mutex);
  return slot_->ended;
}

bool LiveFrames::take(Frame& out, double timeout_s) {
  std::unique_lock lock(slot_->mutex);
  slot_->ready.wait_for(lock, std::chrono::duration<double>(timeout_s),
                        [&] { return slot_->frame.has_value() || slot_->ended; });
  if (!slot_->frame) return false;
  out = std::move(*slot_->frame);
  slot_->frame.reset();
  ++slot_->taken;
  return true;
}

}  // namespace smbc::io
