#include "smbc/io/sinks.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "mqtt_client.hpp"
#include "posix.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/io/command_json.hpp"
#include "uri.hpp"

namespace smbc::io {

namespace {

using Clock = std::chrono::steady_clock;

// ---- URIs ----

const std::string kForms =
    "csv:FILE, jsonl:FILE, jsonl:-, udp://HOST:PORT, serial://DEVICE?baud=N or mqtt://HOST[:PORT]/TOPIC";

bool all_digits(const std::string& s) {
  return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
}

std::string baud_choices() {
  std::string s;
  for (int b : kSerialBauds) s += (s.empty() ? "" : ", ") + std::to_string(b);
  return s;
}

speed_t baud_constant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      throw std::logic_error("baud " + std::to_string(baud) + " is not in kSerialBauds");
  }
}

// A bad input at start; a failure like any other when reopening (the input was good at start).
[[noreturn]] void fail_open(const SinkSpec& spec, bool reopening, const std::string& problem) {
  if (reopening) throw std::runtime_error(spec.uri + ": " + problem);
  throw core::InputError::argument("--send", "'" + spec.uri + "': " + problem);
}

[[noreturn]] void fail_uri(const std::string& argument, const std::string& uri, const std::string& problem) {
  throw core::InputError::argument(argument, "'" + uri + "': " + problem);
}

// ---- csv, jsonl ----

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

constexpr const char* kCsvHeader = "t,robot,tag_id,status,v,omega,v_R,v_L,wheel_R,wheel_L\n";

std::string csv_row(const RobotCommand& c) {
  using core::format_exact;
  return format_exact(c.t) + ',' + csv_field(c.robot) + ',' + std::to_string(c.tag_id) + ',' + csv_field(c.status) +
         ',' + format_exact(c.v) + ',' + format_exact(c.omega) + ',' + format_exact(c.v_R) + ',' + format_exact(c.v_L) +
         ',' + format_exact(c.wheel_R) + ',' + format_exact(c.wheel_L) + '\n';
}

class FileSink final : public CommandSink {
 public:
  FileSink(const SinkSpec& spec, bool reopening) : CommandSink(spec.uri), csv_(spec.kind == SinkKind::Csv) {
    bool empty = !reopening;
    if (spec.path == "-") {
      file_ = stdout;
    } else {
      file_ = std::fopen(spec.path.c_str(), reopening ? "a" : "w");
      if (file_ == nullptr)
        fail_open(spec, reopening, "cannot open '" + spec.path + "' for writing: " + detail::errno_text(errno));
      owned_ = true;
      struct stat st {};
      empty = ::fstat(::fileno(file_), &st) == 0 && st.st_size == 0;
    }
    if (csv_ && empty) write(kCsvHeader);
  }
  ~FileSink() override {
    if (owned_) std::fclose(file_);
  }

  void send(const std::vector<RobotCommand>& commands) override {
    std::string text;
    for (const RobotCommand& c : commands) text += csv_ ? csv_row(c) : to_json(c) + '\n';
    write(text);
  }

 private:
  // Written through to the kernel at once, so that a killed run loses nothing.
  void write(const std::string& text) {
    errno = 0;
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0) {
      const int err = errno;
      std::clearerr(file_);
      throw std::runtime_error(name() + ": cannot write: " + (err != 0 ? detail::errno_text(err) : "write error"));
    }
  }

  bool csv_;
  FILE* file_ = nullptr;
  bool owned_ = false;
};

// ---- udp ----

class UdpSink final : public CommandSink {
 public:
  explicit UdpSink(const SinkSpec& spec) : CommandSink(spec.uri) {
    sockaddr_in addr{};
    try {
      addr = detail::resolve_ipv4(spec.host, spec.port);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(name() + ": " + e.what());
    }
    fd_ = detail::Fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
    if (!fd_) throw std::runtime_error(name() + ": cannot make a socket: " + detail::errno_text(errno));
    // Connected, so that the ICMP "port unreachable" of a datagram comes back as ECONNREFUSED.
    if (::connect(fd_.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
      throw std::runtime_error(name() + ": cannot connect: " + detail::errno_text(errno));
  }

  void send(const std::vector<RobotCommand>& commands) override {
    for (const RobotCommand& c : commands) {
      const std::string datagram = to_json(c);
      if (::send(fd_.get(), datagram.data(), datagram.size(), 0) >= 0) continue;
      const int err = errno;
      // A full socket buffer drops the datagram, as a busy network would: not an outage.
      if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS || err == EINTR) continue;
      throw std::runtime_error(name() + ": send failed: " + detail::errno_text(err));
    }
    if (!commands.empty()) ++clean_ticks_;
  }
  // A refusal shows at the send after the refused datagram: two clean ticks say the peer listens.
  bool ready() const override { return clean_ticks_ >= 2; }

 private:
  detail::Fd fd_;
  int clean_ticks_ = 0;
};

// ---- serial ----

class SerialSink final : public CommandSink {
 public:
  static constexpr auto kWriteTimeout = std::chrono::milliseconds(100);

