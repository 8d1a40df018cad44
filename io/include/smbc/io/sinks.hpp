// Command sinks: where each tick's wheel commands go (a `--send URI` each), and the set that keeps
// sending to the sinks that work while it retries those that fail.
//   csv:FILE                  header row t,robot,tag_id,status,v,omega,v_R,v_L,wheel_R,wheel_L, then
//                             one row per robot per tick (csv:- is stdout)
//   jsonl:FILE, jsonl:-       one JSON object per robot per tick (command_json.hpp), to a file or stdout
//   udp://HOST:PORT           one datagram per robot per tick, the same JSON; HOST an IPv4 address
//                             or a name (getaddrinfo, IPv4)
//   serial://DEVICE?baud=N    termios, raw 8N1, N one of 9600 ... 921600 (default 115200); each robot
//                             gets one line made from its own line template (line_template.hpp);
//                             robots without a template get nothing
//   mqtt://HOST[:PORT]/TOPIC  libmosquitto, QoS 0, not retained (a stale command must not be replayed
//                             to a robot that connects later), the JSON on TOPIC/ROBOT; port 1883
// Files are flushed every tick, so a killed run loses nothing already sent.
//
// SinkSet, the failure policy:
//   1. A sink that throws from send() or flush() (a write error, ECONNREFUSED on UDP, EIO or ENXIO
//      from an unplugged serial device, a lost broker) is reported once, closed, and reopened at
//      most every retry_s (steady clock) until a reopened one works; that is reported too. The
//      commands of the ticks in between are lost for that sink only.
//   2. A sink that cannot be opened at start (the device is missing, the broker does not answer) is
//      not bad input: it starts failed (reported) and is retried as in 1. A bad URI or an
//      unwritable file is core::InputError, from add().
//   3. "Works again" means ready(): a UDP sink only knows that a datagram was refused when it sends
//      the next one, so it is ready after two ticks without an error; an MQTT sink once the broker
//      accepted the connection. Until then an MQTT sink keeps only the newest command per robot and
//      sends it on connecting; one the broker has not accepted within 2 s has failed.
// SinkSet::send and flush never throw; the library never prints (the report callback does). A
// SinkSet is used from one thread; its reopening runs on it, so a slow name lookup (udp, mqtt)
// delays that tick. A serial line goes out whole within 100 ms or the sink has failed (half a line
// would be garbage to the firmware).
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "smbc/core/names.hpp"
#include "smbc/io/command.hpp"
#include "smbc/io/line_template.hpp"

namespace smbc::io {

enum class SinkKind { Csv, Jsonl, Udp, Serial, Mqtt };
inline constexpr core::Names<SinkKind, 5> kSinkKindNames({{{SinkKind::Csv, "csv"},
                                                           {SinkKind::Jsonl, "jsonl"},
                                                           {SinkKind::Udp, "udp"},
                                                           {SinkKind::Serial, "serial"},
                                                           {SinkKind::Mqtt, "mqtt"}}});

struct SinkSpec {
  SinkKind kind = SinkKind::Jsonl;
  std::string uri;    // as given: names the sink in errors and reports
  std::string path;   // csv, jsonl: the file, "-" for stdout; serial: the device (absolute)
  std::string host;   // udp, mqtt
  int port = 0;       // udp, mqtt (1883 when the URI gives none)
  std::string topic;  // mqtt: the base topic; robot R's commands go to TOPIC/R
  int baud = 115200;  // serial, bit/s
};

// The serial baud rates accepted, bit/s.
inline constexpr int kSerialBauds[] = {9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600};

// One --send URI. Throws core::InputError::argument("--send", "'URI': PROBLEM").
SinkSpec parse_sink(const std::string& uri);

class CommandSink {
 public:
  explicit CommandSink(std::string name) : name_(std::move(name)) {}
  virtual ~CommandSink() = default;
  CommandSink(const CommandSink&) = delete;
  CommandSink& operator=(const CommandSink&) = delete;

  // One tick's commands, one per robot. Throws std::runtime_error ("URI: PROBLEM") when the link
  // fails; the sink is then to be closed (destroyed) and reopened.
  virtual void send(const std::vector<RobotCommand>& commands) = 0;
  // Waits, at most about 1 s, until what send() handed over is out of the process (MQTT);
  // throws std::runtime_error when it cannot be. The others are written by send() already.
  virtual void flush() {}
  // Whether the link is known to work (SinkSet's step 3); a fresh sink that is not ready still
  // takes commands.
  virtual bool ready() const { return true; }
  virtual std::string name() const { return name_; }

 private:
  std::string name_;
};

// Opens the sink of `spec`. templates_by_robot: the serial lines (robot name -> template, each
// validated here). Throws core::InputError for bad input: an unwritable file, a serial sink
// without any template, a device that is not a terminal; std::runtime_error when the link cannot
// be made now (a missing device, a name that does not resolve, a refused broker). reopening: after
// a failure, files are appended to rather than truncated (CSV's header only into an empty file),
// and every failure is a std::runtime_error.
std::unique_ptr<CommandSink> open_sink(const SinkSpec& spec,
                                       const std::map<std::string, LineTemplate>& templates_by_robot = {},
                                       bool reopening = false);

class SinkSet {
 public:
  using Report = std::function<void(const std::string&)>;

  // report: gets "URI: PROBLEM; retrying every N s" once per outage and "URI: works again" after it.
  // retry_s: s between reopening attempts of a failed sink, >= 0.
  explicit SinkSet(Report report, double retry_s = 1.0);
  ~SinkSet();
  SinkSet(const SinkSet&) = delete;
  SinkSet& operator=(const SinkSet&) = delete;

  // Opens and adds a sink (steps 1, 2); throws core::InputError only.
  void add(const SinkSpec& spec, const std::map<std::string, LineTemplate>& templates_by_robot = {});
  // Sends to every working sink and retries the failed ones that are due. Never throws.
  void send(const std::vector<RobotCommand>& commands);
  // Flushes every working sink (at shutdown, after the zero commands). Never throws.
  void flush();

  std::size_t size() const { return entries_.size(); }
  // The URIs of the sinks in an outage now.
  std::vector<std::string> failing() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Entry {
    SinkSpec spec;
    std::map<std::string, LineTemplate> templates;
    std::unique_ptr<CommandSink> sink;  // null while closed
    bool failed = false;                // in an outage, reported
    Clock::time_point last_attempt;     // of the last opening, valid while failed
  };
  void fail(Entry& e, const std::string& problem);
  void recovered(Entry& e);
  // Runs f (a send or a flush of e's open sink): a throw is e's failure; success after an outage,
  // once the sink is ready, its recovery.
  template <class F>
  void attempt(Entry& e, F&& f);

  Report report_;
  double retry_s_;
  std::vector<Entry> entries_;
};

}  // namespace smbc::io
