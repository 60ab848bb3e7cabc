#include <alight/param.hpp>

#include <gtest/gtest.h>

namespace {

using alight::detail::ParamSlot;

TEST(Param, ParsesEachTypeStrictly) {
  ParamSlot<double> d("gain", 1.0);
  EXPECT_FALSE(d.set(" 2.5e-1 "));
  EXPECT_DOUBLE_EQ(d.value, 0.25);
  EXPECT_TRUE(d.set("2.5x"));
  EXPECT_TRUE(d.set("nan"));
  EXPECT_TRUE(d.set(""));
  EXPECT_DOUBLE_EQ(d.value, 0.25) << "a failed set leaves the value";

  ParamSlot<int> i("n", 1);
  EXPECT_FALSE(i.set("+42"));
  EXPECT_EQ(i.value, 42);
  EXPECT_TRUE(i.set("4.2"));
  EXPECT_EQ(*i.set("9999999999"), "does not fit an int");

  ParamSlot<bool> b("on", false);
  for (const char* t : {"true", "1", "yes", "on"}) {
    b.value = false;
    EXPECT_FALSE(b.set(t));
    EXPECT_TRUE(b.value);
  }
  EXPECT_TRUE(b.set("TRUE"));

  ParamSlot<std::vector<double>> v("xyz", {});
  EXPECT_FALSE(v.set("1, -2.5,3"));
  EXPECT_EQ(v.value, (std::vector<double>{1, -2.5, 3}));
  EXPECT_TRUE(v.set("1,,3"));
  EXPECT_EQ(v.value_string(), "1,-2.5,3");
}

TEST(Param, ChecksRangesChoicesAndSizes) {
  ParamSlot<double> d("gain", 0.5);
  d.min = 0;
  d.max = 1;
  EXPECT_EQ(*d.set("1.5"), "1.5 is out of range [0, 1]");
  EXPECT_FALSE(d.set("1"));
  EXPECT_EQ(d.range_string(), "[0, 1]");

  ParamSlot<std::string> s("mode", "a");
  s.choices = {"a", "b"};
  EXPECT_EQ(*s.set("c"), "'c' is not one of a|b");
  EXPECT_FALSE(s.check_default());

  ParamSlot<std::vector<double>> v("xyz", {0, 0, 0});
  v.size = 3;
  v.min = -1;
  EXPECT_EQ(*v.set("0,0"), "needs 3 values, got 2");
  EXPECT_EQ(*v.set("0,0,-2"), "-2 is out of range >= -1");

  ParamSlot<int> bad("n", 0);
  bad.min = 1;
  EXPECT_TRUE(bad.check_default());
}

TEST(Param, ABoundParameterDefaultsToItsMemberAndWritesIt) {
  struct {
    double gain = 0.25;
    std::vector<double> xyz{1, 2, 3};
  } options;
  ParamSlot<double> d("gain", ParamSlot<double>::BindTo{&options.gain});
  d.max = 1;
  EXPECT_EQ(d.default_string(), "0.25");
  EXPECT_FALSE(d.set("0.5"));
  EXPECT_DOUBLE_EQ(options.gain, 0.5);
  EXPECT_TRUE(d.set("2"));
  EXPECT_DOUBLE_EQ(options.gain, 0.5) << "a refused value leaves the member";

  ParamSlot<std::vector<double>> v("xyz", ParamSlot<std::vector<double>>::BindTo{&options.xyz});
  EXPECT_FALSE(v.set("4, 5"));
  EXPECT_EQ(options.xyz, (std::vector<double>{4, 5}));
}

}  // namespace
