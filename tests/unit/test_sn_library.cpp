// The S-N curve library (configs/sn_curves.toml, campaign/post/sn_library.hpp,
// postproc/sn_standard.hpp): every curve at two points against the cited tables, the fatigue
// limits and knees, the thickness effect, and post.toml's library names.
//
// Expected values are the tables transcribed here a second time, independently of the data
// file: [DNVRPC203] tables 2-1 (air), 2-2 (seawater, cathodic protection) and 2-4 (free
// corrosion), section 2.4.3 (thickness); [EN1993-1-9] section 7.1 (eqs. 7.1-7.3, figures 7.1
// and 7.2). The log a, m and fatigue-limit columns equal [FATPACK]'s transcription digit for
// digit (its DNVGL RP-C203 example notebook); the k column is the tables' alone.
// Tolerances: 1e-6 relative on N where the expected value is the table's own line
// (10^(log a - m log S)) evaluated in double: the conversion to amplitudes and Pa and the
// knee placement cost a few ulp; 1e-6 catches any transcription error (one digit of log a is
// 0.23% in N). The tables' fatigue limits (rounded to 0.01 MPa) are compared at 5e-4: the
// rounding of log a to three decimals moves S(1e7) by up to 0.001/5 in log10 S (0.05%).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign/post/post.hpp"
#include "campaign/post/sn_library.hpp"
#include "core/error.hpp"

namespace cp = dicamp::campaign;
namespace pp = dicamp::postproc;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct DnvRow {
  const char* curve;
  double m1, log_a1, m2, log_a2, limit_mpa, k, t_ref_mm;
};

// Table 2-1 (air); table 2-2 differs in log a1 only (and its knee at 1e6), given beside.
const DnvRow kAir[] = {
    {"B1", 4, 15.117, 5, 17.146, 106.97, 0.00, 25},
    {"B2", 4, 14.885, 5, 16.856, 93.59, 0.00, 25},
    {"C", 3, 12.592, 5, 16.320, 73.10, 0.05, 25},
    {"C1", 3, 12.449, 5, 16.081, 65.50, 0.10, 25},
    {"C2", 3, 12.301, 5, 15.835, 58.48, 0.15, 25},
    {"D", 3, 12.164, 5, 15.606, 52.63, 0.20, 25},
    {"E", 3, 12.010, 5, 15.350, 46.78, 0.20, 25},
    {"F", 3, 11.855, 5, 15.091, 41.52, 0.25, 25},
    {"F1", 3, 11.699, 5, 14.832, 36.84, 0.25, 25},
    {"F3", 3, 11.546, 5, 14.576, 32.75, 0.25, 25},
    {"G", 3, 11.398, 5, 14.330, 29.24, 0.25, 25},
    {"W1", 3, 11.261, 5, 14.101, 26.32, 0.25, 25},
    {"W2", 3, 11.107, 5, 13.845, 23.39, 0.25, 25},
    {"W3", 3, 10.970, 5, 13.617, 21.05, 0.25, 25},
    {"T", 3, 12.164, 5, 15.606, 52.63, 0.25, 16},
    {"T-SCF>10", 3, 12.164, 5, 15.606, 52.63, 0.30, 16},
};
const double kCpLogA1[] = {14.917, 14.685, 12.192, 12.049, 11.901, 11.764, 11.610, 11.455,
                           11.299, 11.146, 10.998, 10.861, 10.707, 10.570, 11.764, 11.764};
// Table 2-4: log a (m = 3).
const double kFreeCorrosionLogA[] = {12.436, 12.262, 12.115, 11.972, 11.824, 11.687,
                                     11.533, 11.378, 11.222, 11.068, 10.921, 10.784,
                                     10.630, 10.493, 11.687, 11.687};
// Table 2-4's thickness exponents: C and C1 are 0.15 in seawater without protection, not the
// 0.05 and 0.10 of tables 2-1 and 2-2 (as [EQUINORFAT] transcribes table 2-4). Before: the air
// values, copied.
const double kFreeCorrosionK[] = {0.00, 0.00, 0.15, 0.15, 0.15, 0.20, 0.20, 0.25,
                                  0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.30};

