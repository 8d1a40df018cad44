#include "smbc/io/line_template.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "smbc/core/input_error.hpp"

namespace smbc::io {
namespace {

RobotCommand command() {
  RobotCommand c;
  c.robot = "alpha";
  c.tag_id = 7;
  c.t = 2.5;
  c.v = 0.15;
  c.omega = -0.5;
  c.v_R = 0.1234;
  c.v_L = -0.0456;
  c.wheel_R = 4.936;   // v_R / 0.025 m
  c.wheel_L = -1.824;  // v_L / 0.025 m
  c.status = "tracked";
  return c;
}

LineTemplate line(std::string format, LineTemplate::Units units = LineTemplate::Units::MetresPerSecond,
                  double scale = 1000.0) {
  return {std::move(format), units, scale};
}

TEST(LineTemplate, MetresPerSecondAreTheRimSpeeds) {
  EXPECT_EQ(render(line("L{v_L:.3f} R{v_R:.3f}\n"), command()), "L-0.046 R0.123\n");
}

TEST(LineTemplate, RadiansPerSecondAreTheShaftSpeeds) {
  EXPECT_EQ(render(line("{v_L:.2f},{v_R:.2f}", LineTemplate::Units::RadiansPerSecond), command()), "-1.82,4.94");
}

TEST(LineTemplate, ScaledSpeedsAreRoundedIntegers) {
  // 0.1234 m/s * 1000 = 123.4 -> 123; -0.0456 * 1000 = -45.6 -> -46.
  EXPECT_EQ(render(line("M {v_L:d} {v_R:d}", LineTemplate::Units::Scaled), command()), "M -46 123");
  // A scale of 255 per m/s: 0.1234 * 255 = 31.467 -> 31; -0.0456 * 255 = -11.628 -> -12; padded.
  EXPECT_EQ(render(line("{v_L:+05d}{v_R:+05d}", LineTemplate::Units::Scaled, 255.0), command()), "-0012+0031");
  RobotCommand half = command();
  half.v_L = 0.125;   // * 100 = 12.5 exactly -> 13: halves away from zero (llround)
  half.v_R = -0.125;  // -12.5 -> -13
  EXPECT_EQ(render(line("{v_L} {v_R}", LineTemplate::Units::Scaled, 100.0), half), "13 -13");
}

TEST(LineTemplate, ScaledNonFiniteSpeedsAreZero) {
  RobotCommand c = command();
  c.v_L = std::numeric_limits<double>::quiet_NaN();
  c.v_R = std::numeric_limits<double>::infinity();
  EXPECT_EQ(render(line("{v_L:d} {v_R:d}", LineTemplate::Units::Scaled), c), "0 0");
}

TEST(LineTemplate, BodySpeedsAndTheOtherFieldsAreInSIUnitsWhateverTheUnits) {
  EXPECT_EQ(render(line("{robot}#{id} t={t} {status} v={v} w={omega} {v_L:d}", LineTemplate::Units::Scaled), command()),
            "alpha#7 t=2.5 tracked v=0.15 w=-0.5 -46");
}

TEST(LineTemplate, LiteralEscapesBecomeCharacters) {
  // As a single-quoted YAML string gives it: backslash n, backslash r, backslash t.
  EXPECT_EQ(render(line(R"({id}\t{status}\r\n)"), command()), "7\ttracked\r\n");
  // A doubled backslash is one backslash; an unknown escape stays as written.
  EXPECT_EQ(render(line(R"(a\\n b\q c\)"), command()), "a\\n b\\q c\\");
}

TEST(LineTemplate, ValidateAcceptsAGoodTemplate) {
  EXPECT_NO_THROW(validate(line("L{v_L:.3f} R{v_R:.3f}\\n")));
  EXPECT_NO_THROW(validate(line("{v_L:d},{v_R:d}\n", LineTemplate::Units::Scaled)));
}

void expect_error(const LineTemplate& bad, const std::string& key, const std::string& what) {
  try {
    validate(bad);
    ADD_FAILURE() << "no error for '" << bad.format << "'";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.key(), key);
    EXPECT_EQ(std::string(e.what()), what);
  }
}

TEST(LineTemplate, ValidateNamesTheTemplateAndGivesFmtsMessage) {
  expect_error(line("L{v_X}\\n"), "template", "template: 'L{v_X}\\n': argument not found");
  // An integer presentation of a speed in m/s: only scaled speeds are integers.
  expect_error(line("{v_L:d}\n"), "template", "template: '{v_L:d}\\n': invalid type specifier");
  // A precision on an integer.
  expect_error(line("{v_L:.2f}", LineTemplate::Units::Scaled), "template",
               "template: '{v_L:.2f}': precision not allowed for this argument type");
  expect_error(line("{v_L"), "template", "template: '{v_L': missing '}' in format string");
  expect_error(line(""), "template", "template: must not be empty");
  expect_error(line("{v_L:d}", LineTemplate::Units::Scaled, 0.0), "scale", "scale: must be a positive number, got 0");
}

TEST(LineTemplate, UnitsHaveNames) {
  EXPECT_EQ(parse_units("m/s"), LineTemplate::Units::MetresPerSecond);
  EXPECT_EQ(parse_units("rad/s"), LineTemplate::Units::RadiansPerSecond);
  EXPECT_EQ(parse_units("scaled"), LineTemplate::Units::Scaled);
  EXPECT_EQ(parse_units("mm/s"), std::nullopt);
  for (const std::string& name : kLineUnitsNames.all()) EXPECT_EQ(to_string(*parse_units(name)), name);
}

}  // namespace
}  // namespace smbc::io
