// Cycle matrices, weighting, exposure scaling, radial resultant, exceedance
// (postproc/cycle_matrix.hpp).
//
// Reference values: the ASTM E1049-85 Fig. 6 cycles (see test_rainflow.cpp) binned by hand;
// exposure numbers from the probe-fatigue reference paper ([PROBE]): 10,000 s
// records, 480 embarked cycles a year, 12,000 over the design life, 2.5-minute phases (Table 3).
// Tolerance: bin counts of halves and ones are exact in binary; scaled counts are compared to
// 4 ulp (EXPECT_DOUBLE_EQ) or 1e-14 relative, because each multiply or divide rounds once.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "postproc/cycle_matrix.hpp"

namespace pp = dicamp::postproc;

namespace {

const std::vector<double> kAstm{-2, 1, -3, 5, -1, 3, -4, 4, -2};

}  // namespace

TEST(BinSpec, EdgesBelongToTheUpperBinAndHiToTheLast) {
  const pp::BinSpec b{0.0, 10.0, 5};  // width 2
  EXPECT_EQ(pp::bin_width(b), 2.0);
  EXPECT_EQ(pp::bin_index(b, 0.0), 0);
  EXPECT_EQ(pp::bin_index(b, 1.999), 0);
  EXPECT_EQ(pp::bin_index(b, 2.0), 1);
  EXPECT_EQ(pp::bin_index(b, 10.0), 4);
  EXPECT_EQ(pp::bin_index(b, -3.0), 0);   // clamped
  EXPECT_EQ(pp::bin_index(b, 1e300), 4);  // clamped
  EXPECT_EQ(pp::bin_index(b, std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(pp::bin_lower(b, 3), 6.0);
  EXPECT_EQ(pp::bin_centre(b, 3), 7.0);
}

TEST(BinSpec, ValidateNamesTheFieldAndValue) {
  EXPECT_FALSE(pp::validate(pp::BinSpec{0, 1, 1}, "range_bins"));
  EXPECT_EQ(pp::validate(pp::BinSpec{0, 1, 0}, "range_bins").value_or(""),
            "range_bins.n = 0: must be >= 1");
  EXPECT_EQ(pp::validate(pp::BinSpec{0, 1, -3}, "mean_bins").value_or(""),
            "mean_bins.n = -3: must be >= 1");
  EXPECT_EQ(pp::validate(pp::BinSpec{2, 1, 4}, "range_bins").value_or(""),
            "range_bins.hi = 1: must be > range_bins.lo = 2");
  EXPECT_EQ(pp::validate(pp::BinSpec{2, 2, 4}, "range_bins").value_or(""),
            "range_bins.hi = 2: must be > range_bins.lo = 2");
  EXPECT_EQ(pp::validate(pp::BinSpec{0, INFINITY, 4}, "b").value_or(""),
            "b.hi = inf: must be finite");
}

TEST(CycleMatrix, RangeMeanOfTheAstmExample) {
  // Range bins of width 1 over [0, 10], mean bins of width 1 over [-2, 2].
  auto m = pp::make_range_mean_matrix({0, 10, 10}, {-2, 2, 4});
  pp::add_cycles(m, pp::rainflow(kAstm));
  // (range, mean, count): (3,-0.5,.5) (4,-1,.5) (4,1,1) (8,1,.5) (9,.5,.5) (8,0,.5) (6,1,.5)
  EXPECT_EQ(m.at(3, 1), 0.5);  // range 3 -> bin 3, mean -0.5 -> [-1, 0)
  EXPECT_EQ(m.at(4, 1), 0.5);  // mean -1 -> [-1, 0)
  EXPECT_EQ(m.at(4, 3), 1.0);  // mean 1 -> [1, 2)
  EXPECT_EQ(m.at(8, 3), 0.5);
  EXPECT_EQ(m.at(8, 2), 0.5);  // mean 0 -> [0, 1)
  EXPECT_EQ(m.at(9, 2), 0.5);  // mean 0.5
  EXPECT_EQ(m.at(6, 3), 0.5);
  EXPECT_EQ(m.total(), 4.0);
  EXPECT_EQ(m.clamped, 0.0);
}

TEST(CycleMatrix, FromToOfTheAstmExample) {
  // Levels -4.5 .. 5.5 in unit bins: value v lands in bin v + 4 (bin centre v).
  auto m = pp::make_from_to_matrix({-4.5, 5.5, 10});
  pp::add_cycles(m, pp::rainflow(kAstm));
  auto at = [&](double from, double to) {
    return m.at(static_cast<int>(from + 4.5), static_cast<int>(to + 4.5));
  };
  EXPECT_EQ(at(-2, 1), 0.5);
  EXPECT_EQ(at(1, -3), 0.5);
  EXPECT_EQ(at(-1, 3), 1.0);
  EXPECT_EQ(at(-3, 5), 0.5);
  EXPECT_EQ(at(5, -4), 0.5);
  EXPECT_EQ(at(-4, 4), 0.5);
  EXPECT_EQ(at(4, -2), 0.5);
  EXPECT_EQ(m.total(), 4.0);
}

TEST(CycleMatrix, OutOfRangeCyclesClampIntoEndBinsAndAreReported) {
  auto m = pp::make_range_mean_matrix({0, 4, 4}, {-1, 1, 2});
  pp::CycleMatrixSink sink(m);
  sink(pp::make_cycle(-2, 2, 1.0));  // range exactly hi: last bin, not clamped
  sink(pp::make_cycle(-3, 3, 0.5));  // range 6 > hi: clamped into the last range bin
  sink(pp::make_cycle(1, 5, 1.0));   // mean 3 > hi: clamped into the last mean bin
  EXPECT_EQ(m.at(3, 1), 2.5);
  EXPECT_EQ(m.clamped, 1.5);
  sink(pp::make_cycle(std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0));
  EXPECT_EQ(m.at(0, 0), 1.0);
  EXPECT_EQ(m.clamped, 2.5);
}

TEST(CycleMatrix, StreamingIntoTheSinkEqualsBinningTheList) {
  std::vector<double> x;
  for (int i = 0; i < 20000; ++i) x.push_back(std::sin(0.37 * i) + 0.4 * std::sin(2.9 * i + 1.0));
  auto streamed = pp::make_range_mean_matrix({0, 3, 30}, {-1.5, 1.5, 30});
  auto listed = streamed;
  pp::RainflowStream stream;
  pp::CycleMatrixSink sink(streamed);
  stream.push(x, sink);
  stream.finish(sink);
  pp::add_cycles(listed, pp::rainflow(x));
  EXPECT_EQ(streamed.counts, listed.counts);
}

TEST(CycleMatrix, AccumulateWeightsAndRejectsMismatches) {
  auto one = pp::make_range_mean_matrix({0, 10, 10}, {-2, 2, 4});
  pp::add_cycles(one, pp::rainflow(kAstm));
  auto total = pp::make_range_mean_matrix({0, 10, 10}, {-2, 2, 4});
  ASSERT_FALSE(pp::accumulate(total, one, 0.25));
  ASSERT_FALSE(pp::accumulate(total, one, 0.5));
  for (std::size_t i = 0; i < one.counts.size(); ++i)
    EXPECT_EQ(total.counts[i], 0.75 * one.counts[i]);  // exact: multiples of 1/8

  EXPECT_EQ(pp::accumulate(total, one, -1.0).value_or(""), "weight = -1: must be finite and >= 0");
  const auto other_bins = pp::make_range_mean_matrix({0, 10, 5}, {-2, 2, 4});
  EXPECT_TRUE(pp::accumulate(total, other_bins, 1.0));
  const auto other_kind = pp::make_from_to_matrix({0, 10, 10});
  EXPECT_TRUE(pp::accumulate(total, other_kind, 1.0));
  for (std::size_t i = 0; i < one.counts.size(); ++i)
    EXPECT_EQ(total.counts[i], 0.75 * one.counts[i]);
}

TEST(Exposure, ReferencePaperNumbers) {
  // A 2.5-minute phase per embarked cycle, counted from a 10,000 s record.
  const pp::Exposure e{10000.0, 150.0, 480.0, 12000.0};
  ASSERT_FALSE(pp::validate(e));
  EXPECT_DOUBLE_EQ(pp::repeats_per_year(e), 7.2);
  EXPECT_DOUBLE_EQ(pp::repeats_per_design_life(e), 180.0);
  EXPECT_EQ(pp::design_life_years(e), 25.0);

  // Per-year matrix x design-life years = design-life matrix; doubling the life doubles it.
  auto case_m = pp::make_range_mean_matrix({0, 10, 10}, {-2, 2, 4});
  pp::add_cycles(case_m, pp::rainflow(kAstm));
  auto per_year = pp::make_range_mean_matrix({0, 10, 10}, {-2, 2, 4});
  ASSERT_FALSE(pp::accumulate(per_year, case_m, 0.6 * pp::repeats_per_year(e)));
  auto life = per_year;
  pp::scale(life, pp::design_life_years(e));
  auto life2 = per_year;
  pp::scale(life2, pp::design_life_years(pp::Exposure{10000.0, 150.0, 480.0, 24000.0}));
  for (std::size_t i = 0; i < life.counts.size(); ++i) {
    // 1e-14 relative: the two paths round differently, a few ulp at most.
    EXPECT_NEAR(life.counts[i], case_m.counts[i] * 0.6 * 180.0, 1e-14 * life.counts[i]);
    EXPECT_EQ(life2.counts[i], 2.0 * life.counts[i]);  // exact: the factor is 50 vs 25
  }
}

TEST(Exposure, ValidateRejectsNonPositiveDurationsAndRates) {
  EXPECT_EQ(pp::validate(pp::Exposure{0.0, 150.0, 480.0, 12000.0}).value_or(""),
            "exposure.record_duration_s = 0: must be > 0");
  EXPECT_EQ(pp::validate(pp::Exposure{10000.0, -1.0, 480.0, 12000.0}).value_or(""),
            "exposure.duration_per_event_s = -1: must be >= 0");
  EXPECT_EQ(pp::validate(pp::Exposure{10000.0, 150.0, 0.0, 12000.0}).value_or(""),
            "exposure.events_per_year = 0: must be > 0");
  EXPECT_EQ(pp::validate(pp::Exposure{10000.0, 150.0, 480.0, -5.0}).value_or(""),
            "exposure.design_life_events = -5: must be > 0");
}

TEST(RadialResultant, SampleWiseMagnitude) {
  const std::vector<double> fx{3, -5, 0, 8}, fy{4, 12, -2, -6};
  EXPECT_EQ(pp::radial_resultant(fx, fy), (std::vector<double>{5, 13, 2, 10}));  // exact triples
  const std::vector<double> short_fy{1};
  EXPECT_THROW(pp::radial_resultant(fx, short_fy), std::invalid_argument);
}

TEST(Exceedance, FromTheAstmCycleList) {
  const auto cycles = pp::rainflow(kAstm);
  const auto by_range = pp::exceedance(cycles, pp::ExceedanceOf::range);
  // Table 4: 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5, accumulated from the top.
  ASSERT_EQ(by_range.size(), 5u);
  const double levels[] = {3, 4, 6, 8, 9}, above[] = {4.0, 3.5, 2.0, 1.5, 0.5};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(by_range[i].level, levels[i]);
    EXPECT_EQ(by_range[i].cycles, above[i]);
  }
  // Peaks max(from, to): 1 (twice 0.5), 3 (1.0), 4 (0.5 + 0.5), 5 (0.5 + 0.5).
  const auto by_peak = pp::exceedance(cycles, pp::ExceedanceOf::peak);
  ASSERT_EQ(by_peak.size(), 4u);
  const double peaks[] = {1, 3, 4, 5}, peak_above[] = {4.0, 3.0, 2.0, 1.0};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(by_peak[i].level, peaks[i]);
    EXPECT_EQ(by_peak[i].cycles, peak_above[i]);
  }
}

