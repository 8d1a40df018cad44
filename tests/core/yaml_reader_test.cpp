#include "smbc/core/yaml_reader.hpp"

#include <gtest/gtest.h>

using namespace smbc::core;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MapReader, ReadsAndDefaults) {
  MapReader r(YAML::Load("{a: 1.5, b: true, c: hello, n: 3}"), "top", "f.yaml");
  EXPECT_DOUBLE_EQ(r.number("a"), 1.5);
  EXPECT_TRUE(r.boolean("b", false));
  EXPECT_EQ(r.string("c", ""), "hello");
  EXPECT_EQ(r.integer("n", 0), 3);
  EXPECT_DOUBLE_EQ(r.number("missing", 7.0), 7.0);
  EXPECT_NO_THROW(r.done());
}

TEST(MapReader, ErrorsNameFileKeyAndProblem) {
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("{a: x}"), "top", "f.yaml").number("a"); }),
            "f.yaml: key 'top.a': must be a number, got 'x'");
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("{a: .nan}"), "", "f.yaml").number("a"); }),
            "f.yaml: key 'a': must be a finite number, got '.nan'");
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("{a: -1}"), "", "f.yaml").positive("a", 1.0); }),
            "f.yaml: key 'a': must be positive, got -1");
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("{a: 1.5}"), "", "f.yaml").integer("a", 0); }),
            "f.yaml: key 'a': must be an integer, got '1.5'");
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("{}"), "s", "f.yaml").number("a"); }), "f.yaml: key 's.a': is required");
  EXPECT_EQ(error_of([] {
              MapReader r(YAML::Load("{a: 1, typo: 2}"), "s", "f.yaml");
              r.number("a");
              r.done();
            }),
            "f.yaml: key 's.typo': unknown key");
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("[1, 2]"), "s", "f.yaml"); }), "f.yaml: key 's': must be a map of keys");
}

// yaml-cpp reads the first of two equal keys and lets a map be a key: both refused, naming the
// file and the key; a value's bytes are quoted printable and short, never raw.
TEST(MapReader, RepeatedKeysKeysThatAreNotNamesAndRawBytesAreRefusedClearly) {
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("{dt: 0.02, duration: 9, dt: 0.5}"), "", "f.yaml"); }),
            "f.yaml: key 'dt': is given twice");
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("{render: {a: 1, a: 2}}")["render"], "render", "f.yaml"); }),
            "f.yaml: key 'render.a': is given twice");
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("{? {a: 1} : 2}"), "", "f.yaml"); }),
            "f.yaml: a key is a map or a list, not a name");
  EXPECT_EQ(error_of([] { MapReader(YAML::Load("{s: {? [1, 2] : 2}}")["s"], "s", "f.yaml"); }),
            "f.yaml: key 's': a key is a map or a list, not a name");
  const std::string bytes = "\"\\x01\\x1b[31mred\\x7f" + std::string(60, 'z') + "\"";
  const std::string e = error_of([&] { MapReader(YAML::Load("{a: " + bytes + "}"), "", "f.yaml").number("a"); });
  EXPECT_EQ(e.find('\x1b'), std::string::npos) << e;
  EXPECT_NE(e.find("got '??[31mred?zzz"), std::string::npos) << e;
  EXPECT_NE(e.find("...'"), std::string::npos) << e;
  EXPECT_LT(e.size(), 120u) << e;
}