  SerialSink(const SinkSpec& spec, std::map<std::string, LineTemplate> templates, bool reopening)
      : CommandSink(spec.uri), baud_(spec.baud), templates_(std::move(templates)) {
    fd_ = detail::Fd(::open(spec.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
    if (!fd_) throw std::runtime_error(name() + ": cannot open " + spec.path + ": " + detail::errno_text(errno));
    if (!::isatty(fd_.get())) fail_open(spec, reopening, spec.path + " is not a terminal (a serial device)");
    termios tio{};
    if (::tcgetattr(fd_.get(), &tio) != 0)
      throw std::runtime_error(name() + ": cannot read the line settings: " + detail::errno_text(errno));
    ::cfmakeraw(&tio);
    tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
    tio.c_cflag |= CS8 | CLOCAL | CREAD;
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    const speed_t speed = baud_constant(spec.baud);
    if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
        ::tcsetattr(fd_.get(), TCSANOW, &tio) != 0)
      throw std::runtime_error(name() + ": cannot set " + std::to_string(spec.baud) +
                               " baud 8N1: " + detail::errno_text(errno));
  }

  void send(const std::vector<RobotCommand>& commands) override {
    for (const RobotCommand& c : commands) {
      const auto it = templates_.find(c.robot);
      if (it != templates_.end()) write_all(render(it->second, c));
    }
  }

 private:
  // A line goes out whole or the sink fails: half a line would be garbage to the firmware.
  void write_all(std::string_view data) {
    const auto deadline = Clock::now() + kWriteTimeout;
    while (!data.empty()) {
      const ssize_t n = ::write(fd_.get(), data.data(), data.size());
      if (n > 0) {
        data.remove_prefix(static_cast<std::size_t>(n));
        continue;
      }
      const int err = n < 0 ? errno : EAGAIN;
      if (err == EINTR) continue;
      if (err != EAGAIN && err != EWOULDBLOCK)
        throw std::runtime_error(name() + ": write failed: " + detail::errno_text(err));
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0)
        throw std::runtime_error(name() + ": the device takes no more data (more than " + std::to_string(baud_) +
                                 " baud carries?)");
      pollfd p{fd_.get(), POLLOUT, 0};
      ::poll(&p, 1, static_cast<int>(left));  // a hang-up shows as the next write's error
    }
  }

  int baud_;
  std::map<std::string, LineTemplate> templates_;
  detail::Fd fd_;
};

// ---- mqtt ----

class MqttSink final : public CommandSink {
 public:
  static constexpr auto kConnectTimeout = std::chrono::seconds(2);
  static constexpr auto kFlushTimeout = std::chrono::seconds(1);

  explicit MqttSink(const SinkSpec& spec)
      : CommandSink(spec.uri), topic_(spec.topic), opened_(Clock::now()), client_(spec.host, spec.port, hooks(), 0.0) {
    if (client_.state() == detail::MqttClient::State::Failed)
      throw std::runtime_error(name() + ": " + client_.problem());
  }

  void send(const std::vector<RobotCommand>& commands) override {
    switch (client_.state()) {
      case detail::MqttClient::State::Failed:
        throw std::runtime_error(name() + ": " + client_.problem());
      case detail::MqttClient::State::Connecting:
        if (Clock::now() - opened_ > kConnectTimeout)
          throw std::runtime_error(name() + ": the broker did not accept the connection within " +
                                   std::to_string(kConnectTimeout.count()) + " s");
        // Only the newest command of each robot waits for the connection: older ones are stale.
        for (const RobotCommand& c : commands) pending_[c.robot] = c;
        return;
      case detail::MqttClient::State::Connected:
        break;
    }
    for (const RobotCommand& c : commands) pending_.erase(c.robot);  // superseded
    publish_pending();
    for (const RobotCommand& c : commands) publish(c);
  }

  void flush() override {
    const auto deadline = Clock::now() + kFlushTimeout;
    if (!client_.wait_connected(deadline)) {
      const std::string problem = client_.problem();
      throw std::runtime_error(name() + ": " + (problem.empty() ? "no connection to the broker" : problem) + "; " +
                               std::to_string(pending_.size()) + " commands not sent");
    }
    publish_pending();
    std::unique_lock lock(count_m_);
    if (!count_cv_.wait_until(lock, deadline, [&] { return published_ >= queued_; }))
      throw std::runtime_error(name() + ": " + std::to_string(queued_ - published_) + " commands not sent within " +
                               std::to_string(kFlushTimeout.count()) + " s");
  }

