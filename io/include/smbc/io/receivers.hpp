// Command receivers: the robots' end of the UDP and MQTT links, for the simulator's stand-in table
// (and for tests): they read the sinks' JSON back into RobotCommands (command_json.hpp).
//   - Nothing blocks: the network is read when poll() or latest() is called (UDP), or by
//     libmosquitto's thread into a queue (MQTT).
//   - A message that is not a command (bad JSON, a missing key, an MQTT topic that is not
//     TOPIC/ROBOT of its robot) is counted and dropped, never thrown.
//   - latest() keeps the last command to arrive per robot, which is the one a robot applies;
//     arrival order rather than t, so that a sender that restarts (t from 0) is still obeyed.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "smbc/io/command.hpp"

namespace smbc::io {

class CommandReceiver {
 public:
  virtual ~CommandReceiver() = default;
  CommandReceiver(const CommandReceiver&) = delete;
  CommandReceiver& operator=(const CommandReceiver&) = delete;

  // The commands that arrived since the last call, in arrival order. Never blocks.
  std::vector<RobotCommand> poll();
  // Takes in what has arrived, then the last command of `robot` received so far; false (out
  // unchanged) when none has come yet.
  bool latest(const std::string& robot, RobotCommand& out);
  // Messages dropped because they were not commands.
  std::size_t bad_messages() const { return bad_.load(); }
  virtual std::string name() const = 0;

 protected:
  CommandReceiver() = default;
  // Appends what has arrived (subclasses' part of poll()).
  virtual void receive(std::vector<RobotCommand>& out) = 0;
  void count_bad() { ++bad_; }

 private:
  std::atomic<std::size_t> bad_{0};
  std::map<std::string, RobotCommand> latest_;
};

// Datagrams to a bound IPv4 address. Throws std::runtime_error when the address cannot be
// resolved or bound (in use).
class UdpCommandReceiver final : public CommandReceiver {
 public:
  // port 0: any free port (read it back with port()).
  UdpCommandReceiver(const std::string& host, int port);
  ~UdpCommandReceiver() override;
  int port() const { return port_; }
  std::string name() const override;

 protected:
  void receive(std::vector<RobotCommand>& out) override;

 private:
  std::string host_;
  int fd_ = -1;
  int port_ = 0;
};

// Subscribed to TOPIC/+ on a broker (QoS 0). The constructor waits (at most connect_timeout_s)
// until the subscription is in place, so that nothing sent after it is missed; it throws
// std::runtime_error when the broker cannot be reached by then. A lost connection is remade
// (every second) and resubscribed by the client's thread; connected() tells.
class MqttCommandReceiver final : public CommandReceiver {
 public:
  MqttCommandReceiver(const std::string& host, int port, const std::string& topic, double connect_timeout_s = 2.0);
  ~MqttCommandReceiver() override;
  bool connected() const;
  std::string name() const override;

 protected:
  void receive(std::vector<RobotCommand>& out) override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// udp://HOST:PORT (PORT may be 0) or mqtt://HOST[:PORT]/TOPIC, the URIs of parse_sink. Throws
// core::InputError::argument(argument, "'URI': PROBLEM") for a bad or unreceivable URI,
// std::runtime_error as the constructors.
std::unique_ptr<CommandReceiver> open_receiver(const std::string& uri, const std::string& argument = "--send");

}  // namespace smbc::io
