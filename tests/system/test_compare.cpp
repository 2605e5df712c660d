// `dicamp compare A B`: one campaign post-processed twice, the second with every hotspot stress
// doubled. Below the S-N curve's knee (a single-slope curve, no endurance limit, no mean-stress
// correction) Miner's damage goes with the stress to the slope's power, so B / A must be
// 2^m exactly; the polar peaks of the loads are the same; a damaged post.h5 is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "campaign_support.hpp"
#include "cli_runner.hpp"
#include "core/simulation.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;

namespace {

std::string post_config(double pa_per_unit, double slope) {
  char buf[1200];
  std::snprintf(buf, sizeof buf,
                "[post]\nresidual = \"half_cycles\"\n"
                "[[sn_curve]]\nname = \"single\"\nform = \"basquin\"\nstress_pa = 400.0e6\n"
                "cycles = 1.0e4\nslopes = [%.17g]\ntail = \"extrapolate\"\n"
                "[[hotspot]]\nname = \"main_left\"\nchannel = \"gear.main_left.oleo.force\"\n"
                "pa_per_unit = %.17g\nsn_curve = \"single\"\nmean_stress = { rule = \"none\" }\n"
                "[[hotspot]]\nname = \"nose\"\nchannel = \"gear.nose.oleo.force\"\n"
                "pa_per_unit = %.17g\nsn_curve = \"single\"\nmean_stress = { rule = \"none\" }\n"
                "[[polar]]\nname = \"main_left_oleo\"\nchannel = \"gear.main_left.oleo.force\"\n"
                "statistic = \"max\"\nheading_step_deg = 10.0\n",
                slope, pa_per_unit, pa_per_unit);
  return buf;
}

// column `col` of the row whose first field is `key`
std::string csv_cell(const std::string& csv, const std::string& key, int col) {
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ",", 0) != 0) continue;
    std::istringstream f(line);
    std::string cell;
    for (int i = 0; i <= col && std::getline(f, cell, ','); ++i) {
    }
    return cell;
  }
  return "";
}

}  // namespace

