// `dicamp report` rendered by a real browser: headless Chromium loads report.html from disk
// (offline, no network) and the DOM it builds holds every plot as inline SVG and the report's
// sections (summary, contributions, worst cases' time series, comparison, provenance); at a
// 1280 px window no element is wider than the page (measured by a script appended to a copy:
// the report itself has none). Skipped when chromium is not installed (`scripts/setup
// --browser`, which scripts/test runs).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "tests/system/cli_runner.hpp"
#include "tests/system/post_support.hpp"

namespace dicamp::test {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// Writes into the DOM the page's width, its scroll width and every element whose box reaches
// past the page (tag, id or class, width), so that --dump-dom carries the measurement.
constexpr const char* kWidthProbe =
    "<script>(function(){var W=document.documentElement.clientWidth,bad=[];"
    "var all=document.body.getElementsByTagName('*');"
    "for(var i=0;i<all.length;i++){var e=all[i],r=e.getBoundingClientRect();"
    "if(r.right>W+0.5||r.left<-0.5)bad.push(e.tagName+'#'+(e.id||e.getAttribute('class')||'')+"
    "':'+Math.round(r.left)+'-'+Math.round(r.right));}"
    "var p=document.createElement('pre');p.id='width-check';"
    "p.textContent='page='+W+' scroll='+document.documentElement.scrollWidth+' wide='+bad.length+"
    "' '+bad.slice(0,8).join(' ');document.body.appendChild(p);})();</script>";

// A synthetic campaign of 8 cases (2 sea states x 4 headings), the worst ones with a stored
// load series, post-processed twice (the second set with 20 % more stress, for --compare).
std::string campaign_folder() {
  const std::string dir = scratch_dir("report_browser");
  int k = 0;
  for (const char* ss : {"3", "5"})
    for (double h : {0.0, 60.0, 120.0, 180.0}) {
      SyntheticCase c;
      // append: GCC 12 -Wrestrict false positive; a long id, to be wrapped in the tables.
      c.id = std::string("c").append(std::to_string(k++)).append("_0123456789abcdef0123456789");
      c.sea_state = ss;
      c.heading_deg = h;
      c.speed_kn = 10.0;
      c.peak_load = 1000.0 + 10.0 * h;
      c.turning_points = sample_load_history();
      c.slide_limit_m = 0.05;
      c.dicamp_version = "0.1.0";
      c.model_revision = 5;
      if (h == 60.0) c.events = {"first_slide"};
      if (k % 2) {
        for (int i = 0; i <= 400; ++i) c.series_t.push_back(0.25 * i);
        std::vector<double> v;
        for (double t : c.series_t) v.push_back(c.peak_load * std::sin(t) * (t == 50.0 ? 2 : 1));
        c.series = {{"load", v}};
      }
      write_synthetic_case(dir, c);
    }
  write_text(dir + "/post.toml", synthetic_post_toml());
  write_text(dir + "/post_b.toml",
             std::regex_replace(synthetic_post_toml(), std::regex("pa_per_unit = 5.0e3"),
                                "pa_per_unit = 6.0e3"));
  return dir;
}

std::string chromium(const std::string& dir) {
  return "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
         "--disable-component-update --disable-sync --no-first-run --hide-scrollbars "
         "--window-size=1280,3000 --user-data-dir='" +
         dir + "/chrome' ";
}

// The width of a PNG (its IHDR chunk: bytes 16 to 19, big-endian).
unsigned png_width(const std::string& png) {
  if (png.size() < 24) return 0;
  unsigned w = 0;
  for (int i = 16; i < 20; ++i) w = (w << 8) | static_cast<unsigned char>(png[i]);
  return w;
}

TEST(ReportBrowser, ChromiumRendersTheSelfContainedReport) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "chromium not installed (scripts/setup --browser)";
  const std::string dir = campaign_folder();
  auto r = run_dicamp("post '" + dir + "' --config '" + dir + "/post.toml'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_dicamp("post '" + dir + "' --config '" + dir + "/post_b.toml' --out '" + dir + "/b'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_dicamp("report '" + dir + "' -o '" + dir + "/report.html' --compare '" + dir + "/b'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = slurp(dir + "/report.html");
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // nothing fetched from outside
  EXPECT_EQ(html.find("<script"), std::string::npos);
  std::string probed = html;
  probed.insert(probed.rfind("</body>"), kWidthProbe);
  write_text(dir + "/probed.html", probed);

  const std::string url = "file://" + std::filesystem::absolute(dir + "/probed.html").string();
  ASSERT_EQ(
      std::system(
          (chromium(dir) + "--dump-dom '" + url + "' >'" + dir + "/dom.html' 2>/dev/null").c_str()),
      0);
  const std::string dom = slurp(dir + "/dom.html");
  // matrix, exceedance, damage bars, polar, SHOL x 2 sea states, share map, 4 worst cases'
  // series, the compared polars.
  EXPECT_GE(count(dom, "<svg"), 12u) << dom.substr(0, 400);
  EXPECT_GE(count(dom, "class=\"bar\""), 1u);
  EXPECT_GE(count(dom, "class=\"forbidden\""), 2u);  // 60 and 300 deg in each sea state
  EXPECT_GE(count(dom, "class=\"allowed\""), 2u);
  EXPECT_NE(dom.find("Fatigue damage and life per hotspot"), std::string::npos);
  for (const char* id :
       {"summary", "contributions", "worst-series", "plots", "compare", "provenance"})
    EXPECT_NE(dom.find("<section id=\"" + std::string(id) + "\">"), std::string::npos) << id;
  EXPECT_GE(count(dom, "class=\"share\""), 8u);  // the heading x sea state cells
  EXPECT_GE(count(dom, "<figure class=\"ts\">"), 4u);
  EXPECT_GE(count(dom, "class=\"no-series\""), 1u);  // the worst cases without series say so
  EXPECT_NE(dom.find("<td>aircraft.slide_<wbr>distance</td>"),
            std::string::npos);  // limits' verdict
  // No element wider than the 1280 px page.
  std::smatch m;
  const std::regex probe("page=(\\d+) scroll=(\\d+) wide=(\\d+)([^<]*)");
  ASSERT_TRUE(std::regex_search(dom, m, probe)) << "the width probe did not run";
  EXPECT_EQ(std::stoi(m[1]), 1280);
  EXPECT_LE(std::stoi(m[2]), 1280) << m[0];
  EXPECT_EQ(std::stoi(m[3]), 0) << m[0];

  const std::string page = "file://" + std::filesystem::absolute(dir + "/report.html").string();
  ASSERT_EQ(std::system((chromium(dir) + "--screenshot='" + dir + "/report.png' '" + page +
                         "' >/dev/null 2>&1")
                            .c_str()),
            0);
  const std::string png = slurp(dir + "/report.png");
  EXPECT_GT(png.size(), 20000u);
  EXPECT_EQ(png_width(png), 1280u);  // the page as laid out at 1280 px
}

}  // namespace
}  // namespace dicamp::test
