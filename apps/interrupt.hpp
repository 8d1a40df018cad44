// SIGINT and SIGTERM for long commands: the handler only records the signal; the command sees it
// between two steps (frames, ticks), finishes what it must (zero commands, complete outputs) and
// throws Interrupted, which main turns into exit status 128 + the signal (130, 143).
#pragma once

#include <csignal>
#include <stdexcept>
#include <string>

namespace smbc::apps {

// Installs the handlers for its lifetime (without SA_RESTART: a blocking read returns early).
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  // The signal received since construction, 0 when none.
  static int signal();

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

struct Interrupted : std::runtime_error {
  explicit Interrupted(int sig) : std::runtime_error(sig == SIGTERM ? "SIGTERM" : "SIGINT"), signal(sig) {}
  int signal;
};

}  // namespace smbc::apps
