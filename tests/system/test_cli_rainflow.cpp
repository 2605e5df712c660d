// `dicamp rainflow` end to end: methods, residue modes and indices through the CLI equal the
// library's, indices point at the input's reversals, CSV and HDF5 stream the same cycles, the
// damage history sums each cycle's count / N on the library curve.
// Tolerance: the table has 9 significant digits (README "dicamp rainflow"): from and to, the
// signal's values of at most 4 digits, and the counts and indices come back exactly; range and
// mean, computed in binary, within 5e-9 relative (half a unit of the 9th digit); the damage
// sum 1e-12 relative (a sum in a different order).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "campaign/io/csv_io.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/post/sn_library.hpp"
#include "core/number_text.hpp"
#include "postproc/rainflow_methods.hpp"
#include "tests/system/cli_runner.hpp"

using namespace dicamp;
using namespace dicamp::test;

namespace {

std::vector<double> signal() {
  std::vector<double> x;
  std::uint64_t s = 12345;
  for (int i = 0; i < 3000; ++i) {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    x.push_back(std::round(static_cast<double>(s % 2001) - 1000.0) / 10.0);
  }
  return x;
}

std::string write_csv(const std::string& dir, const std::vector<double>& x) {
  std::string csv = "# a record\ntime_s,load_n\n";
  for (std::size_t i = 0; i < x.size(); ++i)
    csv += std::to_string(i) + "," + std::to_string(x[i]) + "\n";
  write_text(dir + "/s.csv", csv);
  return dir + "/s.csv";
}

}  // namespace

TEST(CliRainflow, MethodsResiduesAndIndicesEqualTheLibrary) {
  const std::string dir = scratch_dir("rainflow_methods_cli");
  const std::vector<double> x = signal();
  const std::string csv = write_csv(dir, x);
  // The CSV holds the values as std::to_string printed them: read them back the same way.
  const auto back = campaign::read_numeric_csv(csv);
  std::vector<double> v;
  for (const auto& row : back.rows) v.push_back(row[1]);
  const std::pair<const char*, postproc::CountingMethod> methods[] = {
      {"astm", postproc::CountingMethod::astm},
      {"4point", postproc::CountingMethod::four_point},
      {"hcm", postproc::CountingMethod::hcm}};
  const std::pair<const char*, postproc::ResidualMode> residues[] = {
      {"half", postproc::ResidualMode::half_cycles},
      {"repeat", postproc::ResidualMode::repeat},
      {"discard", postproc::ResidualMode::discard},
      {"full", postproc::ResidualMode::full_cycles},
      {"clormann-seeger", postproc::ResidualMode::clormann_seeger},
      {"din45667", postproc::ResidualMode::din45667}};
  for (const auto& [mname, method] : methods)
    for (const auto& [rname, residue] : residues) {
      SCOPED_TRACE(std::string(mname) + " " + rname);
      const auto r =
          run_dicamp("rainflow '" + csv + "' --column load_n --gate 0.5 --method " + mname +
                     " --residue " + rname + " --with-index --out '" + dir + "/c.csv'");
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const auto t = campaign::read_numeric_csv(dir + "/c.csv");
      ASSERT_EQ(t.header.size(), 7u);
      const auto want = postproc::rainflow_indexed(v, {0.5, method, residue});
      ASSERT_EQ(t.rows.size(), want.size());
      for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_EQ(t.rows[i][2], want[i].cycle.count);
        EXPECT_EQ(t.rows[i][3], want[i].cycle.from);
        EXPECT_EQ(t.rows[i][4], want[i].cycle.to);
        // The indices point at the input's reversals.
        EXPECT_EQ(v[static_cast<std::size_t>(t.rows[i][5])], t.rows[i][3]);
        EXPECT_EQ(v[static_cast<std::size_t>(t.rows[i][6])], t.rows[i][4]);
      }
    }
}

TEST(CliRainflow, Hdf5AndCsvStreamTheSameCyclesAndMatrix) {
  const std::string dir = scratch_dir("rainflow_h5_cli");
  const std::vector<double> x = signal();
  {
    campaign::H5Writer w(dir + "/s.h5");
    w.write("/record/load_n", x);
  }
  std::string csv = "load_n\n";
  for (double v : x) csv += core::number_text(v) + "\n";
  write_text(dir + "/s.csv", csv);
  for (const char* f : {"s.h5", "s.csv"}) {
    const auto r = run_dicamp("rainflow '" + dir + "/" + f + "' --column load_n --out '" + dir +
                              "/" + f + ".cycles.csv' --matrix '" + dir + "/" + f +
                              ".m.csv' --range-bins 0:200:20 --mean-bins -100:100:20");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(slurp(dir + "/s.h5.cycles.csv"), slurp(dir + "/s.csv.cycles.csv"));
  EXPECT_EQ(slurp(dir + "/s.h5.m.csv"), slurp(dir + "/s.csv.m.csv"));
  const auto t = campaign::read_numeric_csv(dir + "/s.h5.cycles.csv");
  const auto want = postproc::rainflow(x);
  ASSERT_EQ(t.rows.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(t.rows[i][0], want[i].range, 5e-9 * std::abs(want[i].range));
    EXPECT_NEAR(t.rows[i][1], want[i].mean, 5e-9 * std::abs(want[i].mean));
  }
}

TEST(CliRainflow, DamageHistorySumsCountOverLifeOnTheLibraryCurve) {
  const std::string dir = scratch_dir("rainflow_dh_cli");
  const std::vector<double> x = signal();
  {
    campaign::H5Writer w(dir + "/s.h5");
    w.write("/record/load_n", x);
  }
  // 1 MPa per unit: ranges up to 200 MPa on DNV D in air.
  const auto r = run_dicamp("rainflow '" + dir + "/s.h5' --column load_n --matrix '" + dir +
                            "/m.csv' --damage-history '" + dir +
                            "/d.csv' --sn-curve DNV-RP-C203:D:air --pa-per-unit 1e6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto curve =
      campaign::make_library_curve(*campaign::find_library_curve("DNV-RP-C203:D:air"));
  double want = 0.0;
  for (const auto& c : postproc::rainflow_indexed(x))
    want += c.cycle.count / postproc::cycles_to_failure(curve, 0.5e6 * c.cycle.range);
  const auto d = campaign::read_numeric_csv(dir + "/d.csv");
  ASSERT_FALSE(d.rows.empty());
  EXPECT_NEAR(d.rows.back()[2], want, 1e-12 * want);
  for (std::size_t i = 1; i < d.rows.size(); ++i) EXPECT_GT(d.rows[i][0], d.rows[i - 1][0]);
  const auto bad = run_dicamp("rainflow '" + dir + "/s.h5' --column load_n --damage-history '" +
                              dir + "/d2.csv' --sn-curve DNV-RP-C203:Q:air");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("no such library curve"), std::string::npos) << bad.err;
  const auto bad_method = run_dicamp("rainflow '" + dir + "/s.h5' --column load_n --method x");
  EXPECT_EQ(bad_method.exit_code, 2);
}