  bool ready() const override { return client_.state() == detail::MqttClient::State::Connected; }

 private:
  detail::MqttClient::Hooks hooks() {
    detail::MqttClient::Hooks h;
    h.published = [this](int) {
      std::lock_guard lock(count_m_);
      ++published_;
      count_cv_.notify_all();
    };
    return h;
  }

  void publish_pending() {
    for (const auto& [robot, c] : pending_) publish(c);
    pending_.clear();
  }

  void publish(const RobotCommand& c) {
    const std::string topic = topic_ + "/" + c.robot;
    const std::string payload = to_json(c);
    const int rc = mosquitto_publish(client_.handle(), nullptr, topic.c_str(), static_cast<int>(payload.size()),
                                     payload.data(), /*qos=*/0, /*retain=*/false);
    if (rc != MOSQ_ERR_SUCCESS) {
      // The network thread may not have seen the loss yet: say it as it will.
      const bool lost = rc == MOSQ_ERR_NO_CONN || rc == MOSQ_ERR_CONN_LOST;
      throw std::runtime_error(name() + (lost ? ": connection lost: " : ": publish failed: ") +
                               detail::mqtt_error(rc, errno));
    }
    std::lock_guard lock(count_m_);
    ++queued_;
  }

  std::string topic_;
  Clock::time_point opened_;
  std::map<std::string, RobotCommand> pending_;  // while connecting
  std::mutex count_m_;
  std::condition_variable count_cv_;
  unsigned long long queued_ = 0, published_ = 0;  // PUBLISH packets handed over and written out
  detail::MqttClient client_;                      // last: its thread stops before the members its hooks use go
};

}  // namespace

namespace detail {

SinkSpec parse_uri(const std::string& uri, const std::string& argument, bool listening) {
  const auto colon = uri.find(':');
  if (colon == std::string::npos) fail_uri(argument, uri, "expected " + kForms);
  const std::string scheme = uri.substr(0, colon);
  const auto kind = kSinkKindNames.parse(scheme);
  if (!kind) fail_uri(argument, uri, "unknown scheme '" + scheme + "' (" + kSinkKindNames.choices() + ")");
  SinkSpec spec;
  spec.kind = *kind;
  spec.uri = uri;
  std::string rest = uri.substr(colon + 1);

  if (spec.kind == SinkKind::Csv || spec.kind == SinkKind::Jsonl) {
    if (rest.empty()) fail_uri(argument, uri, "no file name (" + scheme + ":FILE)");
    spec.path = rest;
    return spec;
  }

  const std::string form = spec.kind == SinkKind::Udp      ? "udp://HOST:PORT"
                           : spec.kind == SinkKind::Serial ? "serial:///dev/DEVICE?baud=N"
                                                           : "mqtt://HOST[:PORT]/TOPIC";
  if (rest.rfind("//", 0) != 0) fail_uri(argument, uri, "expected " + form);
  rest.erase(0, 2);
  std::string query;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    query = rest.substr(q + 1);
    rest.resize(q);
  }
  const auto slash = rest.find('/');
  const std::string authority = rest.substr(0, slash);
  const std::string path = slash == std::string::npos ? "" : rest.substr(slash);

  if (spec.kind == SinkKind::Serial) {
    if (!authority.empty() || path.size() < 2)
      fail_uri(argument, uri, "the device must be an absolute path (serial:///dev/ttyUSB0)");
    spec.path = path;
    std::size_t start = 0;
    while (!query.empty() && start <= query.size()) {
      const auto end = std::min(query.find('&', start), query.size());
      const std::string option = query.substr(start, end - start);
      const auto eq = option.find('=');
      const std::string key = option.substr(0, eq), value = eq == std::string::npos ? "" : option.substr(eq + 1);
      if (key != "baud") fail_uri(argument, uri, "unknown option '" + key + "' (only baud=N)");
      const int baud = all_digits(value) ? std::stoi(value) : -1;
      if (std::find(std::begin(kSerialBauds), std::end(kSerialBauds), baud) == std::end(kSerialBauds))
        fail_uri(argument, uri, "baud must be one of " + baud_choices() + ", got '" + value + "'");
      spec.baud = baud;
      start = end + 1;
    }
    return spec;
  }

