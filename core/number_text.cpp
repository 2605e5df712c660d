#include "core/number_text.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace dicamp::core {
namespace {

// Room for the longest fixed text: 309 integer digits of DBL_MAX, sign, point, 17 decimals.
using Buffer = std::array<char, 352>;

template <class... Format>
std::string chars(double value, Format... format) {
  if (std::isnan(value)) return "nan";
  Buffer b{};
  const auto r = std::to_chars(b.data(), b.data() + b.size(), value, format...);
  return std::string(b.data(), r.ptr);
}

// ---- significant9_chars -------------------------------------------------------------------
//
// |v| = s 10^(e - 8) with s in [1e8, 1e9): s is |v| times an exact power of ten (10^0..10^22
// are doubles), one correctly rounded product or quotient, times 0.1 where the decade from
// the binary exponent was one low: within 3e-16 relative of the exact value, 3e-7 absolute.
// Rounding s to an integer is then exact unless its fraction is within that of 0.5: those
// (about 1 value in 10^5) go to std::to_chars, which decides them (and exact ties) as printf
// does. Branch-free where the data decides (sign, rounding direction, decade), since
// white-noise cycles make those branches coin flips.

constexpr int kMinE10 = -14, kMaxE10 = 29;  // 8 - e within 10^+-22
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr double kTieMargin = 2e-6;  // > 3e-7 (the scaling's error), with room

// The digit words below are stored as they lie in a little-endian register.
static_assert(std::endian::native == std::endian::little, "significant9_chars: little-endian");

constexpr auto kPairs = [] {
  std::array<char, 200> p{};
  for (int i = 0; i < 100; ++i) p[2 * i] = char('0' + i / 10), p[2 * i + 1] = char('0' + i % 10);
  return p;
}();

double scaled(double a, int k) { return k >= 0 ? a * kPow10[k] : a / kPow10[-k]; }

char* fallback9(char* first, double value) {
  if (value == 0.0) {
    *first = '-';
    first += std::signbit(value);
    *first = '0';
    return first + 1;
  }
  if (std::isnan(value)) {
    std::memcpy(first, "nan", 3);
    return first + 3;
  }
  return std::to_chars(first, first + kSignificant9Max, value, std::chars_format::general, 9).ptr;
}

// The eight digits of r < 1e8 as the bytes 0..9 of one word, first digit in the lowest byte
// (SWAR: both 4-digit halves, then their 2-digit quarters, split at once; the multipliers
// divide exactly in these ranges, D. Lemire, "Converting integers to decimal strings
// faster with AVX-512", 2022, its scalar baseline).
std::uint64_t eight_digits(std::uint32_t r) {
  const std::uint64_t x = (r / 10'000) | (std::uint64_t{r % 10'000} << 32);
  const std::uint64_t top = ((x * 10486) >> 20) & 0x0000007F0000007Fu;     // lane / 100
  const std::uint64_t pairs = ((x - 100 * top) << 16) + top;               // 16-bit lanes < 100
  const std::uint64_t tens = ((pairs * 103) >> 10) & 0x000F000F000F000Fu;  // lane / 10
  return tens + ((pairs - 10 * tens) << 8);
}

// printf's %.9g layout of the digits `lead` (a character) and `rest` (eight characters, one
// word) with decimal exponent e, n of the nine significant (the others '0'), by fixed-size
// stores: what lies past the returned end is scratch.
char* layout9(char* out, char lead, std::uint64_t rest, int n, int e) {
  if (e >= 9 || e < -4) {
    out[0] = lead, out[1] = '.';
    std::memcpy(out + 2, &rest, 8);
    out += n > 1 ? n + 1 : 1;
    *out++ = 'e', *out++ = e < 0 ? '-' : '+';
    const int x = e < 0 ? -e : e;
    if (x >= 100) *out++ = char('0' + x / 100);
    std::memcpy(out, &kPairs[2 * (x % 100)], 2);
    return out + 2;
  }
  if (e < 0) {
    std::memcpy(out, "0.000", 5);
    out += 1 - e;
    out[0] = lead;
    std::memcpy(out + 1, &rest, 8);
    return out + n;
  }
  out[0] = lead;  // the integer digits, then the point and the decimals over the rest
  std::memcpy(out + 1, &rest, 8);
  if (n <= e + 1) return out + e + 1;
  out[e + 1] = '.';
  rest >>= 8 * e;  // e <= 7 here: the decimals in the low bytes
  std::memcpy(out + e + 2, &rest, 8);
  return out + n + 1;
}

}  // namespace

std::string number_text(double value) { return chars(value); }

std::string significant_text(double value, int digits) {
  return chars(value, std::chars_format::general, digits);
}

std::string fixed_text(double value, int decimals) {
  return chars(value, std::chars_format::fixed, decimals);
}

char* significant9_chars(char* first, double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  const int e2 = static_cast<int>((bits >> 52) & 0x7ff) - 1023;  // |v| in [2^e2, 2^(e2+1))
  // floor(e2 log10 2) (78913 / 2^18 = log10 2 to 6e-7): floor(log10 |v|) or one less.
  int e10 = (e2 * 78913) >> 18;
  if (static_cast<unsigned>(e10 - kMinE10) > static_cast<unsigned>(kMaxE10 - kMinE10))
    return fallback9(first, value);  // zero, subnormal, inf, nan
  const double a = std::fabs(value);
  double s = scaled(a, 8 - e10);
  const bool up = s >= 1e9;
  s = up ? s * 0.1 : s;
  e10 += up;
  auto m = static_cast<std::uint32_t>(s);
  const double fraction = s - static_cast<double>(m);
  if (std::fabs(fraction - 0.5) < kTieMargin) return fallback9(first, value);
  m += fraction > 0.5;
  if (m == 1'000'000'000) m = 100'000'000, ++e10;  // 9.999999995 -> 10
  const std::uint32_t lead = m / 100'000'000;
  const std::uint64_t digits = eight_digits(m - lead * 100'000'000);
  // Significant digits: 9 less the trailing zeros, the word's high zero bytes.
  const int n = 9 - std::countl_zero(digits) / 8;
  *first = '-';
  first += bits >> 63;
  return layout9(first, char('0' + lead), digits + 0x3030303030303030u, n, e10);
}

}  // namespace dicamp::core
