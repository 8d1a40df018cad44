#include "mqtt_client.hpp"

#include <cerrno>
#include <stdexcept>

#include "posix.hpp"

namespace smbc::io::detail {

namespace {

void init_library_once() {
  static std::once_flag once;
  std::call_once(once, [] { mosquitto_lib_init(); });  // never cleaned up: clients may live until exit
}

constexpr int kLoopTimeoutMs = 10;  // how long stopping waits for the network thread, at most

}  // namespace

std::string mqtt_error(int rc, int err) {
  if (rc == MOSQ_ERR_ERRNO) return errno_text(err);
  return mosquitto_strerror(rc);
}

MqttClient::MqttClient(const std::string& host, int port, Hooks hooks, double reconnect_s)
    : hooks_(std::move(hooks)), reconnect_s_(reconnect_s) {
  init_library_once();
  mosq_ = mosquitto_new(nullptr, /*clean_session=*/true, this);
  if (mosq_ == nullptr) throw std::runtime_error("cannot make an MQTT client: " + errno_text(errno));
  // Our own thread drives the loop: publish() from the owner's thread then only queues, and
  // libmosquitto locks its state.
  mosquitto_threaded_set(mosq_, true);
  mosquitto_connect_callback_set(mosq_, &MqttClient::on_connect);
  mosquitto_publish_callback_set(mosq_, &MqttClient::on_publish);
  mosquitto_subscribe_callback_set(mosq_, &MqttClient::on_subscribe);
  mosquitto_message_callback_set(mosq_, &MqttClient::on_message);
  const int rc = mosquitto_connect_async(mosq_, host.c_str(), port, kKeepalive);
  if (rc != MOSQ_ERR_SUCCESS) {
    const int err = errno;
    std::lock_guard lock(m_);
    fail("cannot connect: " + mqtt_error(rc, err));
  }
  thread_ = std::thread([this] { run(); });
}

MqttClient::~MqttClient() {
  {
    std::lock_guard lock(m_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
  // From here on the caller's thread writes: what is still queued goes out with DISCONNECT.
  mosquitto_threaded_set(mosq_, false);
  if (state_ == State::Connected) mosquitto_disconnect(mosq_);
  mosquitto_destroy(mosq_);
}

MqttClient::State MqttClient::state() const {
  std::lock_guard lock(m_);
  return state_;
}

std::string MqttClient::problem() const {
  std::lock_guard lock(m_);
  return problem_;
}

bool MqttClient::wait_connected(std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(m_);
  cv_.wait_until(lock, deadline, [&] { return state_ != State::Connecting; });
  return state_ == State::Connected;
}

void MqttClient::fail(std::string problem) {
  if (state_ == State::Failed) return;
  state_ = State::Failed;
  problem_ = std::move(problem);
  cv_.notify_all();
}

void MqttClient::run() {
  std::unique_lock lock(m_);
  while (!stop_) {
    if (state_ != State::Failed) {
      lock.unlock();
      const int rc = mosquitto_loop(mosq_, kLoopTimeoutMs, 1);
      const int err = errno;
      lock.lock();
      if (rc != MOSQ_ERR_SUCCESS && !stop_)
        fail(state_ == State::Connected ? "connection lost: " + mqtt_error(rc, err)
                                        : "cannot connect: " + mqtt_error(rc, err));
    } else if (reconnect_s_ > 0.0) {
      cv_.wait_for(lock, std::chrono::duration<double>(reconnect_s_), [&] { return stop_; });
      if (stop_) break;
      lock.unlock();
      const int rc = mosquitto_reconnect_async(mosq_);
      const int err = errno;
      lock.lock();
      if (rc == MOSQ_ERR_SUCCESS) {
        state_ = State::Connecting;
        problem_.clear();
      } else {
        problem_ = "cannot connect: " + mqtt_error(rc, err);
      }
    } else {
      cv_.wait(lock, [&] { return stop_; });
    }
  }
}

void MqttClient::on_connect(mosquitto*, void* self, int rc) {
  auto* client = static_cast<MqttClient*>(self);
  {
    std::lock_guard lock(client->m_);
    if (rc != 0) {
      client->fail(std::string("the broker refused the connection: ") + mosquitto_connack_string(rc));
      return;
    }
    client->state_ = State::Connected;
    client->problem_.clear();
    client->cv_.notify_all();
  }
  if (client->hooks_.connected) client->hooks_.connected(client->mosq_);
}

void MqttClient::on_publish(mosquitto*, void* self, int mid) {
  auto* client = static_cast<MqttClient*>(self);
  if (client->hooks_.published) client->hooks_.published(mid);
}

void MqttClient::on_subscribe(mosquitto*, void* self, int mid, int, const int*) {
  auto* client = static_cast<MqttClient*>(self);
  if (client->hooks_.subscribed) client->hooks_.subscribed(mid);
}

void MqttClient::on_message(mosquitto*, void* self, const mosquitto_message* message) {
  auto* client = static_cast<MqttClient*>(self);
  if (!client->hooks_.message || message == nullptr || message->topic == nullptr) return;
  const auto* payload = static_cast<const char*>(message->payload);
  client->hooks_.message(message->topic,
                         std::string_view(payload == nullptr ? "" : payload,
                                          payload == nullptr ? 0 : static_cast<std::size_t>(message->payloadlen)));
}

}  // namespace smbc::io::detail
