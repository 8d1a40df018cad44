#include "smbc/io/sinks.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <mosquitto.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "mosquitto_broker.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/io/command_json.hpp"
#include "test_support.hpp"

namespace smbc::io {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

RobotCommand cmd(const std::string& robot, int tag, double t, double v_L, double v_R) {
  RobotCommand c;
  c.robot = robot;
  c.tag_id = tag;
  c.t = t;
  c.v_L = v_L;
  c.v_R = v_R;
  c.v = (v_L + v_R) / 2;
  c.omega = (v_R - v_L) / 0.1;  // axle 0.1 m
  c.wheel_L = v_L / 0.025;      // wheel radius 0.025 m
  c.wheel_R = v_R / 0.025;
  c.status = "tracked";
  return c;
}

std::vector<RobotCommand> tick(double t) { return {cmd("r1", 1, t, 0.1, 0.2), cmd("r2", 2, t, -0.05, 0.05)}; }

std::string error_of(const std::string& uri) {
  try {
    parse_sink(uri);
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.argument_name(), "--send");
    return e.what();
  }
  return "no error";
}

// ---- parse_sink ----

TEST(ParseSink, ReadsEachForm) {
  SinkSpec s = parse_sink("csv:out/commands.csv");
  EXPECT_EQ(s.kind, SinkKind::Csv);
  EXPECT_EQ(s.path, "out/commands.csv");
  EXPECT_EQ(s.uri, "csv:out/commands.csv");

  s = parse_sink("jsonl:-");
  EXPECT_EQ(s.kind, SinkKind::Jsonl);
  EXPECT_EQ(s.path, "-");

  s = parse_sink("udp://192.168.1.20:5005");
  EXPECT_EQ(s.kind, SinkKind::Udp);
  EXPECT_EQ(s.host, "192.168.1.20");
  EXPECT_EQ(s.port, 5005);
  EXPECT_EQ(parse_sink("udp://robots.local:9").host, "robots.local");

  s = parse_sink("serial:///dev/ttyUSB0");
  EXPECT_EQ(s.kind, SinkKind::Serial);
  EXPECT_EQ(s.path, "/dev/ttyUSB0");
  EXPECT_EQ(s.baud, 115200);
  EXPECT_EQ(parse_sink("serial:///dev/ttyACM1?baud=921600").baud, 921600);
  EXPECT_EQ(parse_sink("serial:///dev/ttyACM1?baud=9600").path, "/dev/ttyACM1");

  s = parse_sink("mqtt://broker:1884/smbc/cmd");
  EXPECT_EQ(s.kind, SinkKind::Mqtt);
  EXPECT_EQ(s.host, "broker");
  EXPECT_EQ(s.port, 1884);
  EXPECT_EQ(s.topic, "smbc/cmd");
  s = parse_sink("mqtt://10.0.0.2/lab/");
  EXPECT_EQ(s.port, 1883);
  EXPECT_EQ(s.topic, "lab");
}