  if (!query.empty()) fail_uri(argument, uri, "unexpected '?" + query + "'");
  const auto port_colon = authority.rfind(':');
  spec.host = authority.substr(0, port_colon);
  if (spec.host.empty()) fail_uri(argument, uri, "no host (" + form + ")");
  if (spec.host.find_first_of(":[]") != std::string::npos)
    fail_uri(argument, uri, "IPv6 addresses are not supported; give an IPv4 address or a name");
  const bool any_port = listening && spec.kind == SinkKind::Udp;  // a receiver binds any free port
  if (port_colon == std::string::npos) {
    if (spec.kind == SinkKind::Udp) fail_uri(argument, uri, "no port (" + form + ")");
    spec.port = 1883;
  } else {
    const std::string text = authority.substr(port_colon + 1);
    const int port = all_digits(text) ? std::stoi(text) : -1;
    if (port < (any_port ? 0 : 1) || port > 65535)
      fail_uri(argument, uri,
               "the port must be a number from " + std::string(any_port ? "0" : "1") + " to 65535, got '" + text + "'");
    spec.port = port;
  }
  if (spec.kind == SinkKind::Udp) {
    if (!path.empty()) fail_uri(argument, uri, "unexpected '" + path + "' after the port");
    return spec;
  }
  spec.topic = path.empty() ? "" : path.substr(1);
  while (!spec.topic.empty() && spec.topic.back() == '/') spec.topic.pop_back();
  if (spec.topic.empty()) fail_uri(argument, uri, "no topic (" + form + ")");
  if (spec.topic.find_first_of("+#") != std::string::npos)
    fail_uri(argument, uri, "the topic must not hold the wildcards + or #");
  return spec;
}

}  // namespace detail

SinkSpec parse_sink(const std::string& uri) { return detail::parse_uri(uri, "--send", false); }

std::unique_ptr<CommandSink> open_sink(const SinkSpec& spec,
                                       const std::map<std::string, LineTemplate>& templates_by_robot, bool reopening) {
  switch (spec.kind) {
    case SinkKind::Csv:
    case SinkKind::Jsonl:
      return std::make_unique<FileSink>(spec, reopening);
    case SinkKind::Udp:
      return std::make_unique<UdpSink>(spec);
    case SinkKind::Serial:
      if (templates_by_robot.empty())
        fail_open(spec, reopening, "no robot has a line template, so nothing would be sent");
      for (const auto& [robot, line] : templates_by_robot) {
        try {
          validate(line);
        } catch (const core::InputError& e) {
          fail_open(spec, reopening, "robot '" + robot + "': " + e.what());
        }
      }
      return std::make_unique<SerialSink>(spec, templates_by_robot, reopening);
    case SinkKind::Mqtt:
      return std::make_unique<MqttSink>(spec);
  }
  throw std::logic_error("unknown sink kind");
}

// ---- SinkSet ----

SinkSet::SinkSet(Report report, double retry_s) : report_(std::move(report)), retry_s_(retry_s) {
  if (!(std::isfinite(retry_s) && retry_s >= 0.0))
    throw core::InputError::quantity("retry_s", "must be a non-negative number, got " + core::format_number(retry_s));
}

SinkSet::~SinkSet() = default;

void SinkSet::add(const SinkSpec& spec, const std::map<std::string, LineTemplate>& templates_by_robot) {
  Entry e{spec, templates_by_robot, nullptr, false, {}};
  try {
    e.sink = open_sink(spec, templates_by_robot);
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& ex) {
    fail(e, ex.what());
  }
  entries_.push_back(std::move(e));
}

void SinkSet::send(const std::vector<RobotCommand>& commands) {
  for (Entry& e : entries_) {
    if (!e.sink) {
      const auto now = Clock::now();
      if (now - e.last_attempt < std::chrono::duration<double>(retry_s_)) continue;
      e.last_attempt = now;
      try {
        e.sink = open_sink(e.spec, e.templates, /*reopening=*/true);
      } catch (...) {
        continue;  // the same outage: reported already
      }
    }
    attempt(e, [&] { e.sink->send(commands); });
  }
}

void SinkSet::flush() {
  for (Entry& e : entries_) {
    if (e.sink) attempt(e, [&] { e.sink->flush(); });
  }
}

template <class F>
void SinkSet::attempt(Entry& e, F&& f) {
  try {
    f();
  } catch (const std::exception& ex) {
    fail(e, ex.what());
    return;
  } catch (...) {
    fail(e, e.spec.uri + ": unknown error");
    return;
  }
  if (e.failed && e.sink->ready()) recovered(e);
}

std::vector<std::string> SinkSet::failing() const {
  std::vector<std::string> uris;
  for (const Entry& e : entries_)
    if (e.failed) uris.push_back(e.spec.uri);
  return uris;
}

void SinkSet::fail(Entry& e, const std::string& problem) {
  e.sink.reset();
  e.last_attempt = Clock::now();
  if (e.failed) return;
  e.failed = true;
  if (report_) report_(problem + "; retrying every " + core::format_number(retry_s_) + " s");
}

void SinkSet::recovered(Entry& e) {
  e.failed = false;
  if (report_) report_(e.spec.uri + ": works again");
}

}  // namespace smbc::io
