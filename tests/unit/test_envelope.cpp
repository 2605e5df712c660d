// Polar peak grids and operating envelopes (postproc/envelope.hpp).
//
// Reference values: synthetic per-case peaks and limit outcomes whose cells are worked out by
// hand below (nearest-heading snapping, port/starboard mirroring h -> 360 - h). The 15 deg
// heading step and 0-30 kn in 5 kn steps are those of the reference campaign (paper 002,
// Table 4). Tolerance: exact; the grids only select and compare the given values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "postproc/envelope.hpp"

namespace pp = dicamp::postproc;

TEST(HeadingGrid, NearestHeadingWithWrapping) {
  const pp::HeadingGrid g;  // 15 deg, 24 headings
  EXPECT_EQ(pp::heading_count(g), 24);
  EXPECT_EQ(pp::heading_index(g, 0.0), 0);
  EXPECT_EQ(pp::heading_index(g, 7.4), 0);
  EXPECT_EQ(pp::heading_index(g, 7.5), 1);  // half-way goes to the larger heading
  EXPECT_EQ(pp::heading_index(g, 180.0), 12);
  EXPECT_EQ(pp::heading_index(g, 352.5), 0);  // rounds to 360 = 0
  EXPECT_EQ(pp::heading_index(g, 360.0), 0);
  EXPECT_EQ(pp::heading_index(g, -15.0), 23);
  EXPECT_EQ(pp::heading_index(g, 735.0), 1);
  EXPECT_EQ(pp::grid_heading_deg(g, 23), 345.0);
}

TEST(PolarGrid, MaxPerCellWithMirroring) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<pp::PeakRecord> records{
      {0, 0.0, 0.0, 1.0},    // cell 0 (its own mirror)
      {0, 30.0, 0.0, 5.0},   // cells 30 and 330
      {0, 30.0, 10.0, 7.0},  // same cells, larger: 7 wins
      {0, 29.0, 20.0, 6.0},  // snaps to 30: 7 still wins
      {0, 180.0, 5.0, 3.0},  // cell 180 only
      {1, 90.0, 0.0, 2.0},   // cells 90 and 270
      {1, 95.0, 0.0, 4.0},   // 95 -> 90, mirror 265 -> 270
      {1, 270.0, 0.0, 1.0},  // 270 and its mirror 90: smaller, no change
      {2, 45.0, 0.0, 9.0},   // unknown sea state: ignored
      {0, 60.0, 0.0, nan},   // no result: ignored
  };
  const auto grid = pp::polar_peak_grid(records, 2, pp::HeadingGrid{});
  EXPECT_EQ(grid.ignored, 2u);
  ASSERT_EQ(grid.n_headings, 24);
  auto at = [&](int ss, double h) { return grid.at(ss, static_cast<int>(h / 15.0)); };
  EXPECT_EQ(at(0, 0), 1.0);
  EXPECT_EQ(at(0, 30), 7.0);
  EXPECT_EQ(at(0, 330), 7.0);
  EXPECT_EQ(at(0, 180), 3.0);
  EXPECT_EQ(at(1, 90), 4.0);
  EXPECT_EQ(at(1, 270), 4.0);
  int filled = 0;
  for (int ss = 0; ss < 2; ++ss)
    for (int h = 0; h < 24; ++h) filled += !std::isnan(grid.at(ss, h));
  EXPECT_EQ(filled, 6);  // every other cell has no case
  EXPECT_TRUE(std::isnan(at(0, 60)));
}

TEST(PolarGrid, WithoutMirroringOnlyTheGivenHeading) {
  const std::vector<pp::PeakRecord> records{{0, 30.0, 0.0, 5.0}, {0, 200.0, 0.0, 2.0}};
  const auto grid = pp::polar_peak_grid(records, 1, pp::HeadingGrid{30.0, false});
  ASSERT_EQ(grid.n_headings, 12);
  EXPECT_EQ(grid.at(0, 1), 5.0);
  EXPECT_TRUE(std::isnan(grid.at(0, 11)));
  EXPECT_EQ(grid.at(0, 7), 2.0);  // 200 -> 210 (6.67 -> 7)
  EXPECT_TRUE(std::isnan(grid.at(0, 5)));
}

TEST(OperatingEnvelope, AllowedForbiddenAndUnknownCells) {
  const pp::HeadingGrid headings{90.0, true};  // 0, 90, 180, 270
  const pp::SpeedGrid speeds{0.0, 10.0, 3};    // 0, 10, 20 kn
  const std::vector<pp::LimitRecord> records{
      pp::limit_record(0.0, 0.0, 8.0, 10.0),  // within: allowed
      pp::limit_record(0.0, 1.0, 9.5, 10.0),  // same cell (1 kn -> 0 kn), within
      pp::limit_record(90.0, 10.0, 9.0, 10.0),
      pp::limit_record(90.0, 10.0, 12.0, 10.0),  // one failure forbids 90 and its mirror 270
      {180.0, 20.0, true},                       // e.g. no slide: allowed
      {180.0, 0.0, false},                       // a slide: forbidden
      pp::limit_record(0.0, 20.0, std::numeric_limits<double>::quiet_NaN(), 10.0),  // no result
      {0.0, 35.0, true},  // beyond 20 kn + half a step: ignored
  };
  const auto env = pp::operating_envelope(records, headings, speeds);
  EXPECT_EQ(env.ignored, 1u);
  using V = pp::Verdict;
  const V expected[4][3] = {
      {V::allowed, V::unknown, V::forbidden},  // 0 deg
      {V::unknown, V::forbidden, V::unknown},  // 90 deg
      {V::forbidden, V::unknown, V::allowed},  // 180 deg
      {V::unknown, V::forbidden, V::unknown},  // 270 deg: the mirror of 90
  };
  for (int h = 0; h < 4; ++h)
    for (int s = 0; s < 3; ++s)
      EXPECT_EQ(env.at(h, s), expected[h][s]) << "heading " << h << " speed " << s;
  EXPECT_EQ(pp::limit_record(0, 0, 10.0, 10.0).within_limit, true);  // at the allowable: within
}

TEST(Envelope, ValidateGrids) {
  EXPECT_FALSE(pp::validate(pp::HeadingGrid{}));
  EXPECT_EQ(pp::validate(pp::HeadingGrid{7.0, true}).value_or(""),
            "headings.step_deg = 7: must divide 360");
  EXPECT_EQ(pp::validate(pp::HeadingGrid{0.0, true}).value_or(""),
            "headings.step_deg = 0: must be > 0 and <= 360");
  EXPECT_FALSE(pp::validate(pp::SpeedGrid{}));
  EXPECT_EQ(pp::validate(pp::SpeedGrid{0.0, 5.0, 0}).value_or(""), "speeds.n = 0: must be >= 1");
  EXPECT_EQ(pp::validate(pp::SpeedGrid{0.0, -5.0, 7}).value_or(""),
            "speeds.step_kn = -5: must be > 0");
}