const cp::SnLibraryEntry& entry(const std::string& id) {
  const cp::SnLibraryEntry* e = cp::find_library_curve(id);
  if (e == nullptr) throw std::runtime_error("no library curve " + id);
  return *e;
}

// Cycles at a stress range in MPa on dicamp's curve (amplitudes in Pa).
double cycles_at_range(const pp::SnCurve& c, double range_mpa) {
  return pp::cycles_to_failure(c, 0.5 * range_mpa * 1e6);
}

double line(double log_a, double m, double range_mpa) {
  return std::pow(10.0, log_a - m * std::log10(range_mpa));
}

void expect_rel(double actual, double expected, double rel, const std::string& what) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << what;
}

// Two points, one on each line (twice and half the fatigue limit lie above and below both
// knees), the fatigue limit and the knee.
void check_two_lines(const std::string& id, double m1, double log_a1, double m2, double log_a2,
                     double limit_mpa, double knee) {
  SCOPED_TRACE(id);
  const cp::SnLibraryEntry& e = entry(id);
  const pp::SnCurve c = cp::make_library_curve(e);
  ASSERT_FALSE(pp::validate(c));
  expect_rel(cycles_at_range(c, 2.0 * limit_mpa), line(log_a1, m1, 2.0 * limit_mpa), 1e-6,
             "line 1");
  expect_rel(cycles_at_range(c, 0.5 * limit_mpa), line(log_a2, m2, 0.5 * limit_mpa), 1e-6,
             "line 2");
  expect_rel(2.0 * pp::stress_at_cycles(c, 1e7) / 1e6, limit_mpa, 5e-4, "fatigue limit at 1e7");
  // DNV's knee (1e7 in air, 1e6 with cathodic protection) where the rounded lines cross:
  // within 0.002 decades (0.5%).
  ASSERT_EQ(c.cycles.size(), 2u);  // the anchor on line 1 and the knee
  EXPECT_NEAR(std::log10(c.cycles[1]), std::log10(knee), 2e-3);
  EXPECT_EQ(e.nominal_knee_cycles, knee);
  // No cut-off: the m2 line continues (DNV-RP-C203 2.4.1 for variable amplitude).
  EXPECT_TRUE(std::isfinite(cycles_at_range(c, 1.0)));
}

}  // namespace

TEST(SnLibrary, HoldsEveryCurveOfTheCitedTables) {
  // 16 DNV curves x 3 environments, 14 EN 1993-1-9 direct-stress and 2 shear categories.
  EXPECT_EQ(cp::sn_library().size(), 16u * 3u + 14u + 2u);
  for (const auto& e : cp::sn_library()) EXPECT_TRUE(cp::is_library_name(e.id)) << e.id;
}

TEST(SnLibrary, DnvInAirMatchesTable21AtTwoPoints) {
  for (const DnvRow& r : kAir)
    check_two_lines(std::string("DNV-RP-C203:") + r.curve + ":air", r.m1, r.log_a1, r.m2, r.log_a2,
                    r.limit_mpa, 1e7);
}

TEST(SnLibrary, DnvInSeawaterWithCathodicProtectionMatchesTable22AtTwoPoints) {
  for (std::size_t i = 0; i < std::size(kAir); ++i) {
    const DnvRow& r = kAir[i];
    check_two_lines(std::string("DNV-RP-C203:") + r.curve + ":seawater_cp", r.m1, kCpLogA1[i], r.m2,
                    r.log_a2, r.limit_mpa, 1e6);
  }
}

TEST(SnLibrary, DnvFreeCorrosionMatchesTable24AtTwoPoints) {
  for (std::size_t i = 0; i < std::size(kAir); ++i) {
    const std::string id = std::string("DNV-RP-C203:") + kAir[i].curve + ":free_corrosion";
    SCOPED_TRACE(id);
    const pp::SnCurve c = cp::make_library_curve(entry(id));
    for (double s : {200.0, 20.0})
      expect_rel(cycles_at_range(c, s), line(kFreeCorrosionLogA[i], 3.0, s), 1e-6, "m = 3 line");
    EXPECT_EQ(c.endurance_stress_pa, 0.0);  // no fatigue limit in free corrosion
  }
}

