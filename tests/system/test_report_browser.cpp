// `dicamp report` rendered by a real browser: headless Chromium loads report.html from disk
// (offline, no network) and the DOM it builds holds every plot as inline SVG. Skipped when
// chromium is not installed (`scripts/setup --browser`, which scripts/test runs).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "tests/system/cli_runner.hpp"
#include "tests/system/post_support.hpp"

namespace dicamp::test {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(ReportBrowser, ChromiumRendersTheSelfContainedReport) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "chromium not installed (scripts/setup --browser)";
  const std::string dir = scratch_dir("report_browser");
  int k = 0;
  for (const char* ss : {"3", "5"})
    for (double h : {0.0, 60.0, 120.0, 180.0}) {
      SyntheticCase c;
      c.id =
          std::string("c").append(std::to_string(k++));  // append: GCC 12 -Wrestrict false positive
      c.sea_state = ss;
      c.heading_deg = h;
      c.speed_kn = 10.0;
      c.peak_load = 1000.0 + 10.0 * h;
      c.turning_points = sample_load_history();
      if (h == 60.0) c.events = {"first_slide"};
      write_synthetic_case(dir, c);
    }
  write_text(dir + "/post.toml", synthetic_post_toml());
  auto r = run_dicamp("post '" + dir + "' --config '" + dir + "/post.toml'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_dicamp("report '" + dir + "' -o '" + dir + "/report.html'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = slurp(dir + "/report.html");
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // nothing fetched from outside
  EXPECT_EQ(html.find("<script"), std::string::npos);

  const std::string flags =
      "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --window-size=1200,3000 "
      "--user-data-dir=";
  const std::string flags_all = std::string(flags).append("'").append(dir).append("/chrome' ");
  const std::string url = "file://" + std::filesystem::absolute(dir + "/report.html").string();
  ASSERT_EQ(
      std::system(
          (flags_all + "--dump-dom '" + url + "' >'" + dir + "/dom.html' 2>/dev/null").c_str()),
      0);
  const std::string dom = slurp(dir + "/dom.html");
  // matrix, exceedance, damage bars, polar, SHOL x 2 sea states.
  EXPECT_GE(count(dom, "<svg"), 6u) << dom.substr(0, 400);
  EXPECT_GE(count(dom, "class=\"bar\""), 1u);
  EXPECT_GE(count(dom, "class=\"forbidden\""), 2u);  // 60 and 300 deg in each sea state
  EXPECT_GE(count(dom, "class=\"allowed\""), 2u);
  EXPECT_NE(dom.find("Fatigue damage and life per hotspot"), std::string::npos);
  ASSERT_EQ(std::system(
                (flags_all + "--screenshot='" + dir + "/report.png' '" + url + "' >/dev/null 2>&1")
                    .c_str()),
            0);
  EXPECT_GT(std::filesystem::file_size(dir + "/report.png"), 20000u);
}

}  // namespace
}  // namespace dicamp::test
