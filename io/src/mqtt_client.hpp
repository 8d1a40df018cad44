// Internal: one libmosquitto client with its own network thread, shared by the MQTT sink and
// receiver. The thread runs mosquitto_loop with a short timeout (rather than mosquitto_loop_start)
// so that the owner knows the connection's state, decides whether to reconnect, and stops it
// promptly:
//   1. The constructor starts a non-blocking connect (mosquitto_connect_async: only the name
//      lookup blocks) and the thread; state Connecting, or Failed when the connect fails at once.
//   2. The broker's CONNACK makes it Connected (hooks.connected runs, on the thread); a refusal,
//      or any error of mosquitto_loop (refused socket, connection lost), makes it Failed.
//   3. Failed stays so when reconnect_s is 0 (the sink: SinkSet closes and reopens it); otherwise
//      the thread calls mosquitto_reconnect_async every reconnect_s (the receiver).
//   4. The destructor stops the thread, then sends what is queued and DISCONNECT from the caller.
// The hooks run on the network thread with libmosquitto's callback lock held: they must not wait
// for the owner's thread.
#pragma once

#include <mosquitto.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

namespace smbc::io::detail {

// mosquitto_strerror, or strerror(err) for MOSQ_ERR_ERRNO.
std::string mqtt_error(int rc, int err);

class MqttClient {
 public:
  enum class State { Connecting, Connected, Failed };
  struct Hooks {
    std::function<void(mosquitto*)> connected;  // after each accepted CONNACK
    std::function<void(int mid)> published;     // a QoS 0 PUBLISH was written to the socket
    std::function<void(int mid)> subscribed;    // SUBACK
    std::function<void(std::string_view topic, std::string_view payload)> message;
  };
  static constexpr int kKeepalive = 5;  // s

  MqttClient(const std::string& host, int port, Hooks hooks, double reconnect_s);
  ~MqttClient();
  MqttClient(const MqttClient&) = delete;
  MqttClient& operator=(const MqttClient&) = delete;

  State state() const;
  std::string problem() const;  // why it is Failed ("" otherwise)
  // Waits until Connected (true) or Failed or the deadline (false).
  bool wait_connected(std::chrono::steady_clock::time_point deadline) const;
  mosquitto* handle() { return mosq_; }

 private:
  void run();
  void fail(std::string problem);  // m_ held

  static void on_connect(mosquitto*, void* self, int rc);
  static void on_publish(mosquitto*, void* self, int mid);
  static void on_subscribe(mosquitto*, void* self, int mid, int, const int*);
  static void on_message(mosquitto*, void* self, const mosquitto_message* message);

  Hooks hooks_;
  double reconnect_s_;
  mosquitto* mosq_ = nullptr;
  mutable std::mutex m_;
  mutable std::condition_variable cv_;
  State state_ = State::Connecting;
  std::string problem_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace smbc::io::detail
