#include "smbc/io/receivers.hpp"

#include <arpa/inet.h>

#include <array>
#include <cerrno>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>

#include "mqtt_client.hpp"
#include "posix.hpp"
#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/io/command_json.hpp"
#include "smbc/io/sinks.hpp"
#include "uri.hpp"

namespace smbc::io {

// ---- CommandReceiver ----

std::vector<RobotCommand> CommandReceiver::poll() {
  std::vector<RobotCommand> arrived;
  receive(arrived);
  for (const RobotCommand& c : arrived) latest_[c.robot] = c;
  return arrived;
}

bool CommandReceiver::latest(const std::string& robot, RobotCommand& out) {
  poll();
  const auto it = latest_.find(robot);
  if (it == latest_.end()) return false;
  out = it->second;
  return true;
}

// ---- UDP ----

UdpCommandReceiver::UdpCommandReceiver(const std::string& host, int port) : host_(host) {
  const std::string where = "udp://" + host + ":" + std::to_string(port);
  const sockaddr_in addr = [&] {
    try {
      return detail::resolve_ipv4(host, port);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
  }();
  detail::Fd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (!fd) throw std::runtime_error(where + ": cannot make a socket: " + detail::errno_text(errno));
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    throw std::runtime_error(where + ": cannot bind: " + detail::errno_text(errno));
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (::getsockname(fd.get(), reinterpret_cast<sockaddr*>(&bound), &len) != 0)
    throw std::runtime_error(where + ": cannot read the bound port: " + detail::errno_text(errno));
  port_ = ntohs(bound.sin_port);
  fd_ = fd.release();
}

UdpCommandReceiver::~UdpCommandReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

std::string UdpCommandReceiver::name() const { return "udp://" + host_ + ":" + std::to_string(port_); }

void UdpCommandReceiver::receive(std::vector<RobotCommand>& out) {
  std::array<char, 65536> buf;  // the largest datagram
  for (;;) {
    const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      if (err == EAGAIN || err == EWOULDBLOCK) return;
      throw std::runtime_error(name() + ": receive failed: " + detail::errno_text(err));
    }
    if (static_cast<std::size_t>(n) > buf.size()) {  // MSG_TRUNC: longer than any command
      count_bad();
      continue;
    }
    if (auto c = command_from_json(std::string_view(buf.data(), static_cast<std::size_t>(n))))
      out.push_back(std::move(*c));
    else
      count_bad();
  }
}

// ---- MQTT ----

struct MqttCommandReceiver::State {
  std::string name, topic;
  std::mutex m;
  std::condition_variable cv;
  std::deque<RobotCommand> queue;
  int subscribe_mid = -1;
  bool subscribed = false;
  std::unique_ptr<detail::MqttClient> client;  // made last, reset first: its hooks use the above
};

MqttCommandReceiver::MqttCommandReceiver(const std::string& host, int port, const std::string& topic,
                                         double connect_timeout_s)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.name = "mqtt://" + host + ":" + std::to_string(port) + "/" + topic;
  s.topic = topic;
  detail::MqttClient::Hooks hooks;
  hooks.connected = [&s](mosquitto* mosq) {  // on every (re)connection: a clean session has no subscriptions
    int mid = 0;
    const int rc = mosquitto_subscribe(mosq, &mid, (s.topic + "/+").c_str(), 0);
    std::lock_guard lock(s.m);
    if (rc == MOSQ_ERR_SUCCESS) s.subscribe_mid = mid;
  };
  hooks.subscribed = [&s](int mid) {
    std::lock_guard lock(s.m);
    if (mid == s.subscribe_mid) s.subscribed = true;
    s.cv.notify_all();
  };
  hooks.message = [this, &s](std::string_view topic_name, std::string_view payload) {
    auto c = command_from_json(payload);
    if (!c || topic_name != s.topic + "/" + c->robot) {
      count_bad();
      return;
    }
    std::lock_guard lock(s.m);
    s.queue.push_back(std::move(*c));
  };
  s.client = std::make_unique<detail::MqttClient>(host, port, std::move(hooks), /*reconnect_s=*/1.0);
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(connect_timeout_s));
  std::unique_lock lock(s.m);
  if (!s.cv.wait_until(lock, deadline, [&] { return s.subscribed; })) {
    lock.unlock();
    const std::string problem = s.client->problem();
    s.client.reset();
    throw std::runtime_error(s.name + ": not subscribed within " + core::format_number(connect_timeout_s) + " s" +
                             (problem.empty() ? "" : ": " + problem));
  }
}

MqttCommandReceiver::~MqttCommandReceiver() {
  if (state_) state_->client.reset();
}

bool MqttCommandReceiver::connected() const { return state_->client->state() == detail::MqttClient::State::Connected; }

std::string MqttCommandReceiver::name() const { return state_->name; }

void MqttCommandReceiver::receive(std::vector<RobotCommand>& out) {
  std::lock_guard lock(state_->m);
  for (RobotCommand& c : state_->queue) out.push_back(std::move(c));
  state_->queue.clear();
}

// ---- open_receiver ----

std::unique_ptr<CommandReceiver> open_receiver(const std::string& uri, const std::string& argument) {
  const SinkSpec spec = detail::parse_uri(uri, argument, /*listening=*/true);
  switch (spec.kind) {
    case SinkKind::Udp:
      return std::make_unique<UdpCommandReceiver>(spec.host, spec.port);
    case SinkKind::Mqtt:
      return std::make_unique<MqttCommandReceiver>(spec.host, spec.port, spec.topic);
    default:
      throw core::InputError::argument(argument, "'" + uri + "': only udp:// and mqtt:// commands can be received");
  }
}

}  // namespace smbc::io
