#include "interrupt.hpp"

#include <atomic>

namespace smbc::apps {

namespace {

std::atomic<int> received{0};

extern "C" void on_signal(int sig) { received.store(sig); }

}  // namespace

InterruptGuard::InterruptGuard() {
  received = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int InterruptGuard::signal() { return received.load(); }

}  // namespace smbc::apps
