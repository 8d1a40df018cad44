// A private MQTT broker for a test: /usr/sbin/mosquitto on a free loopback port, started as a child
// process with its own configuration in a temporary folder and killed at the end (or when the test
// process dies). Tests GTEST_SKIP() when the broker is not installed (scripts/setup installs it).
#pragma once

#include <pwd.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "child_process.hpp"

namespace smbc::test {

inline constexpr const char* kMosquittoPath = "/usr/sbin/mosquitto";
inline constexpr const char* kNoMosquitto = "/usr/sbin/mosquitto is not installed; run scripts/setup";

inline bool mosquitto_available() { return ::access(kMosquittoPath, X_OK) == 0; }

// Whether something accepts TCP connections on 127.0.0.1:port.
inline bool accepts_connections(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return ok;
}

class MosquittoBroker {
 public:
  // port 0: a free one. Throws std::runtime_error when the broker does not listen within 2 s.
  explicit MosquittoBroker(int port = 0) : port_(port == 0 ? free_port() : port) { start(); }
  ~MosquittoBroker() { stop(); }
  MosquittoBroker(const MosquittoBroker&) = delete;
  MosquittoBroker& operator=(const MosquittoBroker&) = delete;

  int port() const { return port_; }
  bool running() const { return child_.pid() > 0; }

  // Kills the broker now (a lost broker, for the clients).
  void stop() { child_ = Child(); }

  // Starts it again on the same port.
  void start() {
    if (running()) return;
    const passwd* user = ::getpwuid(::geteuid());
    // As root, mosquitto would drop to the user "mosquitto", who cannot read our temp folder.
    const std::string config = dir_.write("mosquitto.conf", "listener " + std::to_string(port_) +
                                                                " 127.0.0.1\nallow_anonymous true\npersistence false\n"
                                                                "log_dest none\nuser " +
                                                                std::string(user ? user->pw_name : "root") + "\n")
                                   .string();
    child_ = spawn_shell("exec " + quote(kMosquittoPath) + " -c " + quote(config) + " >/dev/null 2>&1");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!accepts_connections(port_)) {
      if (child_.exited())
        throw std::runtime_error("mosquitto exited at start (port " + std::to_string(port_) + " taken?)");
      if (std::chrono::steady_clock::now() > deadline) {
        stop();
        throw std::runtime_error("mosquitto did not listen on port " + std::to_string(port_) + " within 2 s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

 private:
  TempDir dir_;
  int port_;
  Child child_;
};

}  // namespace smbc::test
