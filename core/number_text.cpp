#include "core/number_text.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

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
// stores: what lies past the returned end is scratch. (A branch-free version of the two fixed
// layouts measured 8% slower on a load signal: its extra stores cost more than the branch.)
[[gnu::always_inline]] inline char* layout9(char* out, char lead, std::uint64_t rest, int n,
                                            int e) {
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

// ---- significant9_pair ----------------------------------------------------------------------
//
// significant9_chars for two values at once in SSE2 (every x86-64 has it; elsewhere two
// calls): the scaling, rounding and digit split are the same steps, one instruction for both
// lanes. The per-cycle table (four values a row) is written in about 0.57 of the CPU time of
// one value a call (bench_rainflow's speedup_cpu 1.75 at load 1.5, both in one run). The
// scaling multiplies by a power of ten, an exact one for 10^0..10^22 and the correctly rounded
// reciprocal below: within 2.3e-16 relative, 4.5e-16 after the decade step's 0.1, 4.5e-7
// absolute on s < 1e9, still far inside kTieMargin. Anything either lane cannot do on the fast
// path (a decade outside it, a near-tie, a carry into 10^9) sends both lanes to
// significant9_chars, so the text is the same as two calls, value for value.

namespace {

[[gnu::noinline, gnu::cold]] char* scalar_pair(char* out, double x, double y, char x_end,
                                               char y_end) {
  out = significant9_chars(out, x);
  *out++ = x_end;
  out = significant9_chars(out, y);
  *out++ = y_end;
  return out;
}

#if defined(__SSE2__) && defined(__x86_64__)

constexpr auto kScale = [] {  // kScale[kMaxE10 - e10] = 10^(8 - e10)
  std::array<double, kMaxE10 - kMinE10 + 1> t{};
  for (int k = 8 - kMaxE10; k <= 8 - kMinE10; ++k)
    t[static_cast<std::size_t>(k - (8 - kMaxE10))] = k >= 0 ? kPow10[k] : 1.0 / kPow10[-k];
  return t;
}();

int decade_estimate(std::uint64_t bits) {
  const int e2 = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  return (e2 * 78913) >> 18;
}

bool on_fast_path(int e10) {
  return static_cast<unsigned>(e10 - kMinE10) <= static_cast<unsigned>(kMaxE10 - kMinE10);
}

// Lanes 0 and 1 of the leading digits and the eight that follow, as in eight_digits: the two
// 4-digit halves by a 64-bit multiply-shift, then 2-digit and 1-digit parts in 16-bit lanes
// (x / 100 = (x 5243) >> 19 for x < 43699, y / 10 = (y 6554) >> 16 for y < 16389).
struct DigitPair {
  __m128i lead;  // 64-bit lanes
  // Bytes 0-7 the first value's eight digits (its first digit lowest), bytes 8-15 the second's.
  __m128i digits;
};

DigitPair split_digits(__m128i m32) {
  const __m128i m = _mm_unpacklo_epi32(m32, _mm_setzero_si128());  // 64-bit lanes
  const __m128i lead = _mm_srli_epi64(_mm_mul_epu32(m, _mm_set1_epi32(1441151881)), 57);
  const __m128i rest = _mm_sub_epi64(m, _mm_mul_epu32(lead, _mm_set1_epi32(100'000'000)));
  const __m128i hi = _mm_srli_epi64(_mm_mul_epu32(rest, _mm_set1_epi32(109951163)), 40);
  const __m128i lo = _mm_sub_epi64(rest, _mm_mul_epu32(hi, _mm_set1_epi32(10'000)));
  const __m128i quads = _mm_or_si128(hi, _mm_slli_epi64(lo, 32));  // 32-bit lanes < 10^4
  const __m128i q100 = _mm_srli_epi16(_mm_mulhi_epu16(quads, _mm_set1_epi16(5243)), 3);
  // x - 100 q as one multiply-add of the 16-bit pair (x, q) by (1, -100): GCC spells a
  // multiply by a constant as shifts and adds, three times the instructions.
  const __m128i r100 = _mm_madd_epi16(_mm_or_si128(quads, _mm_slli_epi32(q100, 16)),
                                      _mm_set1_epi32(static_cast<int>(0xFF9C0001u)));
  const __m128i pairs = _mm_or_si128(q100, _mm_slli_epi32(r100, 16));  // 16-bit lanes < 100
  const __m128i q10 = _mm_mulhi_epu16(pairs, _mm_set1_epi16(6554));
  const __m128i r10 = _mm_sub_epi16(pairs, _mm_mullo_epi16(q10, _mm_set1_epi16(10)));
  return {lead, _mm_or_si128(q10, _mm_slli_epi16(r10, 8))};
}

[[gnu::always_inline]] inline char* place(char* out, std::uint64_t bits, int lead,
                                          std::uint64_t digits, int e10, char end) {
  // 9 less the high zero bytes; 2 digits + 1 has the bit width of digits and is never zero
  // (countl_zero's test for zero costs as much as the count).
  const int n = 1 + (70 - __builtin_clzll(2 * digits + 1)) / 8;
  *out = '-';
  out += bits >> 63;
  out = layout9(out, char('0' + lead), digits + 0x3030303030303030u, n, e10);
  *out++ = end;
  return out;
}

#endif

}  // namespace

char* significant9_pair(char* out, double x, double y, char x_end, char y_end) {
#if defined(__SSE2__) && defined(__x86_64__)
  const auto bx = std::bit_cast<std::uint64_t>(x), by = std::bit_cast<std::uint64_t>(y);
  int ex = decade_estimate(bx), ey = decade_estimate(by);
  if (!on_fast_path(ex) || !on_fast_path(ey)) return scalar_pair(out, x, y, x_end, y_end);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
  const __m128d a = _mm_and_pd(_mm_set_pd(y, x), abs_mask);
  __m128d s = _mm_mul_pd(a, _mm_set_pd(kScale[static_cast<std::size_t>(kMaxE10 - ey)],
                                       kScale[static_cast<std::size_t>(kMaxE10 - ex)]));
  const __m128d up = _mm_cmpge_pd(s, _mm_set1_pd(1e9));
  s = _mm_mul_pd(s,
                 _mm_or_pd(_mm_and_pd(up, _mm_set1_pd(0.1)), _mm_andnot_pd(up, _mm_set1_pd(1.0))));
  const int up_bits = _mm_movemask_pd(up);
  ex += up_bits & 1, ey += up_bits >> 1;
  const __m128i truncated = _mm_cvttpd_epi32(s);  // s < 1e9 < 2^31
  const __m128d off = _mm_sub_pd(_mm_sub_pd(s, _mm_cvtepi32_pd(truncated)), _mm_set1_pd(0.5));
  if (_mm_movemask_pd(_mm_cmplt_pd(_mm_and_pd(off, abs_mask), _mm_set1_pd(kTieMargin))))
    return scalar_pair(out, x, y, x_end, y_end);
  // Round up past one half (ties went to the scalar path): subtract the all-ones mask of the
  // lanes that do (dwords 0 and 2 of the 64-bit lanes).
  const __m128i rounds = _mm_castpd_si128(_mm_cmpgt_pd(off, _mm_setzero_pd()));
  const __m128i m = _mm_sub_epi32(truncated, _mm_shuffle_epi32(rounds, _MM_SHUFFLE(3, 3, 2, 0)));
  if (_mm_movemask_epi8(_mm_cmpeq_epi32(m, _mm_set1_epi32(1'000'000'000))) & 0xff)
    return scalar_pair(out, x, y, x_end, y_end);  // 9.999999995 -> 10: a new decade
  const DigitPair d = split_digits(m);
  const auto dx = static_cast<std::uint64_t>(_mm_cvtsi128_si64(d.digits));
  const auto dy =
      static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(d.digits, d.digits)));
  out = place(out, bx, _mm_cvtsi128_si32(d.lead), dx, ex, x_end);
  return place(out, by, _mm_extract_epi16(d.lead, 4), dy, ey, y_end);
#else
  return scalar_pair(out, x, y, x_end, y_end);
#endif
}

}  // namespace dicamp::core