TEST(SnLibrary, DnvThicknessExponentsAndReferenceThicknessesMatchTheTables) {
  for (const char* env : {":air", ":seawater_cp", ":free_corrosion"})
    for (std::size_t i = 0; i < std::size(kAir); ++i) {
      const DnvRow& r = kAir[i];
      const cp::SnLibraryEntry& e = entry(std::string("DNV-RP-C203:") + r.curve + env);
      const double k = std::string(env) == ":free_corrosion" ? kFreeCorrosionK[i] : r.k;
      EXPECT_EQ(e.lines.thickness_exponent, k) << e.id;
      EXPECT_EQ(e.lines.reference_thickness_mm, r.t_ref_mm) << e.id;
    }
}

TEST(SnLibrary, ThicknessCorrectionScalesTheStressAboveTheReferenceThickness) {
  // DNV-RP-C203 eq. (2.4.3): log N = log a - m log(S (t / 25)^k); D: k = 0.2.
  const cp::SnLibraryEntry& d = entry("DNV-RP-C203:D:air");
  const pp::SnCurve thick = cp::make_library_curve(d, 50.0);
  const double f = std::pow(2.0, 0.2);
  expect_rel(cycles_at_range(thick, 100.0), line(12.164, 3.0, 100.0 * f), 1e-6, "D, 50 mm, line 1");
  expect_rel(cycles_at_range(thick, 30.0), line(15.606, 5.0, 30.0 * f), 1e-6, "D, 50 mm, line 2");
  expect_rel(pp::standard_cycles(d.lines, 100.0, 50.0), line(12.164, 3.0, 100.0 * f), 1e-12, "");
  // At or below t_ref: no effect (no credit for thin plates).
  const pp::SnCurve thin = cp::make_library_curve(d, 16.0);
  EXPECT_EQ(cycles_at_range(thin, 100.0), cycles_at_range(cp::make_library_curve(d), 100.0));
  // Tubular joints: t_ref = 16 mm, k = 0.25.
  const pp::SnCurve t32 = cp::make_library_curve(entry("DNV-RP-C203:T:air"), 32.0);
  expect_rel(cycles_at_range(t32, 100.0), line(12.164, 3.0, 100.0 * std::pow(2.0, 0.25)), 1e-6,
             "T, 32 mm");
  // k = 0 (B1): thickness has no effect.
  const cp::SnLibraryEntry& b1 = entry("DNV-RP-C203:B1:air");
  EXPECT_EQ(cycles_at_range(cp::make_library_curve(b1, 80.0), 150.0),
            cycles_at_range(cp::make_library_curve(b1), 150.0));
}

TEST(SnLibrary, Eurocode3DetailCategoriesFollowSection71) {
  // N = 2e6 (dC / S)^3 to dD = (2/5)^(1/3) dC at 5e6, then N = 5e6 (dD / S)^5 to the cut-off
  // dL = (5/100)^(1/5) dD at 1e8, no damage below.
  for (double dc :
       {160.0, 140.0, 125.0, 112.0, 100.0, 90.0, 80.0, 71.0, 63.0, 56.0, 50.0, 45.0, 40.0, 36.0}) {
    const std::string id = "EN1993-1-9:" + std::to_string(static_cast<int>(dc));
    SCOPED_TRACE(id);
    const pp::SnCurve c = cp::make_library_curve(entry(id));
    const double dd = std::cbrt(0.4) * dc, dl = std::pow(0.05, 0.2) * dd;
    expect_rel(cycles_at_range(c, 1.5 * dc), 2e6 / 3.375, 1e-6, "m = 3");
    expect_rel(cycles_at_range(c, dc), 2e6, 1e-6, "at the detail category");
    expect_rel(cycles_at_range(c, 0.8 * dd), 5e6 * std::pow(0.8, -5.0), 1e-6, "m = 5");
    expect_rel(2.0 * pp::stress_at_cycles(c, 5e6) / 1e6, dd, 1e-9, "constant-amplitude limit");
    expect_rel(2.0 * c.endurance_stress_pa / 1e6, dl, 1e-9, "cut-off limit");
    EXPECT_EQ(cycles_at_range(c, 0.999 * dl), kInf);
    expect_rel(cycles_at_range(c, dl), 1e8, 1e-9, "at the cut-off");
  }
}

