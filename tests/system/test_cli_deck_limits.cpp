// `dicamp quasistatic --limits` end to end (core/deck_limits.hpp through the command line), and
// the report's SHOL chart with the deck-motion limits stated beside it, rendered by headless
// Chromium (skipped where chromium is not installed).
//
// Hand values: the reference helicopter on a wet deck, mu = 0.6 (the case's surface): the slide
// limit is atan(0.6) = 30.9638 deg on every pure roll and pitch ray without wind; the aircraft
// is symmetric, so the calm starboard and port roll limits are equal. Tolerance 1e-6 deg: the
// bisection's 1e-9 rad and the CSV's ten significant digits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "campaign/io/h5_io.hpp"
#include "tests/system/cli_runner.hpp"
#include "tests/system/post_support.hpp"

namespace dicamp::test {
namespace {

const std::string kRoot = DICAMP_SOURCE_DIR;

std::string write_case(const std::string& dir) {
  const std::string path = dir + "/case.toml";
  write_text(path, "[case]\nname = \"limits\"\naircraft = \"" + kRoot +
                       "/configs/aircraft/helo_10t.toml\"\nship = \"" + kRoot +
                       "/configs/ships/frigate_3200t.toml\"\nduration_s = 1.0\n"
                       "output_rate_hz = 20.0\n[operation]\nsurface = \"wet\"\n[motion]\n"
                       "kind = \"fixed\"\n");
  return path;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::size_t a = 0;
  for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1)
    f.push_back(line.substr(a, b - a));
  f.push_back(line.substr(a));
  return f;
}

// A cell of deck_limits.csv by column name, on the data row `row` (0 = first).
std::string cell(const std::string& csv, std::size_t row, const std::string& column) {
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; (b = csv.find('\n', a)) != std::string::npos; a = b + 1)
    lines.push_back(csv.substr(a, b - a));
  const auto header = fields(lines.at(0));
  const auto it = std::find(header.begin(), header.end(), column);
  EXPECT_NE(it, header.end()) << column;
  return fields(lines.at(row + 1)).at(static_cast<std::size_t>(it - header.begin()));
}

}  // namespace

TEST(CliDeckLimits, WritesCalmLimitsAgainstHandValuesAndTheChart) {
  const std::string d = scratch_dir("deck_limits");
  const auto r = run_dicamp("quasistatic '" + write_case(d) + "' --limits '" + d +
                            "/lim' --limits-wind-step-kn 25 --limits-dir-step-deg 90 "
                            "--limits-rays 12");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("static deck limits, calm (deg):"), std::string::npos) << r.out;
  const std::string csv = slurp(d + "/lim/deck_limits.csv");
  // 0, 25, 50 kn x 0, 90, 180, 270 deg + the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
  const double slide = std::atan(0.6) * 180.0 / M_PI;
  for (const char* ray : {"roll_stbd", "roll_port", "pitch_up", "pitch_down"})
    EXPECT_NEAR(std::stod(cell(csv, 0, std::string(ray) + "_slide_deg")), slide, 1e-6) << ray;
  EXPECT_EQ(cell(csv, 0, "roll_stbd_deg"), cell(csv, 0, "roll_port_deg"));
  // 50 kn from starboard (row 9: 50 kn, 90 deg) raises the starboard-down limits and lowers
  // the port-down ones.
  EXPECT_EQ(cell(csv, 9, "wind_speed_kn") + "/" + cell(csv, 9, "wind_dir_deg"), "50/90");
  EXPECT_GT(std::stod(cell(csv, 9, "roll_stbd_slide_deg")), slide);
  EXPECT_LT(std::stod(cell(csv, 9, "roll_port_slide_deg")), slide);
  const std::string boundary = slurp(d + "/lim/deck_boundary.csv");
  EXPECT_EQ(std::count(boundary.begin(), boundary.end(), '\n'), 12 * 12 + 1);
  const std::string svg = slurp(d + "/lim/deck_limits.svg");
  EXPECT_NE(svg.find("Static deck limits: "), std::string::npos);
  EXPECT_NE(svg.find("50 kn, any direction"), std::string::npos);

  const auto bad =
      run_dicamp("quasistatic '" + write_case(d) + "' --limits '" + d + "/bad' --limits-rays 2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--limits-rays 2: must be in [4, 3600]"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/bad"));
}

