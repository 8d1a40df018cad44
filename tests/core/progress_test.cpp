#include "smbc/core/progress.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace smbc::core {
namespace {

TEST(Progress, DurationsReadAsPeopleSayThem) {
  EXPECT_EQ(format_duration(0.4), "0 s");
  EXPECT_EQ(format_duration(12.4), "12 s");
  EXPECT_EQ(format_duration(185.0), "3 min 05 s");
  EXPECT_EQ(format_duration(-1.0), "?");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::infinity()), "?");
}

// Disabled (stderr not a terminal, as in tests and pipes): nothing is written.
TEST(Progress, DisabledWritesNothing) {
  testing::internal::CaptureStderr();
  {
    Progress p("synth", 10, "frames", false);
    for (std::size_t i = 0; i <= 10; ++i) p.update(i);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(Progress, EnabledShowsCountPercentAndClearsTheLine) {
  testing::internal::CaptureStderr();
  {
    Progress p("synth doors", 4, "frames", true);
    p.update(4);
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("synth doors: 4/4 frames (100 %), 0 s left"), std::string::npos) << err;
  EXPECT_EQ(err.substr(err.size() - 4), "\r\033[K");
}

}  // namespace
}  // namespace smbc::core
