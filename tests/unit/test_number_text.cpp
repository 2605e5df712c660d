// The one number-to-text convention (core/number_text.hpp) and postproc's copy of it.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "core/number_text.hpp"
#include "postproc/validation.hpp"

namespace {

using dicamp::core::fixed_text;
using dicamp::core::number_text;
using dicamp::core::significant_text;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(NumberText, ShortestRoundTrip) {
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(-1.0), "-1");
  EXPECT_EQ(number_text(3e8), "3e+08");
  EXPECT_EQ(number_text(1e-5), "1e-05");
  EXPECT_EQ(number_text(123456.0), "123456");
  EXPECT_EQ(number_text(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(number_text(kInf), "inf");
  EXPECT_EQ(number_text(-kInf), "-inf");
  EXPECT_EQ(number_text(kNaN), "nan");
  EXPECT_EQ(number_text(-kNaN), "nan");
  for (const double v : {0.1, 1.0 / 3.0, 6.02214076e23, 5e-324, -1.7976931348623157e308}) {
    const std::string s = number_text(v);
    double back = 0.0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    EXPECT_EQ(back, v) << s;
  }
}

TEST(NumberText, SignificantDigitsAsPrintfG) {
  EXPECT_EQ(significant_text(1.0 / 3.0, 4), "0.3333");
  EXPECT_EQ(significant_text(100000.0, 6), "100000");
  EXPECT_EQ(significant_text(1234567.0, 6), "1.23457e+06");
  EXPECT_EQ(significant_text(0.1, 17), "0.10000000000000001");
  EXPECT_EQ(significant_text(2.5, 10), "2.5");
  EXPECT_EQ(significant_text(-kInf, 10), "-inf");
  EXPECT_EQ(significant_text(-kNaN, 10), "nan");
}

TEST(NumberText, FixedDecimalsAsPrintfF) {
  EXPECT_EQ(fixed_text(12.5, 2), "12.50");
  EXPECT_EQ(fixed_text(2.675, 2), "2.67");  // the double just below 2.675
  EXPECT_EQ(fixed_text(59.96, 0), "60");
  EXPECT_EQ(fixed_text(-0.5, 6), "-0.500000");
  EXPECT_EQ(fixed_text(1e300, 1).size(), 303u);
  EXPECT_EQ(fixed_text(kInf, 2), "inf");
}

// postproc may not include core, so it has its own number_text: the same text, value for value.
TEST(NumberText, PostprocSpellsNumbersAsCore) {
  for (const double v :
       {0.0, -0.0, 0.1, -1.0, 3e8, 1e-5, 123456.0, 1.0 / 3.0, 5e-324, kInf, -kInf, kNaN, -kNaN})
    EXPECT_EQ(dicamp::postproc::number_text(v), number_text(v)) << v;
}

}  // namespace