TEST(ParseSink, NamesTheUriAndWhatIsWrong) {
  EXPECT_EQ(
      error_of("commands.csv"),
      "--send: 'commands.csv': expected csv:FILE, jsonl:FILE, jsonl:-, udp://HOST:PORT, serial://DEVICE?baud=N or "
      "mqtt://HOST[:PORT]/TOPIC");
  EXPECT_EQ(error_of("tcp://h:1"), "--send: 'tcp://h:1': unknown scheme 'tcp' (csv, jsonl, udp, serial or mqtt)");
  EXPECT_EQ(error_of("csv:"), "--send: 'csv:': no file name (csv:FILE)");
  EXPECT_EQ(error_of("jsonl:"), "--send: 'jsonl:': no file name (jsonl:FILE)");
  EXPECT_EQ(error_of("udp:127.0.0.1:5000"), "--send: 'udp:127.0.0.1:5000': expected udp://HOST:PORT");
  EXPECT_EQ(error_of("udp://127.0.0.1"), "--send: 'udp://127.0.0.1': no port (udp://HOST:PORT)");
  EXPECT_EQ(error_of("udp://:5000"), "--send: 'udp://:5000': no host (udp://HOST:PORT)");
  EXPECT_EQ(error_of("udp://h:0"), "--send: 'udp://h:0': the port must be a number from 1 to 65535, got '0'");
  EXPECT_EQ(error_of("udp://h:70000"),
            "--send: 'udp://h:70000': the port must be a number from 1 to 65535, got '70000'");
  EXPECT_EQ(error_of("udp://h:50x"), "--send: 'udp://h:50x': the port must be a number from 1 to 65535, got '50x'");
  EXPECT_EQ(error_of("udp://h:"), "--send: 'udp://h:': the port must be a number from 1 to 65535, got ''");
  EXPECT_EQ(error_of("udp://h:5000/x"), "--send: 'udp://h:5000/x': unexpected '/x' after the port");
  EXPECT_EQ(error_of("udp://h:5000?x=1"), "--send: 'udp://h:5000?x=1': unexpected '?x=1'");
  EXPECT_EQ(error_of("udp://[::1]:5000"),
            "--send: 'udp://[::1]:5000': IPv6 addresses are not supported; give an IPv4 address or a name");
  EXPECT_EQ(error_of("serial://dev/ttyUSB0"),
            "--send: 'serial://dev/ttyUSB0': the device must be an absolute path (serial:///dev/ttyUSB0)");
  EXPECT_EQ(error_of("serial:///dev/ttyUSB0?baud=1234"),
            "--send: 'serial:///dev/ttyUSB0?baud=1234': baud must be one of 9600, 19200, 38400, 57600, 115200, 230400, "
            "460800, 921600, got '1234'");
  EXPECT_EQ(error_of("serial:///dev/ttyUSB0?parity=n"),
            "--send: 'serial:///dev/ttyUSB0?parity=n': unknown option 'parity' (only baud=N)");
  EXPECT_EQ(error_of("mqtt://broker"), "--send: 'mqtt://broker': no topic (mqtt://HOST[:PORT]/TOPIC)");
  EXPECT_EQ(error_of("mqtt://broker:1883/"), "--send: 'mqtt://broker:1883/': no topic (mqtt://HOST[:PORT]/TOPIC)");
  EXPECT_EQ(error_of("mqtt://broker/a/+"), "--send: 'mqtt://broker/a/+': the topic must not hold the wildcards + or #");
}

// ---- csv, jsonl ----

TEST(FileSinks, CsvHasAHeaderAndOneRowPerRobotPerTick) {
  test::TempDir dir;
  const std::string file = (dir.path() / "commands.csv").string();
  auto sink = open_sink(parse_sink("csv:" + file));
  sink->send(tick(0.5));
  // Written through at once (nothing lost on a kill): readable before the sink is closed.
  EXPECT_EQ(test::read_text(file),
            "t,robot,tag_id,status,v,omega,v_R,v_L,wheel_R,wheel_L\n"
            "0.5,r1,1,tracked,0.15000000000000002,1,0.2,0.1,8,4\n"
            "0.5,r2,2,tracked,0,1,0.05,-0.05,2,-2\n");
  RobotCommand odd = cmd("a,b", 3, 1, 0, 0);
  odd.status = "say \"hi\"";
  sink->send({odd});
  EXPECT_NE(test::read_text(file).find("1,\"a,b\",3,\"say \"\"hi\"\"\",0,0,0,0,0,0\n"), std::string::npos);
}

TEST(FileSinks, JsonLinesAreTheWireJson) {
  test::TempDir dir;
  const std::string file = (dir.path() / "commands.jsonl").string();
  auto sink = open_sink(parse_sink("jsonl:" + file));
  sink->send(tick(0.5));
  sink->send(tick(0.6));
  const auto a = tick(0.5), b = tick(0.6);
  EXPECT_EQ(test::read_text(file),
            to_json(a[0]) + "\n" + to_json(a[1]) + "\n" + to_json(b[0]) + "\n" + to_json(b[1]) + "\n");
}

TEST(FileSinks, OpeningTruncatesAndReopeningAppendsWithoutASecondHeader) {
  test::TempDir dir;
  const std::string file = dir.write("commands.csv", "old contents\n").string();
  const SinkSpec spec = parse_sink("csv:" + file);
  open_sink(spec)->send({cmd("r1", 1, 1, 0, 0)});
  open_sink(spec, {}, /*reopening=*/true)->send({cmd("r1", 1, 2, 0, 0)});
  EXPECT_EQ(test::read_text(file),
            "t,robot,tag_id,status,v,omega,v_R,v_L,wheel_R,wheel_L\n1,r1,1,tracked,0,0,0,0,0,0\n"
            "2,r1,1,tracked,0,0,0,0,0,0\n");
}