TEST(CliCompare, DoubledStressMultipliesDamageByTwoToTheSlope) {
  const std::string dir = scratch_dir("compare");
  write_text(dir + "/campaign.toml", tiny_campaign("compare", 3, 2, 20.0));
  const auto run = run_dicamp("run '" + dir + "/campaign.toml' --out '" + dir + "/out' --jobs 2");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const double slope = 5.0;
  write_text(dir + "/post_a.toml", post_config(2.0e3, slope));
  write_text(dir + "/post_b.toml", post_config(4.0e3, slope));
  for (const char* s : {"a", "b"}) {
    const auto p = run_dicamp("post '" + dir + "/out' --config '" + dir + "/post_" + s +
                              ".toml' --out '" + dir + "/" + s + "'");
    ASSERT_EQ(p.exit_code, 0) << p.out << p.err;
  }
  const auto c = run_dicamp("compare '" + dir + "/a' '" + dir + "/b' -o '" + dir + "/cmp'");
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err;
  const std::string damage = slurp(dir + "/cmp/compare_damage.csv");
  for (const char* h : {"main_left", "nose"}) {
    const double a = std::stod(csv_cell(damage, h, 3)), b = std::stod(csv_cell(damage, h, 4));
    ASSERT_GT(a, 0.0) << damage;
    // 1e-9: the tables carry ten significant digits; the damage itself scales exactly.
    EXPECT_NEAR(b / a, std::pow(2.0, slope), 1e-9 * std::pow(2.0, slope)) << h << "\n" << damage;
    EXPECT_NEAR(std::stod(csv_cell(damage, h, 5)), std::pow(2.0, slope), 1e-8) << damage;
  }
  // The loads are the same campaign's: every polar peak ratio is 1 (headings without a case
  // are NaN in both, and say so).
  const std::string polar = slurp(dir + "/cmp/compare_polar_main_left_oleo.csv");
  std::istringstream in(polar);
  std::string line;
  std::getline(in, line);
  int rows = 0;
  for (; std::getline(in, line);) {
    const std::string ratio = line.substr(line.rfind(',') + 1);
    if (line.find(",nan,nan,") != std::string::npos) {
      EXPECT_EQ(ratio, "nan") << line;
      continue;
    }
    EXPECT_EQ(ratio, "1") << line;
    ++rows;
  }
  EXPECT_GT(rows, 0) << polar;
  EXPECT_NE(slurp(dir + "/cmp/compare.html").find("<section id=\"compare\">"), std::string::npos);

  // The same comparison inside the report: `report out --compare b` with out's own post set
  // (made with post_a.toml) as A.
  ASSERT_EQ(run_dicamp("post '" + dir + "/out' --config '" + dir + "/post_a.toml'").exit_code, 0);
  const auto rep =
      run_dicamp("report '" + dir + "/out' -o '" + dir + "/report.html' --compare '" + dir + "/b'");
  ASSERT_EQ(rep.exit_code, 0) << rep.out << rep.err;
  const std::string html = slurp(dir + "/report.html");
  const std::size_t section = html.find("<section id=\"compare\">");
  ASSERT_NE(section, std::string::npos);
  EXPECT_NE(html.find("<td class=\"k\">main_left</td>", section), std::string::npos);
  EXPECT_NE(html.find("<td class=\"n\">" + csv_cell(damage, "main_left", 5) + "</td>", section),
            std::string::npos)
      << "B / A of compare_damage.csv";
  EXPECT_NE(html.find("class=\"compare-polar\"", section), std::string::npos);
  EXPECT_EQ(html.find("not this report's"), std::string::npos);  // A is the report's own post
  // Provenance of a real run: the campaign file's hash and the results' model revision.
  EXPECT_NE(html.find("<td>campaign file content hash</td><td>fnv1a64:"), std::string::npos);
  EXPECT_NE(html.find("<td>results' model revision</td><td>" +
                      std::to_string(dicamp::core::kModelRevision) + " (6 cases)</td>"),
            std::string::npos);
  // A report made with another post config than out's post set says so beside the comparison.
  const auto other = run_dicamp("report '" + dir + "/out' -o '" + dir + "/r2.html' --config '" +
                                dir + "/post_b.toml' --compare '" + dir + "/a'");
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(slurp(dir + "/r2.html").find("not this report's"), std::string::npos);
  const auto missing =
      run_dicamp("report '" + dir + "/out' -o '" + dir + "/r3.html' --compare '" + dir + "/nope'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no post/post.h5"), std::string::npos) << missing.err;
}

TEST(CliCompare, ADamagedPostSetIsRefusedByName) {
  const std::string dir = scratch_dir("compare_damaged");
  write_text(dir + "/campaign.toml", tiny_campaign("compare_damaged", 2, 1, 4.0));
  ASSERT_EQ(
      run_dicamp("run '" + dir + "/campaign.toml' --out '" + dir + "/out' --jobs 2").exit_code, 0);
  write_text(dir + "/post.toml", post_config(2.0e3, 5.0));
  for (const char* s : {"a", "b"})
    ASSERT_EQ(run_dicamp("post '" + dir + "/out' --config '" + dir + "/post.toml' --out '" + dir +
                         "/" + s + "'")
                  .exit_code,
              0);
  // A byte flipped in the middle of B's post.h5: its seal no longer holds.
  const std::string h5 = dir + "/b/post/post.h5";
  std::fstream f(h5, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(fs::file_size(h5) / 2));
  char byte = 0;
  f.read(&byte, 1);
  f.seekp(static_cast<std::streamoff>(fs::file_size(h5) / 2));
  byte = static_cast<char>(byte ^ 0x5a);
  f.write(&byte, 1);
  f.close();
  const auto c = run_dicamp("compare '" + dir + "/a' '" + dir + "/b' -o '" + dir + "/cmp'");
  EXPECT_NE(c.exit_code, 0);
  EXPECT_NE(c.err.find(h5), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(dir + "/cmp/compare_damage.csv"));
  const auto missing = run_dicamp("compare '" + dir + "/a' '" + dir + "/nope' -o '" + dir + "/c2'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no post/post.h5"), std::string::npos) << missing.err;
}
