#include "smbc/io/command_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace smbc::io {
namespace {

RobotCommand sample() {
  RobotCommand c;
  c.robot = "r1";
  c.tag_id = 3;
  c.t = 1.5;
  c.v = 0.1;
  c.omega = -0.25;
  c.v_R = 0.125;
  c.v_L = 0.075;
  c.wheel_R = 5;
  c.wheel_L = 3;
  c.status = "tracked";
  return c;
}

TEST(CommandJson, WritesEveryKeyInOrderOnOneLine) {
  EXPECT_EQ(to_json(sample()),
            R"({"robot":"r1","tag_id":3,"t":1.5,"v":0.1,"omega":-0.25,"v_R":0.125,"v_L":0.075,"wheel_R":5.0,)"
            R"("wheel_L":3.0,"status":"tracked"})");
}

TEST(CommandJson, ReadsBackExactlyWhatItWrote) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 100; ++i) {
    RobotCommand c;
    c.robot = "robot \"" + std::to_string(i) + "\"";  // quotes must be escaped and come back
    c.tag_id = i - 50;
    c.t = u(rng);
    c.v = u(rng);
    c.omega = u(rng);
    c.v_R = u(rng);
    c.v_L = u(rng);
    c.wheel_R = u(rng);
    c.wheel_L = u(rng);
    c.status = i % 2 ? "predicted" : "lost";
    const auto back = command_from_json(to_json(c));
    ASSERT_TRUE(back.has_value()) << to_json(c);
    EXPECT_EQ(back->robot, c.robot);
    EXPECT_EQ(back->tag_id, c.tag_id);
    EXPECT_EQ(back->t, c.t);  // exact: the shortest decimal that reads back
    EXPECT_EQ(back->v, c.v);
    EXPECT_EQ(back->omega, c.omega);
    EXPECT_EQ(back->v_R, c.v_R);
    EXPECT_EQ(back->v_L, c.v_L);
    EXPECT_EQ(back->wheel_R, c.wheel_R);
    EXPECT_EQ(back->wheel_L, c.wheel_L);
    EXPECT_EQ(back->status, c.status);
  }
}

TEST(CommandJson, NonFiniteNumbersTravelAsNull) {
  RobotCommand c = sample();
  c.v = std::numeric_limits<double>::infinity();
  c.omega = std::numeric_limits<double>::quiet_NaN();
  const std::string text = to_json(c);
  EXPECT_NE(text.find(R"("v":null,"omega":null)"), std::string::npos) << text;
  const auto back = command_from_json(text);
  ASSERT_TRUE(back.has_value());
  EXPECT_TRUE(std::isnan(back->v));
  EXPECT_TRUE(std::isnan(back->omega));
  EXPECT_EQ(back->v_R, 0.125);
}

TEST(CommandJson, RejectsWhatIsNotACommand) {
  const std::string good = to_json(sample());
  EXPECT_TRUE(command_from_json(good).has_value());
  EXPECT_FALSE(command_from_json(""));
  EXPECT_FALSE(command_from_json("not json"));
  EXPECT_FALSE(command_from_json(good.substr(0, good.size() - 1)));  // cut short
  EXPECT_FALSE(command_from_json("[1,2]"));
  EXPECT_FALSE(command_from_json(R"({"robot":"r1"})"));  // keys missing
  std::string s = good;
  EXPECT_FALSE(command_from_json(s.replace(s.find("\"r1\""), 4, "\"\"")));  // empty robot
  s = good;
  EXPECT_FALSE(command_from_json(s.replace(s.find("3,"), 1, "3.5")));  // tag_id not an integer
  s = good;
  EXPECT_FALSE(command_from_json(s.replace(s.find("0.1,"), 3, "\"x\"")));  // v a string
  s = good;
  EXPECT_FALSE(command_from_json(s.replace(s.find("\"tracked\""), 9, "7")));  // status a number
  // Extra keys are fine: a newer sender may say more.
  EXPECT_TRUE(command_from_json(good.substr(0, good.size() - 1) + R"(,"extra":[1]})"));
}

}  // namespace
}  // namespace smbc::io