TEST(FileSinks, AnUnwritablePathIsAnInputErrorNamingTheUri) {
  try {
    open_sink(parse_sink("csv:/nonexistent_smbc_dir/commands.csv"));
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--send: 'csv:/nonexistent_smbc_dir/commands.csv': cannot open '/nonexistent_smbc_dir/commands.csv' for "
              "writing: No such file or directory");
  }
}

TEST(FileSinks, AWriteErrorThrowsARuntimeError) {
  auto sink = open_sink(parse_sink("jsonl:/dev/full"));
  try {
    sink->send(tick(0));
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "jsonl:/dev/full: cannot write: No space left on device");
  }
}

// ---- udp ----

// A plain UDP socket on 127.0.0.1, standing in for a robot.
class UdpPeer {
 public:
  explicit UdpPeer(int port = 0) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = htons(static_cast<uint16_t>(port));
    socklen_t len = sizeof addr;
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0)
      throw std::runtime_error("cannot bind UDP port " + std::to_string(port));
    port_ = ntohs(addr.sin_port);
  }
  ~UdpPeer() { ::close(fd_); }
  int port() const { return port_; }

  // The next datagram, or "" after the deadline.
  std::string receive(std::chrono::milliseconds wait = 500ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(wait.count())) != 1) return "";
    char buf[65536];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
  }

 private:
  int fd_ = -1;
  int port_ = 0;
};

TEST(UdpSink, SendsOneDatagramOfJsonPerRobot) {
  UdpPeer peer;
  auto sink = open_sink(parse_sink("udp://127.0.0.1:" + std::to_string(peer.port())));
  const auto commands = tick(1.25);
  sink->send(commands);
  EXPECT_EQ(peer.receive(), to_json(commands[0]));
  EXPECT_EQ(peer.receive(), to_json(commands[1]));
  EXPECT_EQ(peer.receive(20ms), "");
}

