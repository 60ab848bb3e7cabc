#include <landing/mode.hpp>

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace {

using landing::Mode;

TEST(Mode, EveryModeHasItsOwnNameAndParsesBackToIt) {
  std::set<std::string> names;
  int expected = 0;
  for (Mode m : landing::kModes) {
    EXPECT_EQ(static_cast<int>(m), expected++) << "kModes in the enum's order";
    const std::string name = landing::to_string(m);
    EXPECT_NE(name, "UNKNOWN");
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
    EXPECT_EQ(landing::parse_mode(name), m) << name;
  }
  EXPECT_STREQ(landing::to_string(Mode::kFailed), "FAILED");
}

TEST(Mode, AValueOutsideTheEnumAndAnUnknownNameAreSaid) {
  EXPECT_STREQ(landing::to_string(static_cast<Mode>(42)), "UNKNOWN");
  EXPECT_EQ(landing::parse_mode("LANDED"), std::nullopt);
  EXPECT_EQ(landing::parse_mode("descend"), std::nullopt)
      << "names are upper case, as the ground sees them";
}

}  // namespace