TEST(CliDeckLimits, ReportStatesTheLimitsBesideTheShol) {
  const std::string d = scratch_dir("deck_limits_report");
  ASSERT_EQ(run_dicamp("quasistatic '" + write_case(d) + "' --limits '" + d +
                       "/lim' --limits-wind-step-kn 25 --limits-dir-step-deg 90 --limits-rays 8")
                .exit_code,
            0);
  int k = 0;
  for (const char* ss : {"3", "5"})
    for (double from : {0.0, 60.0, 120.0, 180.0}) {
      SyntheticCase c;
      c.id = std::string("c").append(std::to_string(k++));
      c.sea_state = ss;
      c.speed_kn = 10.0;
      c.true_wind_kn = 20.0;
      c.true_wind_from_deg = from;
      c.peak_load = from == 60.0 ? 200.0 : 50.0;
      c.ship_roll_peak_deg = std::string(ss) == "5" ? 6.0 : 2.0;
      c.ship_pitch_peak_deg = 1.5;
      c.ship_roll_std_deg = std::string(ss) == "5" ? 1.75 + from / 120.0 : 0.5;
      c.ship_pitch_std_deg = 0.25;
      c.turning_points = {0.0, 1.0, 0.0};
      write_synthetic_case(d, c);
    }
  write_text(d + "/post.toml",
             "[[envelope]]\nname = \"wod\"\naxes = \"wind_over_deck\"\nchannel = \"load\"\n"
             "allowable = 100.0\nmargin = true\nwind_dir_step_deg = 30.0\n"
             "wind_speed_step_kn = 10.0\nwind_speed_count = 4\n"
             "deck_limits = \"lim/deck_limits.csv\"\n");
  auto r = run_dicamp("post '" + d + "' --config '" + d + "/post.toml'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_dicamp("report '" + d + "' -o '" + d + "/report.html'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = slurp(d + "/report.html");
  EXPECT_NE(html.find("Deck-motion limits beside 'wod'"), std::string::npos);
  EXPECT_NE(html.find("<td>30.96 (slide)</td>"), std::string::npos);  // calm, wet deck
  // SS 5: significant roll 2 x the largest std (1.75 + 180/120 = 3.25 deg) = 6.5 deg, then the
  // largest peak 6 deg; significant pitch 2 x 0.25 = 0.5 deg.
  EXPECT_NE(html.find("<td class=\"n\">5</td><td class=\"n\">6.5</td>"), std::string::npos);
  EXPECT_NE(html.find("</td><td class=\"n\">6</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"n\">0.5</td>"), std::string::npos);
  // The overlay: the calm boundary of deck_boundary.csv with the sea states' peak boxes.
  const std::string overlay = slurp(d + "/post/deck_motion_wod.svg");
  EXPECT_NE(overlay.find("static limit, calm"), std::string::npos);
  EXPECT_NE(overlay.find("SS 5 peaks"), std::string::npos);
  // A missing limits file is a post.toml error at its line.
  write_text(d + "/bad.toml",
             "[[envelope]]\nname = \"w\"\naxes = \"wind_over_deck\"\n"
             "event = \"first_slide\"\ndeck_limits = \"nope.csv\"\n");
  const auto bad =
      run_dicamp("post '" + d + "' --config '" + d + "/bad.toml' --out '" + d + "/elsewhere'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find(d + "/bad.toml:5: envelope[0].deck_limits"), std::string::npos) << bad.err;

  if (std::system("command -v chromium >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "chromium not installed (scripts/setup --browser)";
  const std::string url = "file://" + std::filesystem::absolute(d + "/report.html").string();
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --user-data-dir='" +
      d + "/chrome' --dump-dom '" + url + "' >'" + d + "/dom.html' 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string dom = slurp(d + "/dom.html");
  // The polar SHOL charts (verdicts and margins, 2 sea states) as inline SVG in the DOM, the
  // limit contour, and the limits table.
  EXPECT_NE(dom.find("relative wind from (deg, 0 = bow, 90 = starboard)"), std::string::npos);
  EXPECT_NE(dom.find("class=\"limit\""), std::string::npos);
  EXPECT_NE(dom.find("class=\"forbidden\""), std::string::npos);
  EXPECT_NE(dom.find("Deck-motion limits beside"), std::string::npos);
}

}  // namespace dicamp::test