TEST(UdpSink, ARefusedDatagramFailsTheNextSend) {
  const int closed = test::free_port(SOCK_DGRAM);
  auto sink = open_sink(parse_sink("udp://127.0.0.1:" + std::to_string(closed)));
  std::string error;
  for (int i = 0; i < 20 && error.empty(); ++i) {  // the ICMP reply comes back at once on loopback
    try {
      sink->send({cmd("r1", 1, i, 0, 0)});
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_EQ(error, "udp://127.0.0.1:" + std::to_string(closed) + ": send failed: Connection refused");
}

TEST(UdpSink, AnUnresolvableNameFailsAtOpenAsARuntimeError) {
  try {
    open_sink(parse_sink("udp://no-such-host.invalid:5000"));
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    ADD_FAILURE() << "not bad input: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("udp://no-such-host.invalid:5000: cannot resolve 'no-such-host.invalid': ", 0), 0u)
        << e.what();
  }
}

// ---- SinkSet ----

struct Reports {
  std::vector<std::string> lines;
  SinkSet::Report callback() {
    return [this](const std::string& line) { lines.push_back(line); };
  }
};

TEST(SinkSet, AFailingUdpSinkIsReportedOnceAndTheCsvKeepsEveryTick) {
  test::TempDir dir;
  const std::string file = (dir.path() / "commands.csv").string();
  const int port = test::free_port(SOCK_DGRAM);
  const std::string udp = "udp://127.0.0.1:" + std::to_string(port);
  Reports reports;
  SinkSet set(reports.callback(), /*retry_s=*/0.01);
  set.add(parse_sink(udp));
  set.add(parse_sink("csv:" + file));
  ASSERT_EQ(set.size(), 2u);

  // 40 ticks over about 80 ms: several retries, each refused again, within the same outage.
  int ticks = 0;
  for (; ticks < 40; ++ticks) {
    EXPECT_NO_THROW(set.send(tick(ticks)));
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_EQ(reports.lines.size(), 1u);
  EXPECT_EQ(reports.lines[0], udp + ": send failed: Connection refused; retrying every 0.01 s");
  EXPECT_EQ(set.failing(), std::vector<std::string>{udp});
  const std::string csv = test::read_text(file);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 40);  // the header, then every robot of every tick
}

TEST(SinkSet, AUdpSinkThatWorksAgainIsReported) {
  const int port = test::free_port(SOCK_DGRAM);
  const std::string udp = "udp://127.0.0.1:" + std::to_string(port);
  Reports reports;
  SinkSet set(reports.callback(), 0.01);
  set.add(parse_sink(udp));
  const auto deadline = Clock::now() + 1s;
  for (int i = 0; reports.lines.empty() && Clock::now() < deadline; ++i) {
    set.send(tick(i));
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(reports.lines.size(), 1u);

  UdpPeer robot(port);  // the robot comes up
  for (int i = 0; reports.lines.size() < 2 && Clock::now() < deadline; ++i) {
    set.send(tick(i));
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_EQ(reports.lines.size(), 2u);
  EXPECT_EQ(reports.lines[1], udp + ": works again");
  EXPECT_TRUE(set.failing().empty());
  EXPECT_NE(robot.receive(), "");
}

TEST(SinkSet, ASinkThatCannotOpenAtStartStartsFailedAndIsNotBadInput) {
  Reports reports;
  SinkSet set(reports.callback());
  EXPECT_NO_THROW(set.add(parse_sink("serial:///dev/smbc_no_such_device?baud=9600"), {{"r1", {"{v_L}\n"}}}));
  ASSERT_EQ(reports.lines.size(), 1u);
  EXPECT_EQ(
      reports.lines[0],
      "serial:///dev/smbc_no_such_device?baud=9600: cannot open /dev/smbc_no_such_device: No such file or directory; "
      "retrying every 1 s");
  EXPECT_NO_THROW(set.send(tick(0)));
  EXPECT_NO_THROW(set.flush());
  EXPECT_EQ(reports.lines.size(), 1u);  // retried after 1 s only
}

TEST(SinkSet, BadInputThrowsFromAdd) {
  SinkSet set(nullptr);
  EXPECT_THROW(set.add(parse_sink("csv:/nonexistent_smbc_dir/x.csv")), core::InputError);
  EXPECT_EQ(set.size(), 0u);
  EXPECT_THROW(SinkSet(nullptr, -1.0), core::InputError);
}

TEST(SinkSet, AWriteErrorIsReportedOnce) {
  Reports reports;
  SinkSet set(reports.callback(), 0.0);  // reopened at every tick, failing each time
  set.add(parse_sink("jsonl:/dev/full"));
  for (int i = 0; i < 5; ++i) EXPECT_NO_THROW(set.send(tick(i)));
  EXPECT_EQ(reports.lines,
            std::vector<std::string>{"jsonl:/dev/full: cannot write: No space left on device; retrying every 0 s"});
}

// ---- serial ----

class SerialSinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::openpty(&master_, &slave_, nullptr, nullptr, nullptr), 0);
    path_ = ::ttyname(slave_);
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  void TearDown() override {
    if (master_ >= 0) ::close(master_);
    ::close(slave_);
  }

  // Reads the master side until `n` bytes came or `wait` passed.
  std::string read_master(std::size_t n, std::chrono::milliseconds wait = 500ms) {
    std::string got;
    const auto deadline = Clock::now() + wait;
    while (got.size() < n && Clock::now() < deadline) {
      pollfd p{master_, POLLIN, 0};
      ::poll(&p, 1, 10);
      char buf[256];
      const ssize_t r = ::read(master_, buf, sizeof buf);
      if (r > 0) got.append(buf, static_cast<std::size_t>(r));
    }
    return got;
  }

  int master_ = -1, slave_ = -1;
  std::string path_;
};

TEST_F(SerialSinkTest, WritesEachRobotsOwnLineInRaw8N1AtTheBaud) {
  const std::map<std::string, LineTemplate> templates{{"r1", {"L{v_L:.2f} R{v_R:.2f}\\n"}},
                                                      {"r3", {"{v_L:d},{v_R:d}\n", LineTemplate::Units::Scaled}}};
  auto sink = open_sink(parse_sink("serial://" + path_ + "?baud=57600"), templates);
  sink->send(tick(0));  // r2 has no template: skipped
  sink->send({cmd("r3", 3, 0, 0.25, -0.5)});
  // Raw output: "\n" is not turned into "\r\n".
  const std::string expected = "L0.10 R0.20\n250,-500\n";
  EXPECT_EQ(read_master(expected.size()), expected);
  EXPECT_EQ(read_master(1, 20ms), "");  // and nothing else

  termios tio{};
  ASSERT_EQ(::tcgetattr(slave_, &tio), 0);
  EXPECT_EQ(::cfgetospeed(&tio), static_cast<speed_t>(B57600));
  EXPECT_EQ(::cfgetispeed(&tio), static_cast<speed_t>(B57600));
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG | IEXTEN), 0u);
  EXPECT_EQ(tio.c_oflag & OPOST, 0u);
  EXPECT_EQ(tio.c_iflag & (IXON | ICRNL | INLCR), 0u);
}

