// The report's sections beyond the post tables (issue 16): damage contributions (they sum to
// the hotspot's total; a two-case hand example), the worst cases' time series around the peak
// (a case without time series is said, not a failure), the limits' verdicts and provenance.
// In process, on synthetic case folders (post_support.hpp); the compare section and the
// rendering in Chromium: test_compare.cpp, test_report_browser.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numeric>

#include "campaign/io/atomic_file.hpp"
#include "campaign/post/post.hpp"
#include "campaign/post/post_contributions.hpp"
#include "campaign/post/report.hpp"
#include "core/simulation.hpp"
#include "tests/system/cli_runner.hpp"
#include "tests/system/post_support.hpp"

namespace dicamp::test {
namespace {

using campaign::damage_contributions;
using campaign::HotspotContributions;

// A single-slope S-N curve without endurance limit or mean-stress correction: Miner's damage
// of a cycle goes with its stress range to the power m = 5 exactly.
std::string power_law_toml(const std::string& miner = "original") {
  return "[post]\nworst_cases = 3\n"
         "[[sn_curve]]\nname = \"single\"\nform = \"basquin\"\nstress_pa = 400.0e6\n"
         "cycles = 1.0e4\nslopes = [5.0]\n" +
         std::string(miner == "consistent"
                         ? "tail = \"endurance_limit\"\nendurance_stress_pa = 5.0e6\n"
                         : "tail = \"extrapolate\"\n") +
         "[[hotspot]]\nname = \"lug\"\nchannel = \"load\"\npa_per_unit = 1.0e4\n"
         "sn_curve = \"single\"\nmean_stress = { rule = \"none\" }\nminer = \"" +
         miner + "\"\n";
}

std::vector<double> cycles_of(double amplitude) {
  std::vector<double> x;
  for (int k = 0; k < 40; ++k) x.insert(x.end(), {0.0, amplitude * (1 + k % 3)});
  x.push_back(0.0);
  return x;
}

campaign::PostResult post_of(const std::string& dir, const std::string& toml) {
  write_text(dir + "/post.toml", toml);
  const campaign::PostConfig cfg = campaign::read_post_config(dir + "/post.toml");
  return campaign::run_post(dir, cfg);
}

// Two cases: A (sea state 3, heading 0, weight 2) and B (sea state 5, heading 90, weight 1)
// with A's load history doubled. Damage goes with the range to the 5th power, exposure with
// the weight: D_B / D_A = 2^5 / 2 = 16, so B carries 16/17 of the damage, A 1/17, in every
// factor that tells them apart.
TEST(ReportContent, TwoCaseHandExampleSharesAreTheWeightedPowerLaw) {
  const std::string dir = scratch_dir("report_hand");
  SyntheticCase a, b;
  a.id = "a";
  a.weight = 2.0;
  a.sea_state = "3";
  a.heading_deg = 0.0;
  a.speed_kn = 5.0;
  a.turning_points = cycles_of(1000.0);
  b.id = "b";
  b.sea_state = "5";
  b.heading_deg = 90.0;
  b.speed_kn = 15.0;
  b.turning_points = cycles_of(2000.0);
  write_synthetic_case(dir, a);
  write_synthetic_case(dir, b);
  const campaign::PostResult r = post_of(dir, power_law_toml());
  const std::vector<HotspotContributions> hc = damage_contributions(r);
  ASSERT_EQ(hc.size(), 1u);
  ASSERT_EQ(hc[0].factors.size(), 4u);  // sea state, heading, speed, phase (no other axis)
  for (std::size_t f = 0; f < 3; ++f) {
    const auto& levels = hc[0].factors[f].levels;
    ASSERT_EQ(levels.size(), 2u) << hc[0].factors[f].factor;
    // 1e-12: the shares are ratios of sums of the same per-case terms; pow(2 S, 5) / pow(S, 5)
    // is 32 to a few ulps.
    EXPECT_NEAR(levels[0].share, 1.0 / 17.0, 1e-12) << hc[0].factors[f].factor;
    EXPECT_NEAR(levels[1].share, 16.0 / 17.0, 1e-12) << hc[0].factors[f].factor;
  }
  EXPECT_EQ(hc[0].factors[1].levels[0].level, "0");  // headings in numeric order
  EXPECT_EQ(hc[0].factors[1].levels[1].level, "90");
  ASSERT_EQ(hc[0].factors[3].levels.size(), 1u);  // one phase: all the damage
  EXPECT_NEAR(hc[0].factors[3].levels[0].share, 1.0, 1e-12);
  // The grid: sea state 3 at heading 0, sea state 5 at heading 90, nothing elsewhere.
  ASSERT_EQ(hc[0].grid_share.size(), 4u);
  EXPECT_NEAR(hc[0].grid_share[0], 1.0 / 17.0, 1e-12);
  EXPECT_EQ(hc[0].grid_share[1], 0.0);
  EXPECT_EQ(hc[0].grid_share[2], 0.0);
  EXPECT_NEAR(hc[0].grid_share[3], 16.0 / 17.0, 1e-12);
}

// Eight cases over two sea states and four headings: every factor's levels sum to the
// hotspot's design-life damage as post totals it.
TEST(ReportContent, ContributionsSumToTheHotspotTotal) {
  const std::string dir = scratch_dir("report_sum");
  int k = 0;
  for (const char* ss : {"3", "5"})
    for (double h : {0.0, 60.0, 120.0, 180.0}) {
      SyntheticCase c;
      c.id = std::string("c").append(std::to_string(k++));
      c.sea_state = ss;
      c.heading_deg = h;
      c.speed_kn = k % 2 ? 5.0 : 15.0;
      c.weight = 0.5 + 0.25 * k;
      c.more_levels = {{"misalignment", k % 3 ? "0" : "30"}};
      c.turning_points = cycles_of(500.0 + 100.0 * k);
      write_synthetic_case(dir, c);
    }
  const campaign::PostResult r = post_of(dir, power_law_toml());
  const double total = r.hotspots.at(0).life.damage;
  ASSERT_GT(total, 0.0);
  const auto hc = damage_contributions(r);
  ASSERT_EQ(hc[0].factors.size(), 5u);  // and the misalignment axis
  EXPECT_EQ(hc[0].factors[4].factor, "misalignment");
  // 1e-12: the same terms summed in another order (rounding of at most 8 additions).
  EXPECT_NEAR(hc[0].case_sum, total, 1e-12 * total);
  for (const auto& f : hc[0].factors) {
    double d = 0.0, share = 0.0;
    for (const auto& l : f.levels) d += l.damage, share += l.share;
    EXPECT_NEAR(d, total, 1e-12 * total) << f.factor;
    EXPECT_NEAR(share, 1.0, 1e-12) << f.factor;
  }
  const double grid = std::accumulate(hc[0].grid_share.begin(), hc[0].grid_share.end(), 0.0);
  EXPECT_NEAR(grid, 1.0, 1e-12);
  // The consistent rule's total is not a sum over cases: the report says so.
  write_text(dir + "/post_c.toml", power_law_toml("consistent"));
  const auto cfg = campaign::read_post_config(dir + "/post_c.toml");
  const std::string html = campaign::render_report(campaign::run_post(dir, cfg), cfg);
  EXPECT_NE(html.find("consistent Miner rule, which is not a sum over cases"), std::string::npos);
}

// A load series 0..100 s at 2 Hz with its largest value at t = 50 s.
std::vector<double> series_time() {
  std::vector<double> t;
  for (int i = 0; i <= 200; ++i) t.push_back(0.5 * i);
  return t;
}
std::vector<double> series_load(const std::vector<double>& t, double peak, double at = 50.0) {
  std::vector<double> v;
  for (double x : t) v.push_back(x == at ? peak : 100.0 * std::sin(x));
  return v;
}

TEST(ReportContent, WorstCasesShowTheirTimeSeriesAroundThePeakOrSayTheyHaveNone) {
  const std::string dir = scratch_dir("report_series");
  SyntheticCase with, other, none;
  with.id = "with";
  with.turning_points = cycles_of(3000.0);
  with.series_t = series_time();
  with.series = {{"load", series_load(with.series_t, 5000.0)},
                 {"aircraft.slide_distance", std::vector<double>(with.series_t.size(), 0.01)}};
  other.id = "other";  // stores other channels only: centred on the one of the load's unit
  other.heading_deg = 90.0;
  other.turning_points = cycles_of(2000.0);
  other.series_t = series_time();
  other.series = {{"aircraft.slide_distance", series_load(other.series_t, 0.2)},
                  {"side_load", series_load(other.series_t, 3000.0, 60.0)}};
  none.id = "none";
  none.heading_deg = 180.0;
  none.turning_points = cycles_of(1000.0);
  for (const auto& c : {with, other, none}) write_synthetic_case(dir, c);
  write_text(dir + "/post.toml", power_law_toml());
  const auto cfg = campaign::read_post_config(dir + "/post.toml");
  const std::string html = campaign::render_report(campaign::run_post(dir, cfg), cfg);
  ASSERT_NE(html.find("<section id=\"worst-series\">"), std::string::npos);
  // The kReportWindowS = 40 s window around t = 50 s (the file says no peak_window_s).
  EXPECT_NE(html.find("#1 with: sea state 5, heading 0 deg, speed 0 kn, phase all"),
            std::string::npos);
  EXPECT_NE(html.find("The 40 s from t = 30 to 70 s around the peak of load (5000 at t = 50 s)"),
            std::string::npos)
      << html.substr(html.find("worst-series"), 3000);
  EXPECT_NE(html.find("around the peak of side_load (3000 at t = 60 s); the hotspot's channel "
                      "load is not stored as a time series"),
            std::string::npos);
  EXPECT_NE(html.find("#3 none: sea state 5, heading 180 deg"), std::string::npos);
  EXPECT_NE(html.find("no time series stored"), std::string::npos);
}

// Every stored copy of `from` (its 8 bytes) in `file` becomes `to`: damage in the data, which
// HDF5 reads without complaint. Returns how many it changed.
int overwrite_double(const std::string& file, double from, double to) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  char a[8], b[8];
  std::memcpy(a, &from, 8), std::memcpy(b, &to, 8);
  int n = 0;
  for (std::size_t at = bytes.find(std::string_view(a, 8)); at != std::string::npos;
       at = bytes.find(std::string_view(a, 8), at + 8), ++n) {
    f.seekp(static_cast<std::streamoff>(at));
    f.write(b, 8);
  }
  return n;
}

// A case file damaged after post checked it (the report is another step, maybe another day):
// its peak window is not plotted from the damaged samples; the report says the file is damaged.
// Before the report checked seals itself it plotted "7777 at t = 50 s" as if it were data.
TEST(ReportContent, AWorstCaseFileDamagedAfterPostIsNamedNotPlotted) {
  const std::string dir = scratch_dir("report_series_damaged");
  SyntheticCase with;
  with.id = "with";
  with.turning_points = cycles_of(3000.0);
  with.series_t = series_time();
  with.series = {{"load", series_load(with.series_t, 5000.0)}};
  write_synthetic_case(dir, with);
  write_text(dir + "/post.toml", power_law_toml());
  const auto cfg = campaign::read_post_config(dir + "/post.toml");
  const campaign::PostResult result = campaign::run_post(dir, cfg);
  ASSERT_GE(overwrite_double(dir + "/cases/with.h5", 5000.0, 7777.0), 1);
  const std::string html = campaign::render_report(result, cfg);
  EXPECT_EQ(html.find("7777"), std::string::npos);
  EXPECT_NE(html.find("with.h5: damaged or unsealed"), std::string::npos)
      << html.substr(html.find("worst-series"), 2000);
}

TEST(ReportContent, SummaryStatesVerdictsAndProvenanceTheHashes) {
  const std::string dir = scratch_dir("report_summary");
  for (int k = 0; k < 4; ++k) {
    SyntheticCase c;
    c.id = std::string("s").append(std::to_string(k));
    c.heading_deg = 60.0 * k;
    c.turning_points = cycles_of(1000.0);
    c.slide = 0.01 * k;
    c.slide_limit_m = 0.015;  // cases 2 and 3 exceed it
    c.dicamp_version = "0.1.0";
    c.model_revision = core::kModelRevision;
    write_synthetic_case(dir, c);
  }
  write_text(dir + "/post.toml", power_law_toml());
  const auto cfg = campaign::read_post_config(dir + "/post.toml");
  const auto r = campaign::run_post(dir, cfg);
  const std::string html = campaign::render_report(r, cfg, {"", "2026-12-17 08:00:00 UTC"});
  ASSERT_NE(html.find("<section id=\"summary\">"), std::string::npos);
  EXPECT_LT(html.find("<section id=\"summary\">"), html.find("<h2>Plots"));  // at the top
  EXPECT_NE(html.find("<td class=\"k\">lug</td><td class=\"k\">load</td>"), std::string::npos);
  EXPECT_NE(html.find("meets the design life of 25 years"), std::string::npos);
  // aircraft.slide_distance, max 0.015: 2 of 4 cases exceed, the highest value 0.03.
  EXPECT_NE(html.find("<td>aircraft.slide_<wbr>distance</td><td class=\"n\">-1000</td><td "
                      "class=\"n\">0.015</td><td class=\"n\">2</td><td class=\"n\">4</td><td "
                      "class=\"n\">0</td><td class=\"n\">0.03</td>"),
            std::string::npos)
      << html.substr(html.find("<section id=\"summary\">"), 2500);
  ASSERT_NE(html.find("<section id=\"provenance\">"), std::string::npos);
  EXPECT_NE(html.find("<td>post config content hash</td><td>" +
                      campaign::bytes_checksum(slurp(dir + "/post.toml")) + "</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>results' model revision</td><td>" +
                      std::to_string(core::kModelRevision) + " (4 cases)</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>results written by</td><td>dicamp 0.1.0 (4 cases)</td>"),
            std::string::npos);
  EXPECT_NE(html.find("2026-12-17 08:00:00 UTC by this report"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

}  // namespace
}  // namespace dicamp::test
