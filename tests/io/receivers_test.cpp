#include "smbc/io/receivers.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <mosquitto.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "mosquitto_broker.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/io/command_json.hpp"
#include "smbc/io/sinks.hpp"

namespace smbc::io {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

RobotCommand command(const std::string& robot, double t, double v_L, double v_R) {
  RobotCommand c;
  c.robot = robot;
  c.tag_id = robot == "r1" ? 1 : 2;
  c.t = t;
  c.v_L = v_L;
  c.v_R = v_R;
  c.v = (v_L + v_R) / 2;
  c.omega = (v_R - v_L) / 0.1;
  c.wheel_L = v_L / 0.025;
  c.wheel_R = v_R / 0.025;
  c.status = "tracked";
  return c;
}

void expect_same(const RobotCommand& a, const RobotCommand& b) {
  EXPECT_EQ(to_json(a), to_json(b));  // every field, exactly
}

// Polls until n commands arrived or 1 s passed.
std::vector<RobotCommand> poll_for(CommandReceiver& receiver, std::size_t n) {
  std::vector<RobotCommand> got;
  const auto deadline = Clock::now() + 1s;
  while (got.size() < n && Clock::now() < deadline) {
    for (auto& c : receiver.poll()) got.push_back(std::move(c));
    if (got.size() < n) std::this_thread::sleep_for(1ms);
  }
  return got;
}

void send_datagram(int port, const std::string& text) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  ::sendto(fd, text.data(), text.size(), 0, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  ::close(fd);
}

// ---- UDP ----

TEST(UdpCommandReceiver, GetsBackWhatTheUdpSinkSent) {
  UdpCommandReceiver receiver("127.0.0.1", 0);
  ASSERT_GT(receiver.port(), 0);
  auto sink = open_sink(parse_sink("udp://127.0.0.1:" + std::to_string(receiver.port())));
  const std::vector<RobotCommand> first{command("r1", 0.1, 0.1, 0.2), command("r2", 0.1, -0.1, 0.1)};
  const std::vector<RobotCommand> second{command("r1", 0.2, 0.3, 0.3)};
  sink->send(first);
  sink->send(second);
  const auto got = poll_for(receiver, 3);
  ASSERT_EQ(got.size(), 3u);
  expect_same(got[0], first[0]);
  expect_same(got[1], first[1]);
  expect_same(got[2], second[0]);
  EXPECT_TRUE(receiver.poll().empty());  // each arrives once

  RobotCommand latest;
  ASSERT_TRUE(receiver.latest("r1", latest));
  expect_same(latest, second[0]);
  ASSERT_TRUE(receiver.latest("r2", latest));
  expect_same(latest, first[1]);
  EXPECT_FALSE(receiver.latest("r3", latest));
  EXPECT_EQ(receiver.bad_messages(), 0u);
}

TEST(UdpCommandReceiver, LatestIsTheLastToArriveAndTakesInWhatArrived) {
  UdpCommandReceiver receiver("127.0.0.1", 0);
  send_datagram(receiver.port(), to_json(command("r1", 5.0, 0.1, 0.1)));
  send_datagram(receiver.port(), to_json(command("r1", 0.0, 0.2, 0.2)));  // the sender restarted: t from 0
  RobotCommand latest;
  const auto deadline = Clock::now() + 1s;
  while (!(receiver.latest("r1", latest) && latest.v_L == 0.2) && Clock::now() < deadline)
    std::this_thread::sleep_for(1ms);
  EXPECT_EQ(latest.v_L, 0.2);
  EXPECT_EQ(latest.t, 0.0);
}

TEST(UdpCommandReceiver, CountsAndDropsWhatIsNotACommand) {
  UdpCommandReceiver receiver("127.0.0.1", 0);
  send_datagram(receiver.port(), "not json");
  send_datagram(receiver.port(), R"({"robot":"r1"})");
  send_datagram(receiver.port(), to_json(command("r1", 1.0, 0.1, 0.1)));
  const auto got = poll_for(receiver, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].robot, "r1");
  EXPECT_EQ(receiver.bad_messages(), 2u);  // the datagrams came in order, before the good one
}

TEST(UdpCommandReceiver, ATakenPortIsARuntimeError) {
  UdpCommandReceiver first("127.0.0.1", 0);
  try {
    UdpCommandReceiver second("127.0.0.1", first.port());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "udp://127.0.0.1:" + std::to_string(first.port()) + ": cannot bind: Address already in use");
  }
}

