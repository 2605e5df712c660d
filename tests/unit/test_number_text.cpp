// The one number-to-text convention (core/number_text.hpp) and postproc's copy of it, and
// significant9_chars (the per-cycle table's formatter) against printf's %.9g.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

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

// ---- significant9_chars: the text of significant_text(v, 9), written fast --------------------

namespace {

std::string sig9(double v) {
  char b[dicamp::core::kSignificant9Max];
  return std::string(b, dicamp::core::significant9_chars(b, v));
}

double parsed(const std::string& s) {
  double back = 0.0;
  std::from_chars(s.data(), s.data() + s.size(), back);
  return back;
}

}  // namespace

// Edge cases, each against printf's %.9g (significant_text): zero and its sign, negatives,
// subnormals and the extremes (the std::to_chars path), exact powers of ten on either side of
// the fixed/exponent switch (1e-5, 1e9) and of the fast path's range (1e-14, 1e30), and
// rounding carries into a new decade (9.9999999995 -> "10").
TEST(NumberText, Significant9EdgeCasesAsPrintfG) {
  EXPECT_EQ(sig9(0.0), "0");
  EXPECT_EQ(sig9(-0.0), "-0");
  EXPECT_EQ(sig9(9.9999999995), "10");
  EXPECT_EQ(sig9(-9.9999999995), "-10");
  EXPECT_EQ(sig9(999999999.5), "1e+09");
  EXPECT_EQ(sig9(0.1 + 0.2), "0.3");
  EXPECT_EQ(sig9(1.0 / 3.0), "0.333333333");
  EXPECT_EQ(sig9(123456789.0), "123456789");
  EXPECT_EQ(sig9(1234567890.0), "1.23456789e+09");
  EXPECT_EQ(sig9(1e-5), "1e-05");
  EXPECT_EQ(sig9(0.0001), "0.0001");
  EXPECT_EQ(sig9(5e-324), "4.94065646e-324");
  EXPECT_EQ(sig9(kInf), "inf");
  EXPECT_EQ(sig9(kNaN), "nan");
  using Limits = std::numeric_limits<double>;
  std::vector<double> cases{0.5, 1.0, 2.5, 1e-14, 9.99999999e-15, 1e30, 9.9999999e29, 1e300};
  cases.insert(cases.end(), {99999999.95, 99999999.94, 0.00012345678949, 123456.7895});
  cases.insert(cases.end(), {6.02214076e23, 1e22, 1e23, Limits::max(), Limits::min()});
  cases.push_back(Limits::denorm_min());
  for (int j = -20; j <= 40; ++j) {
    const double p = std::pow(10.0, j);
    cases.insert(cases.end(), {p, std::nextafter(p, 0.0), std::nextafter(p, kInf), 9.9999999995 * p,
                               9.9999999985 * p, 1.0000000005 * p});
  }
  for (const double v : cases)
    for (const double s : {v, -v}) EXPECT_EQ(sig9(s), significant_text(s, 9)) << s;
}

// Random doubles of every magnitude and sign (all bit patterns), uniform values in [-1, 1) (a
// load's signal), and decimal values with 1 to 10 digits (ties and near-ties of the 10th
// digit): the same text as %.9g, which reads back within 5e-9 relative (half a unit of the
// 9th digit: 0.5e-8 of the leading digit's decade) and round-trips every float exactly.
TEST(NumberText, Significant9RandomValuesAsPrintfGAndReadBack) {
  std::uint64_t s = 0x9E3779B97F4A7C15u;
  auto next = [&] {
    s ^= s >> 12, s ^= s << 25, s ^= s >> 27;
    return s * 0x2545F4914F6CDD1Du;
  };
  for (int i = 0; i < 300000; ++i) {
    double v = std::bit_cast<double>(next());
    if (i % 3 == 1) v = static_cast<double>(next() >> 11) * 0x1.0p-52 - 1.0;
    if (i % 3 == 2)
      v = static_cast<double>(static_cast<std::int64_t>(next() % 20000000001u) - 10000000000) *
          std::pow(10.0, static_cast<int>(next() % 30) - 20);
    if (std::isnan(v)) continue;
    const std::string text = sig9(v);
    ASSERT_EQ(text, significant_text(v, 9)) << v;
    if (std::isfinite(v)) {
      EXPECT_LE(std::abs(parsed(text) - v), 5.0000001e-9 * std::abs(v)) << v;
    }
    const auto f = static_cast<float>(v);
    if (std::isfinite(f)) {
      float back = 0.0f;
      const std::string ft = sig9(f);
      std::from_chars(ft.data(), ft.data() + ft.size(), back);
      EXPECT_EQ(back, f) << ft;
    }
  }
}

// ---- significant9_pair: two values a call, the same text ---------------------------------------

namespace {

std::string sig9_pair(double x, double y) {
  char b[2 * dicamp::core::kSignificant9Max + 2];
  return std::string(b, dicamp::core::significant9_pair(b, x, y, ',', '\n'));
}

}  // namespace

// Each lane against printf's %.9g, over values that take the SIMD path in both lanes (load
// signals of every decade the fixed and exponent layouts have), and pairs where one lane must
// leave it (zero, subnormal, inf, nan, a near-tie, a carry into a new decade, a decade past the
// scaling's range): the lane that could have stayed must still print its own text.
TEST(NumberText, Significant9PairIsTwoValuesAsPrintfG) {
  std::uint64_t s = 0xD1B54A32D192ED03u;
  auto next = [&] {
    s ^= s >> 12, s ^= s << 25, s ^= s >> 27;
    return s * 0x2545F4914F6CDD1Du;
  };
  auto uniform = [&] { return static_cast<double>(next() >> 11) * 0x1.0p-52 - 1.0; };
  const std::vector<double> leaves{0.0,  -0.0,         5e-324,       kInf,  -kInf,
                                   kNaN, 9.9999999995, 999999999.5,  1e-15, 1e31,
                                   0.5,  123456.7895,  -99999999.95, 1e300, 1.0000000005};
  auto expected = [](double x, double y) {
    return significant_text(x, 9) + "," + significant_text(y, 9) + "\n";
  };
  for (int i = 0; i < 200000; ++i) {
    const double x = uniform() * std::pow(10.0, static_cast<int>(next() % 44) - 14);
    const double y = uniform() * std::pow(10.0, static_cast<int>(next() % 44) - 14);
    ASSERT_EQ(sig9_pair(x, y), expected(x, y)) << x << " " << y;
    const double z = leaves[i % leaves.size()];
    if (std::isnan(z)) {
      ASSERT_EQ(sig9_pair(x, z), significant_text(x, 9) + ",nan\n");
      continue;
    }
    ASSERT_EQ(sig9_pair(x, z), expected(x, z)) << x << " " << z;
    ASSERT_EQ(sig9_pair(z, y), expected(z, y)) << z << " " << y;
  }
}
