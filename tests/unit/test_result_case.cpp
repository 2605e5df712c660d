// The /case group of a result file (campaign/io/result_schema.hpp): what the run writes is what
// post reads back, field by field, with the parameters as typed attributes; and a file without
// the group (a result of a dicamp before it) is refused by name instead of read as an empty case.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

std::string scratch(const std::string& name) {
  const std::string dir = std::string(DICAMP_TEST_TMP) + "/result_case";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

result_schema::ResultCase sample_case() {
  result_schema::ResultCase c;
  c.id = "0123456789abcdef";
  c.wave_seed = (std::uint64_t{1} << 62) - 7;  // the largest wave seeds a campaign derives
  c.weight = 1.0 / 3.0;
  c.exposure_s_per_cycle = 150.0 / 7.0;
  c.phases = "launch_1+recovery_2";
  c.levels = {{"sea_state", "5"}, {"heading", "120"}, {"speed", "15"}};
  c.sea_state = std::string(1, '5');  // (not = "5": GCC 12 warns falsely on that assignment)
  c.heading_deg = 120.0;
  c.speed_kn = 15.0;
  using P = result_schema::CaseParameter;
  c.parameters = {{P::number, "motion.heading_deg", 0, 120.0, ""},
                  {P::integer, "solver.max_steps", 100000000, 0.0, ""},
                  {P::text, "operation.brakes", 0, 0.0, "on"}};
  return c;
}

TEST(ResultCase, WhatTheRunWritesIsWhatPostReads) {
  const std::string path = scratch("case.h5");
  const auto c = sample_case();
  {
    H5Writer w(path);
    result_schema::write_result_case(w, c);
    w.close();
  }
  H5Reader r(path);
  const auto back = result_schema::read_result_case(r);
  EXPECT_EQ(back.id, c.id);
  EXPECT_EQ(back.wave_seed, c.wave_seed);
  EXPECT_EQ(back.weight, c.weight);  // bit for bit: weights sum to the campaign's design life
  EXPECT_EQ(back.exposure_s_per_cycle, c.exposure_s_per_cycle);
  EXPECT_EQ(back.phases, c.phases);
  EXPECT_EQ(back.levels, c.levels);
  EXPECT_EQ(back.levels_text(), c.levels_text());
  EXPECT_EQ(back.sea_state, "5");
  EXPECT_EQ(back.heading_deg, 120.0);
  EXPECT_EQ(back.speed_kn, 15.0);
  // The parameters are typed attributes of /case/parameters, readable without parsing text.
  const std::string params = result_schema::kCaseParameters.path;
  EXPECT_EQ(r.attr_double(params, "motion.heading_deg"), 120.0);
  EXPECT_EQ(r.attr_int(params, "solver.max_steps"), 100000000);
  EXPECT_EQ(r.attr_string(params, "operation.brakes"), "on");
}

TEST(ResultCase, AFileWithoutTheGroupIsRefusedByName) {
  const std::string path = scratch("old.h5");
  {
    H5Writer w(path);
    w.write("/summary/peak", std::vector<double>{1.0});
    w.close();
  }
  H5Reader r(path);
  try {
    (void)result_schema::read_result_case(r);
    FAIL() << "read a file without /case";
  } catch (const RunError& e) {
    std::string expected = path;  // (appended, not concatenated: GCC 12 warns falsely on the +)
    expected.append(": no /case group");
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dicamp::campaign
