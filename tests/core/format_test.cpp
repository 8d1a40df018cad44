#include "smbc/core/format.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <random>

namespace smbc::core {
namespace {

TEST(Format, NumberAsStreamsPrintIt) {
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(1.0 / 3.0), "0.333333");
  EXPECT_EQ(format_number(1.0 / 3.0, 10), "0.3333333333");
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "inf");
}

// format_exact is for files read again: the text parses back to the same double, bit for bit,
// and is the short form people write.
TEST(Format, ExactReadsBackBitForBit) {
  EXPECT_EQ(format_exact(0.1), "0.1");
  EXPECT_EQ(format_exact(60.0), "60");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 2000; ++i) {
    const double v = std::ldexp(mantissa(rng), exponent(rng));
    const std::string s = format_exact(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
}

}  // namespace
}  // namespace smbc::core