TEST(SnLibrary, Eurocode3ShearCategoriesHaveSlopeFiveToTheCutOff) {
  for (double dc : {100.0, 80.0}) {
    const pp::SnCurve c = cp::make_library_curve(
        entry("EN1993-1-9:" + std::to_string(static_cast<int>(dc)) + ":shear"));
    expect_rel(cycles_at_range(c, 0.6 * dc), 2e6 * std::pow(0.6, -5.0), 1e-6, "m = 5");
    expect_rel(cycles_at_range(c, 1.2 * dc), 2e6 * std::pow(1.2, -5.0), 1e-6, "m = 5 above");
    expect_rel(2.0 * c.endurance_stress_pa / 1e6, std::pow(0.02, 0.2) * dc, 1e-9, "cut-off");
  }
}

// post.toml: a hotspot names a library curve directly, or an [[sn_curve]] takes one with a
// thickness and modifiers; unknown names list the valid ones.
namespace {

std::string write_post(const std::string& name, const std::string& text) {
  const std::string path = std::string(DICAMP_TEST_TMP) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

const char* kHotspot =
    "[[hotspot]]\nname = \"h\"\nchannel = \"load\"\nsn_curve = \"%s\"\n"
    "mean_stress = { rule = \"none\" }\n";

std::string hotspot(const std::string& sn) {
  char b[512];
  std::snprintf(b, sizeof b, kHotspot, sn.c_str());
  return b;
}

}  // namespace

TEST(SnLibrary, PostTomlNamesLibraryCurvesDirectlyOrWithThickness) {
  const cp::PostConfig direct =
      cp::read_post_config(write_post("sn_lib_direct.toml", hotspot("DNV-RP-C203:D:air")));
  const pp::SnCurve& d = direct.sn_curves[direct.hotspots[0].sn].curve;
  EXPECT_EQ(d.stress_pa, cp::make_library_curve(entry("DNV-RP-C203:D:air")).stress_pa);

  const cp::PostConfig thick = cp::read_post_config(write_post(
      "sn_lib_thick.toml",
      "[[sn_curve]]\nname = \"weld\"\nform = \"library\"\ncurve = \"DNV-RP-C203:D:seawater_cp\"\n"
      "thickness_m = 0.04\nmodifiers = { reliability = 0.9 }\n" +
          hotspot("weld")));
  const auto& w = thick.sn_curves[thick.hotspots[0].sn];
  EXPECT_EQ(w.curve.stress_pa,
            cp::make_library_curve(entry("DNV-RP-C203:D:seawater_cp"), 40.0).stress_pa);
  EXPECT_EQ(w.modifiers.reliability, 0.9);
}

TEST(SnLibrary, PostTomlRejectsUnknownLibraryNamesListingTheValidOnes) {
  const std::string path = write_post("sn_lib_bad.toml", hotspot("DNV-RP-C203:Z:air"));
  try {
    (void)cp::read_post_config(path);
    FAIL() << "accepted an unknown library curve";
  } catch (const dicamp::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ":4: hotspot[0].sn_curve"), std::string::npos) << m;
    EXPECT_NE(m.find("no such library curve (DNV-RP-C203: has: DNV-RP-C203:B1:air"),
              std::string::npos)
        << m;
  }
  const std::string ec3 =
      write_post("sn_lib_bad_t.toml",
                 "[[sn_curve]]\nname = \"w\"\nform = \"library\"\ncurve = \"EN1993-1-9:71\"\n"
                 "thickness_m = 0.04\n" +
                     hotspot("w"));
  EXPECT_THROW((void)cp::read_post_config(ec3), dicamp::InputError);
  // thickness_m's range, at its line (the generated bounds test reaches Basquin curves only).
  const std::string thick =
      write_post("sn_lib_bad_range.toml",
                 "[[sn_curve]]\nname = \"w\"\nform = \"library\"\ncurve = \"DNV-RP-C203:D:air\"\n"
                 "thickness_m = 2.0\n" +
                     hotspot("w"));
  try {
    (void)cp::read_post_config(thick);
    FAIL() << "accepted thickness_m = 2";
  } catch (const dicamp::InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find(thick + ":5: sn_curve[0].thickness_m = 2: must be in [0, 1]"),
        std::string::npos)
        << e.what();
  }
}
