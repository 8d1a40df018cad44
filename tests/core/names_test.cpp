#include "smbc/core/names.hpp"

#include <gtest/gtest.h>

namespace smbc::core {
namespace {

enum class Colour { Red, Green, Blue };
constexpr Names<Colour, 3> kColours({{{Colour::Red, "red"}, {Colour::Green, "green"}, {Colour::Blue, "blue"}}});

TEST(Names, ParseAndNameAreInverse) {
  for (Colour c : {Colour::Red, Colour::Green, Colour::Blue}) EXPECT_EQ(kColours.parse(kColours.name(c)), c);
  EXPECT_FALSE(kColours.parse("Red").has_value());  // names are exact
  EXPECT_FALSE(kColours.parse("").has_value());
  static_assert(kColours.name(Colour::Green) == "green");
}

TEST(Names, ChoicesReadAsASentence) {
  EXPECT_EQ(kColours.choices(), "red, green or blue");
  EXPECT_EQ(kColours.all(), (std::vector<std::string>{"red", "green", "blue"}));
  constexpr Names<Colour, 1> one({{{Colour::Red, "red"}}});
  EXPECT_EQ(one.choices(), "red");
}

}  // namespace
}  // namespace smbc::core