TEST_F(SerialSinkTest, AClosedDeviceFailsTheSendAndTheSetReportsItOnce) {
  const std::map<std::string, LineTemplate> templates{{"r1", {"{v_L}\n"}}};
  const std::string uri = "serial://" + path_;
  auto sink = open_sink(parse_sink(uri), templates);
  Reports reports;
  SinkSet set(reports.callback(), 0.01);
  set.add(parse_sink(uri), templates);
  sink->send(tick(0));
  set.send(tick(0));
  EXPECT_EQ(read_master(8), "0.1\n0.1\n");

  ::close(master_);  // the adapter is unplugged
  master_ = -1;
  try {
    sink->send(tick(1));
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), uri + ": write failed: Input/output error");
  }
  for (int i = 0; i < 20; ++i) {
    EXPECT_NO_THROW(set.send(tick(i)));
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(reports.lines.size(), 1u);
  EXPECT_EQ(reports.lines[0], uri + ": write failed: Input/output error; retrying every 0.01 s");
}

TEST_F(SerialSinkTest, BadInputIsAnInputError) {
  const std::string uri = "serial://" + path_;
  try {
    open_sink(parse_sink(uri));
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--send: '" + uri + "': no robot has a line template, so nothing would be sent");
  }
  try {
    open_sink(parse_sink(uri), {{"r1", {"{speed}\n"}}});
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--send: '" + uri + "': robot 'r1': template: '{speed}\\n': argument not found");
  }
  test::TempDir dir;
  const std::string file = dir.write("not_a_tty", "").string();
  try {
    open_sink(parse_sink("serial://" + file), {{"r1", {"{v_L}\n"}}});
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--send: 'serial://" + file + "': " + file + " is not a terminal (a serial device)");
  }
}

// ---- mqtt ----

// A libmosquitto subscriber to TOPIC/#, recording every message.
class Recorder {
 public:
  Recorder(int port, const std::string& topic) {
    mosquitto_lib_init();
    mosq_ = mosquitto_new(nullptr, true, this);
    mosquitto_message_callback_set(mosq_, [](mosquitto*, void* self, const mosquitto_message* m) {
      auto* r = static_cast<Recorder*>(self);
      std::lock_guard lock(r->m_);
      r->messages_.emplace_back(
          m->topic, std::string(static_cast<const char*>(m->payload), static_cast<std::size_t>(m->payloadlen)));
      r->cv_.notify_all();
    });
    mosquitto_subscribe_callback_set(mosq_, [](mosquitto*, void* self, int, int, const int*) {
      auto* r = static_cast<Recorder*>(self);
      std::lock_guard lock(r->m_);
      r->subscribed_ = true;
      r->cv_.notify_all();
    });
    if (mosquitto_connect(mosq_, "127.0.0.1", port, 5) != MOSQ_ERR_SUCCESS)
      throw std::runtime_error("recorder: no broker");
    mosquitto_subscribe(mosq_, nullptr, (topic + "/#").c_str(), 0);
    mosquitto_loop_start(mosq_);
    std::unique_lock lock(m_);
    if (!cv_.wait_for(lock, 2s, [&] { return subscribed_; })) throw std::runtime_error("recorder: not subscribed");
  }
  ~Recorder() {
    mosquitto_disconnect(mosq_);
    mosquitto_loop_stop(mosq_, false);
    mosquitto_destroy(mosq_);
  }

  // The messages so far (topic, payload), after waiting up to 1 s for at least n.
  std::vector<std::pair<std::string, std::string>> wait_for(std::size_t n) {
    std::unique_lock lock(m_);
    cv_.wait_for(lock, 1s, [&] { return messages_.size() >= n; });
    return messages_;
  }

