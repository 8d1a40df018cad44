// Child processes and loopback sockets for the end-to-end tests: smbc (or any program) started by a
// shell with its output in files, killed when the test lets go of it (a failed assertion cannot
// leave a process behind), and a UDP socket on a free loopback port that receives JSON datagrams.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace smbc::test {

// A port of 127.0.0.1 that was free a moment ago (bound to port 0, read back, closed).
inline int free_port(int type = SOCK_STREAM) {
  const int fd = ::socket(AF_INET, type, 0);
  if (fd < 0) throw std::runtime_error("socket failed");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    ::close(fd);
    throw std::runtime_error("cannot bind a free port");
  }
  ::close(fd);
  return ntohs(addr.sin_port);
}

// A child process whose pid the test knows (popen hides it).
class Child {
 public:
  Child() = default;
  explicit Child(pid_t pid) : pid_(pid) {}
  Child(Child&& o) noexcept : pid_(std::exchange(o.pid_, -1)) {}
  Child& operator=(Child&& o) noexcept {
    std::swap(pid_, o.pid_);
    return *this;
  }
  ~Child() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  pid_t pid() const { return pid_; }
  // Whether it has ended (reaped: its pid is no longer ours).
  bool exited() {
    if (pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == pid_) pid_ = -1;
    return pid_ <= 0;
  }
  // Its exit code, or minus the signal that ended it.
  int wait_exit() {
    if (pid_ <= 0) return -1;  // never started, or reaped already
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
};

// Runs COMMAND with /bin/sh; the child dies with the test process.
inline Child spawn_shell(const std::string& command) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {  // only async-signal-safe calls from here: the parent may have threads
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return Child(pid);
}

// `smbc ARGS` (ARGS already quoted), stdout and stderr to files.
inline Child spawn(const std::string& args, const fs::path& out, const fs::path& err) {
  return spawn_shell("exec " + quote(SMBC_EXE) + " " + args + " >" + quote(out.string()) + " 2>" + quote(err.string()));
}

// Waits (up to 60 s) until DIR holds a temporary output (NAME.tmp.smbcPID...) of at least
// min_bytes: the command has installed its handlers and is writing (min_bytes past a header:
// it has done some work).
inline bool wait_for_temp_output(const fs::path& dir, std::uintmax_t min_bytes = 0) {
  for (int i = 0; i < 6000; ++i) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().filename().string().find(".tmp.smbc") != std::string::npos &&
          (min_bytes == 0 || (e.is_regular_file(ec) && e.file_size(ec) >= min_bytes)))
        return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// A UDP socket on a free loopback port.
struct UdpListener {
  int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  int port = 0;
  UdpListener() {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    port = ntohs(a.sin_port);
  }
  UdpListener(const UdpListener&) = delete;
  UdpListener& operator=(const UdpListener&) = delete;
  ~UdpListener() { ::close(fd); }
  // The datagrams that arrive within timeout_ms of each other.
  std::vector<nlohmann::json> receive(int timeout_ms, std::size_t at_least = 0) const {
    std::vector<nlohmann::json> got;
    std::array<char, 65536> buf{};
    pollfd p{fd, POLLIN, 0};
    while (::poll(&p, 1, timeout_ms) > 0) {
      const auto n = ::recv(fd, buf.data(), buf.size(), 0);
      if (n > 0) got.push_back(nlohmann::json::parse(std::string(buf.data(), static_cast<std::size_t>(n))));
      if (at_least && got.size() >= at_least) break;
    }
    return got;
  }
};

}  // namespace smbc::test