TEST(Exceedance, FromMatricesAtBinLowerEdges) {
  const auto cycles = pp::rainflow(kAstm);
  auto rm = pp::make_range_mean_matrix({0, 10, 5}, {-2, 2, 1});  // range bins of width 2
  pp::add_cycles(rm, cycles);
  const auto curve = pp::exceedance(rm);
  ASSERT_EQ(curve.size(), 5u);
  // Bins [0,2) [2,4) [4,6) [6,8) [8,10]: ranges 3 | 4 4 | 6 | 8 8 9.
  const double above[] = {4.0, 4.0, 3.5, 2.0, 1.5};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(curve[static_cast<std::size_t>(i)].level, 2.0 * i);
    EXPECT_EQ(curve[static_cast<std::size_t>(i)].cycles, above[i]);
  }
  // From/to: the peak bin is the larger of the two level bins.
  auto ft = pp::make_from_to_matrix({-4.5, 5.5, 10});
  pp::add_cycles(ft, cycles);
  const auto peaks = pp::exceedance(ft);
  EXPECT_EQ(peaks[static_cast<std::size_t>(1 + 4)].cycles, 4.0);  // peak >= 0.5 (level 1 bin)
  EXPECT_EQ(peaks[static_cast<std::size_t>(3 + 4)].cycles, 3.0);
  EXPECT_EQ(peaks[static_cast<std::size_t>(4 + 4)].cycles, 2.0);
  EXPECT_EQ(peaks[static_cast<std::size_t>(5 + 4)].cycles, 1.0);
  EXPECT_EQ(peaks[0].level, -4.5);
}
