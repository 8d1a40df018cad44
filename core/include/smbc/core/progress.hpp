// A progress line with an ETA for long commands, on stderr, and only when stderr is a terminal:
// logs, pipes and tests see nothing. "synth doors: 120/301 frames (40 %), 12 s left".
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace smbc::core {

class Progress {
 public:
  // total: the count that means done; enabled defaults to "stderr is a terminal".
  Progress(std::string label, std::size_t total, std::string unit);
  Progress(std::string label, std::size_t total, std::string unit, bool enabled);
  ~Progress();  // clears the line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Redraws at most 10 times a second, and always at done == total.
  void update(std::size_t done);
  // Wipes the line, so that a line printed on stdout does not run into it; the next update draws
  // it again.
  void clear();
  bool enabled() const { return enabled_; }

 private:
  std::string label_, unit_;
  std::size_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

// "12 s", "3 min 05 s": what the ETA reads; seconds < 0 or non-finite read "?".
std::string format_duration(double seconds);

}  // namespace smbc::core
