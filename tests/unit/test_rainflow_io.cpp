// The per-cycle table (campaign::CycleTableWriter) written and read back: 9 significant digits
// (core::significant9_chars) bring every value back within 5e-9 relative, half a unit of the
// 9th digit; counts (1 and 0.5, written as literals) and sample indices (integers) come back
// exactly; the text of a value with at most 9 significant digits is its shortest form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "campaign/io/csv_io.hpp"
#include "campaign/io/rainflow_io.hpp"
#include "postproc/rainflow.hpp"

namespace fs = std::filesystem;
using namespace dicamp;

namespace {

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(DICAMP_TEST_TMP) / "rainflow_io";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Turning points of every sign and of magnitudes 1e-20 .. 1e20 (both the formatter's fast
// path and its std::to_chars fallback), each cycle a full or a half one.
std::vector<postproc::Cycle> random_cycles(std::size_t n) {
  std::uint64_t s = 0x2545F4914F6CDD1Du;
  auto uniform = [&] {
    s ^= s >> 12, s ^= s << 25, s ^= s >> 27;
    return static_cast<double>((s * 0x2545F4914F6CDD1Du) >> 11) * 0x1.0p-53;
  };
  std::vector<postproc::Cycle> cycles;
  for (std::size_t i = 0; i < n; ++i) {
    const double scale = std::pow(10.0, std::floor(40.0 * uniform()) - 20.0);
    const double from = (2.0 * uniform() - 1.0) * scale, to = (2.0 * uniform() - 1.0) * scale;
    cycles.push_back(postproc::make_cycle(from, to, uniform() < 0.5 ? 0.5 : 1.0));
  }
  return cycles;
}

void expect_within_9_digits(double back, double v) {
  EXPECT_LE(std::abs(back - v), 5.0000001e-9 * std::abs(v)) << back << " for " << v;
}

}  // namespace

TEST(CycleTable, WrittenTableReadsBackWithinNineSignificantDigits) {
  const auto cycles = random_cycles(20000);
  for (const bool with_index : {false, true}) {
    SCOPED_TRACE(with_index ? "with index" : "without index");
    const std::string path = scratch(with_index ? "indexed.csv" : "plain.csv");
    campaign::CycleTableWriter w(path, with_index);
    for (std::size_t i = 0; i < cycles.size(); ++i)
      if (with_index)
        w.add(cycles[i], 3 * i, 3 * i + 1'000'000'007);
      else
        w.add(cycles[i]);
    w.commit();
    EXPECT_EQ(w.rows(), cycles.size());
    const auto t = campaign::read_numeric_csv(path);
    ASSERT_EQ(t.header.size(), with_index ? 7u : 5u);
    ASSERT_EQ(t.rows.size(), cycles.size());
    for (std::size_t i = 0; i < cycles.size(); ++i) {
      const auto& r = t.rows[i];
      expect_within_9_digits(r[0], cycles[i].range);
      expect_within_9_digits(r[1], cycles[i].mean);
      EXPECT_EQ(r[2], cycles[i].count);
      expect_within_9_digits(r[3], cycles[i].from);
      expect_within_9_digits(r[4], cycles[i].to);
      if (with_index) {
        EXPECT_EQ(r[5], static_cast<double>(3 * i));
        EXPECT_EQ(r[6], static_cast<double>(3 * i + 1'000'000'007));
      }
    }
  }
}

TEST(CycleTable, ShortValuesKeepTheirShortestText) {
  const std::string path = scratch("short.csv");
  campaign::CycleTableWriter w(path, true);
  w.add(postproc::make_cycle(-2.0, 1.0, 0.5), 0, 1);
  w.add(postproc::make_cycle(0.125, -1e-5, 1.0), 7, 12);
  w.add(postproc::make_cycle(1e9, 2.5e9, 1.0), 13, 14);
  w.commit();
  EXPECT_EQ(slurp(path),
            "range,mean,count,from,to,from_index,to_index\n"
            "3,-0.5,0.5,-2,1,0,1\n"
            "0.12501,0.062495,1,0.125,-1e-05,7,12\n"
            "1.5e+09,1.75e+09,1,1e+09,2.5e+09,13,14\n");
}