// ---- open_receiver ----

TEST(OpenReceiver, OpensUdpOnAnyFreePortAndRefusesWhatCannotBeReceived) {
  auto receiver = open_receiver("udp://127.0.0.1:0");
  auto* udp = dynamic_cast<UdpCommandReceiver*>(receiver.get());
  ASSERT_NE(udp, nullptr);
  EXPECT_GT(udp->port(), 0);
  EXPECT_EQ(receiver->name(), "udp://127.0.0.1:" + std::to_string(udp->port()));
  try {
    open_receiver("csv:commands.csv", "--listen");
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--listen: 'csv:commands.csv': only udp:// and mqtt:// commands can be received");
  }
  try {
    open_receiver("udp://127.0.0.1");
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--send: 'udp://127.0.0.1': no port (udp://HOST:PORT)");
  }
}

// ---- MQTT ----

class MqttReceiverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::mosquitto_available()) GTEST_SKIP() << test::kNoMosquitto;
    broker_ = std::make_unique<test::MosquittoBroker>();
    uri_ = "mqtt://127.0.0.1:" + std::to_string(broker_->port()) + "/lab/cmd";
  }

  // Publishes raw payloads with libmosquitto, waiting until they are out.
  void publish_raw(const std::string& topic, const std::string& payload) {
    mosquitto_lib_init();
    mosquitto* mosq = mosquitto_new(nullptr, true, nullptr);
    ASSERT_EQ(mosquitto_connect(mosq, "127.0.0.1", broker_->port(), 5), MOSQ_ERR_SUCCESS);
    ASSERT_EQ(
        mosquitto_publish(mosq, nullptr, topic.c_str(), static_cast<int>(payload.size()), payload.data(), 0, false),
        MOSQ_ERR_SUCCESS);
    for (int i = 0; i < 5; ++i) mosquitto_loop(mosq, 1, 1);
    mosquitto_disconnect(mosq);
    mosquitto_destroy(mosq);
  }

  std::unique_ptr<test::MosquittoBroker> broker_;
  std::string uri_;
};

TEST_F(MqttReceiverTest, GetsBackWhatTheMqttSinkSentThroughTheBroker) {
  auto receiver = open_receiver(uri_);  // subscribed when it returns
  EXPECT_EQ(receiver->name(), uri_);
  auto sink = open_sink(parse_sink(uri_));
  const std::vector<RobotCommand> commands{command("r1", 0.5, 0.1, 0.2), command("r2", 0.5, -0.1, 0.1)};
  sink->send(commands);
  sink->flush();
  const auto got = poll_for(*receiver, 2);
  ASSERT_EQ(got.size(), 2u);
  expect_same(got[0], commands[0]);
  expect_same(got[1], commands[1]);
  RobotCommand latest;
  ASSERT_TRUE(receiver->latest("r2", latest));
  expect_same(latest, commands[1]);
  EXPECT_EQ(receiver->bad_messages(), 0u);
}

TEST_F(MqttReceiverTest, CountsAndDropsWhatIsNotACommandOrOnTheWrongTopic) {
  MqttCommandReceiver receiver("127.0.0.1", broker_->port(), "lab/cmd");
  EXPECT_TRUE(receiver.connected());
  publish_raw("lab/cmd/r1", "{bad json");
  publish_raw("lab/cmd/r2", to_json(command("r1", 1.0, 0.1, 0.1)));  // r1's command on r2's topic
  publish_raw("lab/cmd/r1", to_json(command("r1", 2.0, 0.1, 0.1)));
  const auto got = poll_for(receiver, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].t, 2.0);
  // Three connections: the broker may pass them on in any order.
  const auto deadline = Clock::now() + 1s;
  while (receiver.bad_messages() < 2 && Clock::now() < deadline) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(receiver.bad_messages(), 2u);
  EXPECT_TRUE(receiver.poll().empty());
}

TEST_F(MqttReceiverTest, NoBrokerIsARuntimeErrorWithinTheTimeout) {
  const int port = test::free_port();
  const auto start = Clock::now();
  try {
    MqttCommandReceiver receiver("127.0.0.1", port, "lab/cmd", 0.05);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "mqtt://127.0.0.1:" + std::to_string(port) +
                                         "/lab/cmd: not subscribed within 0.05 s: cannot connect: Connection refused");
  }
  EXPECT_LT(Clock::now() - start, 1s);
}

}  // namespace
}  // namespace smbc::io