 private:
  mosquitto* mosq_ = nullptr;
  std::mutex m_;
  std::condition_variable cv_;
  bool subscribed_ = false;
  std::vector<std::pair<std::string, std::string>> messages_;
};

class MqttSinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::mosquitto_available()) GTEST_SKIP() << test::kNoMosquitto;
    broker_ = std::make_unique<test::MosquittoBroker>();
    uri_ = "mqtt://127.0.0.1:" + std::to_string(broker_->port()) + "/smbc/cmd";
  }
  void TearDown() override { broker_.reset(); }

  std::unique_ptr<test::MosquittoBroker> broker_;
  std::string uri_;
};

TEST_F(MqttSinkTest, PublishesTheJsonOnOneTopicPerRobot) {
  Recorder recorder(broker_->port(), "smbc/cmd");
  auto sink = open_sink(parse_sink(uri_));
  const auto commands = tick(3.5);
  sink->send(commands);
  sink->flush();  // waits for the connection if need be, then for the messages to be out
  EXPECT_TRUE(sink->ready());
  const auto got = recorder.wait_for(2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], std::make_pair(std::string("smbc/cmd/r1"), to_json(commands[0])));
  EXPECT_EQ(got[1], std::make_pair(std::string("smbc/cmd/r2"), to_json(commands[1])));
}

TEST_F(MqttSinkTest, TheLastZeroCommandReachesTheBrokerAfterFlush) {
  Recorder recorder(broker_->port(), "smbc/cmd");
  {
    auto sink = open_sink(parse_sink(uri_));
    ASSERT_NE(sink, nullptr);
    sink->send(tick(0));
    sink->flush();
    for (int i = 1; i <= 20; ++i) sink->send(tick(i * 0.02));
    RobotCommand zero = cmd("r1", 1, 0.5, 0, 0);
    zero.status = "stopped";
    sink->send({zero});
    sink->flush();
  }  // closed right after: a shutdown
  const auto got = recorder.wait_for(2 + 40 + 1);
  ASSERT_EQ(got.size(), 43u);
  RobotCommand zero = cmd("r1", 1, 0.5, 0, 0);
  zero.status = "stopped";
  EXPECT_EQ(got.back().first, "smbc/cmd/r1");
  EXPECT_EQ(got.back().second, to_json(zero));
}

TEST_F(MqttSinkTest, NoBrokerAtStartIsReportedOnceNotThrown) {
  const std::string uri = "mqtt://127.0.0.1:" + std::to_string(test::free_port()) + "/smbc/cmd";
  Reports reports;
  SinkSet set(reports.callback(), 0.01);
  EXPECT_NO_THROW(set.add(parse_sink(uri)));
  const auto deadline = Clock::now() + 1s;
  for (int i = 0; Clock::now() < deadline && (reports.lines.empty() || i < 30); ++i) {
    EXPECT_NO_THROW(set.send(tick(i)));
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_EQ(reports.lines.size(), 1u);
  EXPECT_EQ(reports.lines[0], uri + ": cannot connect: Connection refused; retrying every 0.01 s");
  EXPECT_NO_THROW(set.flush());
}

TEST_F(MqttSinkTest, ALostBrokerIsReportedAndSoIsItsReturn) {
  Reports reports;
  SinkSet set(reports.callback(), 0.01);
  set.add(parse_sink(uri_));
  set.send(tick(0));
  set.flush();
  ASSERT_TRUE(reports.lines.empty()) << reports.lines[0];

  broker_->stop();
  const auto deadline = Clock::now() + 2s;
  for (int i = 0; reports.lines.empty() && Clock::now() < deadline; ++i) {
    EXPECT_NO_THROW(set.send(tick(i)));
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_EQ(reports.lines.size(), 1u);
  EXPECT_EQ(reports.lines[0].rfind(uri_ + ": connection lost: ", 0), 0u) << reports.lines[0];

  broker_->start();
  for (int i = 0; reports.lines.size() < 2 && Clock::now() < deadline; ++i) {
    EXPECT_NO_THROW(set.send(tick(i)));
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_EQ(reports.lines.size(), 2u);
  EXPECT_EQ(reports.lines[1], uri_ + ": works again");
}

}  // namespace
}  // namespace smbc::io
