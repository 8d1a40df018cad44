#include "smbc/core/input_error.hpp"

#include <gtest/gtest.h>

namespace smbc::core {
namespace {

TEST(InputError, MessageSaysWhatIsKnown) {
  EXPECT_STREQ(InputError("s.yaml", "robots[0].goal.x", "must be a number").what(),
               "s.yaml: key 'robots[0].goal.x': must be a number");
  EXPECT_STREQ(InputError("s.yaml", "", "cannot read: no such file").what(), "s.yaml: cannot read: no such file");
  EXPECT_STREQ(InputError::argument("--size", "each side must be 16..8192 px").what(),
               "--size: each side must be 16..8192 px");
  EXPECT_STREQ(InputError::quantity("velocity.v_max", "must be a positive number").what(),
               "velocity.v_max: must be a positive number");
}

TEST(InputError, LocatedAddsTheFileOnceAndKeepsWhatIsKnown) {
  const InputError q = InputError::quantity("oa.d_safe", "must exceed the body radius");
  const InputError in_file = q.located("s.yaml", "controller.d_safe");
  EXPECT_EQ(in_file.file(), "s.yaml");
  EXPECT_EQ(in_file.key(), "controller.d_safe");
  EXPECT_EQ(in_file.problem(), "must exceed the body radius");
  EXPECT_EQ(q.located("s.yaml").key(), "oa.d_safe");  // no key given: the quantity's name stays
  // Already located (a calibration file named by a scenario), or an argument: unchanged.
  EXPECT_EQ(in_file.located("other.yaml", "x").file(), "s.yaml");
  EXPECT_EQ(InputError::argument("--goal", "outside").located("s.yaml").argument_name(), "--goal");
  EXPECT_TRUE(InputError::argument("--goal", "outside").located("s.yaml").file().empty());
}

TEST(InputError, PrefixedNestsTheKey) {
  const InputError e = InputError::quantity("rays", "must be at least 1").prefixed("sensor.");
  EXPECT_EQ(e.key(), "sensor.rays");
  EXPECT_STREQ(e.what(), "sensor.rays: must be at least 1");
  // A std::invalid_argument, so that callers that only know the standard type still catch it.
  EXPECT_THROW(throw e, std::invalid_argument);
}

}  // namespace
}  // namespace smbc::core
