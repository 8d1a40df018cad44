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

// clear() wipes the line once; the next update draws it again at once, whatever the throttle.
TEST(Progress, ClearWipesOnceAndTheNextUpdateRedraws) {
  testing::internal::CaptureStderr();
  {
    Progress p("compare", 10, "runs", true);
    p.update(1);
    p.clear();
    p.clear();
    p.update(2);
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("1/10 runs"), std::string::npos) << err;
  EXPECT_NE(err.find("2/10 runs"), std::string::npos) << err;
  // Four wipes: one before each of the two drawings, the first clear() and the destructor's; the second
  // clear() adds none.
  std::size_t wipes = 0;
  for (std::size_t at = err.find("\r\033[K"); at != std::string::npos; at = err.find("\r\033[K", at + 1)) ++wipes;
  EXPECT_EQ(wipes, 4u) << err;
}

}  // namespace
}  // namespace smbc::core
