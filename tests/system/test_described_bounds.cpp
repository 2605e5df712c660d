// Every described parameter with a range (core/param.hpp, listed by described_parameters()):
// a value outside it, put where a user puts it, is refused with exit 2 naming the file, line
// and key (or the flag). The cases are generated from the descriptions, not written by hand, so
// a parameter described tomorrow is tested tomorrow:
//   - in a case, aircraft, ship, post, campaign or sea-state file, at the line where the value is
//     written (and in a table S-N curve's CSV file, at the row);
//   - as a campaign override (an axis setting the key), at the campaign line of the value;
//   - as a flag of the command that takes it (`dicamp seaway`, and the flags of `dicamp
//     simulate` and `dicamp quasistatic` over a case file, listed by described_flags()).
// The out-of-range value is Rule::outside_value() (past a bound by the bound's own size, so no
// rounding brings it back in).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "campaign/config/param_reference.hpp"
#include "cli_runner.hpp"
#include "core/validation.hpp"

namespace dicamp::test {
namespace {

using campaign::ParamKind;
using campaign::ParamRow;

const std::string kSource = DICAMP_SOURCE_DIR;
const std::string kAircraft = kSource + "/configs/aircraft/helo_10t.toml";
const std::string kShip = kSource + "/configs/ships/frigate_3200t.toml";
const std::string kCase = kSource + "/configs/cases/ss5_probe.toml";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

bool is_header(const std::string& l) { return !l.empty() && l[0] == '['; }

// A value the rule allows (for the required siblings of a table the test has to create).
double inside_value(const core::Rule& rule) {
  if (rule.min && rule.max) return 0.5 * (*rule.min + *rule.max);
  if (rule.min) return *rule.min + 1.0;
  if (rule.max) return *rule.max - 1.0;
  return 1.0;
}

// A value as a TOML literal: integers for integer keys, shortest round-trip otherwise; an
// array's first element carries v, the others a value its rule allows; a name is "x".
std::string literal(const ParamRow& r, double v) {
  if (r.kind == ParamKind::integer) return std::to_string(static_cast<std::int64_t>(v));
  if (r.kind == ParamKind::name || r.kind == ParamKind::text) return "\"x\"";
  if (r.kind == ParamKind::number_list) {
    std::string a = "[";  // appended, not "[" + text + "]": GCC 12's false -Wrestrict on that
    return a.append(core::number_text(v)).append("]");
  }
  if (r.kind == ParamKind::number_table) {
    std::string a = "{ x = ";
    return a.append(core::number_text(v)).append(" }");
  }
  if (r.kind == ParamKind::numbers) {
    std::string a = "[" + core::number_text(v);
    for (int i = 1; i < r.count; ++i) a += ", " + core::number_text(inside_value(r.rule));
    return a + "]";
  }
  return core::number_text(v);
}

// The key as an error names the bad value: an array's first element ("tip_m[0]"), a table's
// entry ("terms.x").
std::string bad_key(const ParamRow& r) {
  if (r.kind == ParamKind::number_table) return r.key + ".x";
  return r.kind == ParamKind::numbers || r.kind == ParamKind::number_list ? r.key + "[0]" : r.key;
}

struct Placed {
  std::string text;
  int line = 0;  // 1-based line of the key
};

// Writes `key = value` into the first table headed `header`: over the key's line when the
// table has it, else just below the header. A table the file lacks is created (with its
// required siblings at allowed values) at the end of the block of `parent` (or of the file).
Placed place(const std::string& text, const ParamRow& r, const std::string& value,
             const std::vector<ParamRow>& all, const std::string& parent) {
  auto lines = lines_of(text);
  std::size_t h = 0;
  while (h < lines.size() && lines[h] != r.table) ++h;
  if (h < lines.size()) {
    for (std::size_t i = h + 1; i < lines.size() && !is_header(lines[i]); ++i) {
      if (lines[i].rfind(r.key + " =", 0) == 0 || lines[i].rfind(r.key + "=", 0) == 0) {
        lines[i] = r.key + " = " + value;
        return {joined(lines), static_cast<int>(i) + 1};
      }
    }
    lines.insert(lines.begin() + static_cast<long>(h) + 1, r.key + " = " + value);
    return {joined(lines), static_cast<int>(h) + 2};
  }
  std::size_t at = lines.size();
  if (!parent.empty()) {
    std::size_t p = 0;
    while (p < lines.size() && lines[p] != parent) ++p;
    for (at = p + 1; at < lines.size() && !is_header(lines[at]); ++at) {
    }
  }
  std::vector<std::string> block{r.table};
  for (const ParamRow& s : all)
    if (s.file == r.file && s.table == r.table && s.required && s.key != r.key)
      block.push_back(s.key + " = " + literal(s, inside_value(s.rule)));
  block.push_back(r.key + " = " + value);
  lines.insert(lines.begin() + static_cast<long>(at), block.begin(), block.end());
  return {joined(lines), static_cast<int>(at + block.size())};
}

// The case file with absolute paths, so that it can live in a scratch folder.
std::string case_text(const std::string& aircraft, const std::string& ship = kShip) {
  std::string t = slurp(kCase);
  const auto swap = [&t](const std::string& from, const std::string& to) {
    t.replace(t.find(from), from.size(), to);
  };
  swap("\"../aircraft/helo_10t.toml\"", "\"" + aircraft + "\"");
  swap("\"../ships/frigate_3200t.toml\"", "\"" + ship + "\"");
  return t;
}

// The [motion] keys a row's condition needs ("" when the reference case's seaway does): a
// fixed ship for its heel and trim, sinusoids (heave and roll tables) for theirs, a
// Pierson-Moskowitz sea for its wind.
std::string motion_for(const ParamRow& r) {
  if (r.file != "case" || r.table.rfind("[motion", 0) != 0) return "";
  if (r.where == "kind = \"fixed\"") return "kind = \"fixed\"";
  if (r.where.rfind("kind = \"sinusoidal\"", 0) == 0)
    return "kind = \"sinusoidal\"\n\n[motion.heave]\namplitude_m = 0.5\nperiod_s = 10.0\n\n"
           "[motion.roll]\namplitude_deg = 1.0\nperiod_s = 10.0";
  if (r.condition == "spectrum = \"pierson_moskowitz\"")
    return "kind = \"seaway\"\nspectrum = \"pierson_moskowitz\"\nheading_deg = 0.0";
  return "";
}

// `text` with its [motion] table's keys replaced by `keys` (unchanged when keys is "").
std::string with_motion(const std::string& text, const std::string& keys) {
  if (keys.empty()) return text;
  auto lines = lines_of(text);
  std::size_t h = 0;
  while (h < lines.size() && lines[h] != "[motion]") ++h;
  std::size_t end = h + 1;
  while (end < lines.size() && !is_header(lines[end])) ++end;
  lines.erase(lines.begin() + static_cast<long>(h) + 1, lines.begin() + static_cast<long>(end));
  lines.insert(lines.begin() + static_cast<long>(h) + 1, keys + "\n");
  return joined(lines_of(joined(lines)));
}

// The parent table a missing table is created under (sub-tables of station 0's strut).
std::string parent_of(const ParamRow& r) {
  if (r.table.rfind("[[station.oleo.", 0) == 0 || r.table.rfind("[station.oleo.", 0) == 0)
    return "[station.oleo]";
  if (r.table.rfind("[[station.tire.", 0) == 0) return "[station.tire]";
  return "";
}

// The rows a generated test can reach: a range to break, and no condition the reference files
// do not meet (the reference strut is a gas spring; the linear spring's key is checked by
// tests/unit/test_param_descriptions.cpp through validate()).
std::vector<ParamRow> bounded_rows(const std::vector<ParamRow>& rows) {
  std::vector<ParamRow> out;
  for (const ParamRow& r : rows) {
    if (r.kind != ParamKind::number && r.kind != ParamKind::integer &&
        r.kind != ParamKind::numbers && r.kind != ParamKind::number_list &&
        r.kind != ParamKind::number_table)
      continue;
    if (!r.rule.outside_value()) continue;
    if (r.condition == "spring = \"linear\"") continue;
    // The reference aircraft's stations are cantilevers (no arm keys to break in its file).
    if (r.condition.rfind("kind = \"trailing_arm\"", 0) == 0) continue;
    // The reference frigate is parametric: no rao_file for the keys beside it (their ranges are
    // checked at their line by tests/unit/test_rao_formats.cpp).
    if (r.table == "[hull]" && r.key.rfind("rao_", 0) == 0) continue;
    // kPostText's [[envelope]] is over heading and speed: the wind grid's keys are checked at
    // their lines by tests/system/test_cli_shol.cpp.
    if (r.condition == "axes = \"wind_over_deck\"") continue;
    out.push_back(r);
  }
  return out;
}

std::vector<ParamRow> bounded_rows() { return bounded_rows(campaign::described_parameters()); }

std::string expected_rule(const ParamRow& r) { return r.rule.describe(); }

// The post, campaign and sea-state files' keys are read from those files only: no campaign override
// or flag sets them.
bool overridable(const ParamRow& r) {
  return r.file != "post" && r.file != "campaign" && r.file != "sea-state table";
}

// A campaign file for the campaign file's own rows, with every described table written as a
// header table (so that place() finds each), valid as it stands (`dicamp plan` reads it).
std::string campaign_text() {
  return "[campaign]\nname = \"bounds\"\nseed = 1\nfatigue_channels = \"probe.radial\"\n\n"
         "[[campaign.limit]]\nchannels = \"gear.nose.stroke\"\nmax = 1.0e6\n\n"
         "[[campaign.derived]]\nname = \"d\"\nterms = { \"gear.nose.stroke\" = 1.0 }\n\n"
         "[template.case]\naircraft = \"" +
         kAircraft + "\"\nship = \"" + kShip +
         "\"\nduration_s = 10.0\n\n[template.motion]\nkind = \"seaway\"\nsea_state = "
         "\"5\"\nheading_deg = 0.0\n\n"
         "[[phase]]\nname = \"all\"\ntime_s = 1.0\n\n"
         "[[axis]]\nname = \"a\"\n[[axis.levels]]\nname = \"l\"\np = 1.0\n";
}

// A post file with every described table written as a header table (so that place() finds
// each), valid as it stands. `dicamp post` reads it before it looks at the results folder.
const char* const kPostText = R"([post]
worst_cases = 10

[[spectrum]]
channel = "probe.radial"
[spectrum.range_bins]
lo = 0.0
hi = 1.0e5
n = 10
[spectrum.mean_bins]
lo = 0.0
hi = 1.0e5
n = 10

[[sn_curve]]
name = "s"
form = "basquin"
stress_pa = 7.0e8
cycles = 1.0e4
slopes = [6.0]
[sn_curve.modifiers]
surface = 0.8

[[hotspot]]
name = "h"
channel = "probe.radial"
sn_curve = "s"
[hotspot.mean_stress]
rule = "goodman"
ultimate_pa = 1.0e9
[hotspot.del]
slope = 6.0
reference_cycles = 1.0e7

[[polar]]
channel = "probe.radial"

[[envelope]]
name = "e"
channel = "probe.radial"
allowable = 1.0e5
)";

// The files the generated values go into are valid as they stand: a refusal is the value's.
// kPostText with its S-N curve in the form a row's condition names (Basquin otherwise).
std::string post_text_for(const ParamRow& r) {
  std::string t = kPostText;
  const std::string basquin =
      "form = \"basquin\"\nstress_pa = 7.0e8\ncycles = 1.0e4\nslopes = [6.0]\n";
  const auto form = [&](const std::string& keys) {
    t.replace(t.find(basquin), basquin.size(), keys);
  };
  if (r.condition == "form = \"table\"")
    form("form = \"table\"\nstress_pa = [7.0e8, 1.0e8]\ncycles = [1.0e4, 1.0e7]\n");
  if (r.condition == "form = \"library\"")
    form("form = \"library\"\ncurve = \"DNV-RP-C203:D:air\"\n");
  return t;
}

// A sea-state table for its [[sea_state]] rows (`dicamp seaway --sea-state-table`).
const char* const kSeaStateText =
    "[[sea_state]]\nname = \"x\"\nhs_m = 2.0\ntp_s = 8.0\nwind_speed_kn = 10.0\n";

TEST(DescribedBounds, TheGeneratedFilesAreValidAsTheyStand) {
  const std::string d = scratch_dir("described_bounds_valid");
  write_text(d + "/campaign.toml", campaign_text());
  const auto plan = run_dicamp("plan '" + d + "/campaign.toml'");
  EXPECT_EQ(plan.exit_code, 0) << plan.err;
  write_text(d + "/sea_states.toml", kSeaStateText);
  const auto sea = run_dicamp("seaway --sea-state-table '" + d +
                              "/sea_states.toml' --sea-state x --duration-s 10 --stats");
  EXPECT_EQ(sea.exit_code, 0) << sea.err;
  // (`dicamp post` needs results: its file is checked by the refusals naming each key.)
}

TEST(DescribedBounds, EveryRangeIsRefusedInAFileAtTheKeysLine) {
  const auto all = campaign::described_parameters();
  const auto rows = bounded_rows();
  ASSERT_GT(rows.size(), 40u);
  const std::string d = scratch_dir("described_bounds_file");
  int checked = 0;
  for (const ParamRow& r : rows) {
    const double bad = *r.rule.outside_value();
    const std::string value = literal(r, bad);
    std::string aircraft = kAircraft;
    std::string file;
    Placed p;
    if (r.file == "aircraft") {
      aircraft = d + "/aircraft.toml";
      p = place(slurp(kAircraft), r, value, all, parent_of(r));
      write_text(aircraft, p.text);
      write_text(d + "/case.toml", case_text(aircraft));
      file = aircraft;
    } else if (r.file == "post") {
      file = d + "/post.toml";
      p = place(post_text_for(r), r, value, all, "");
      write_text(file, p.text);
    } else if (r.file == "sea-state table") {
      file = d + "/sea_states.toml";
      p = place(kSeaStateText, r, value, all, "");
      write_text(file, p.text);
    } else if (r.file == "campaign") {
      file = d + "/campaign.toml";
      p = place(campaign_text(), r, value, all, "");
      write_text(file, p.text);
    } else if (r.file == "ship") {
      file = d + "/ship.toml";
      p = place(slurp(kShip), r, value, all, "");
      write_text(file, p.text);
      write_text(d + "/case.toml", case_text(aircraft, file));
    } else {
      p = place(with_motion(case_text(aircraft), motion_for(r)), r, value, all, "");
      write_text(d + "/case.toml", p.text);
      file = d + "/case.toml";
    }
    const auto res =
        r.file == "post"       ? run_dicamp("post '" + d + "/no_results' --config '" + file + "'")
        : r.file == "campaign" ? run_dicamp("plan '" + file + "'")
        : r.file == "sea-state table"
            ? run_dicamp("seaway --sea-state-table '" + file + "' --sea-state x --stats")
            : run_dicamp("simulate '" + d + "/case.toml' --duration-s 1");
    const std::string where = r.table + " " + r.key + " = " + value;
    EXPECT_EQ(res.exit_code, 2) << where << "\n" << res.err;
    EXPECT_NE(res.err.find(file + ":" + std::to_string(p.line) + ": "), std::string::npos)
        << where << " (line " << p.line << ")\n"
        << res.err;
    EXPECT_NE(res.err.find(bad_key(r) + " = "), std::string::npos) << where << "\n" << res.err;
    EXPECT_NE(res.err.find(expected_rule(r)), std::string::npos) << where << "\n" << res.err;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(rows.size()));
}

TEST(DescribedBounds, EveryRangeIsRefusedAsACampaignOverrideAtItsLine) {
  const std::string d = scratch_dir("described_bounds_campaign");
  const std::string aircraft_text = slurp(kAircraft);
  int checked = 0;
  for (const ParamRow& r : bounded_rows()) {
    if (!overridable(r)) continue;
    // An override sets a key of a table the file has (the planner does not create tables of
    // the aircraft file); the file test above covers the others.
    if (r.file == "aircraft" && aircraft_text.find("\n" + r.table + "\n") == std::string::npos)
      continue;
    // Nor does it create an array of tables ([[securing.lashing]]) the case template lacks.
    if (r.file == "case" && r.table.rfind("[[", 0) == 0) continue;
    // A campaign derives case seeds: a level setting one is refused before its value is read.
    if (r.override_key == "case.seed") continue;
    const std::string value = literal(r, *r.rule.outside_value());
    std::string motion = motion_for(r).empty()
                             ? "kind = \"seaway\"\nsea_state = \"5\"\nheading_deg = 0.0"
                             : motion_for(r);
    for (std::size_t at; (at = motion.find("\n[motion.")) != std::string::npos;)
      motion.replace(at + 1, 8, "[template.motion.");
    const std::string campaign =
        "[campaign]\nname = \"bounds\"\nseed = 1\nfatigue_channels = \"probe.radial\"\n\n"
        "[template.case]\naircraft = \"" +
        kAircraft + "\"\nship = \"" + kShip +
        "\"\n"
        "duration_s = 10.0\n\n[template.motion]\n" +
        motion + "\n\n[[axis]]\nname = \"bad\"\nkey = \"" + r.override_key +
        "\"\n"
        "values = [" +
        value + "]\np = [1.0]\n";
    write_text(d + "/c.toml", campaign);
    const auto campaign_lines = lines_of(campaign);
    int values_line = 0;
    while (campaign_lines[static_cast<std::size_t>(values_line)].rfind("values = ", 0) != 0)
      ++values_line;
    ++values_line;  // 1-based
    const auto res = run_dicamp("plan '" + d + "/c.toml'");
    const std::string where = r.override_key + " = " + value;
    EXPECT_EQ(res.exit_code, 2) << where << "\n" << res.err;
    // An array's bad element is named after the level: axis[0].values[0][0] = ...
    const std::string element = r.kind == ParamKind::numbers ? "[0]" : "";
    EXPECT_NE(res.err.find(d + "/c.toml:" + std::to_string(values_line) + ": axis[0].values[0]" +
                           element + " = "),
              std::string::npos)
        << where << "\n"
        << res.err;
    EXPECT_NE(res.err.find(expected_rule(r)), std::string::npos) << where << "\n" << res.err;
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

// A table S-N curve's file (post file `file = "curve.csv"`): its columns are the described
// arrays, each value under the array's rule, refused at the file's line and at the row's.
TEST(DescribedBounds, EveryRangeOfATableFilesColumnIsRefusedAtItsRow) {
  const std::string d = scratch_dir("described_bounds_csv");
  int checked = 0;
  for (const ParamRow& r : bounded_rows()) {
    if (r.file != "post" || r.condition != "form = \"table\"" || r.kind != ParamKind::number_list)
      continue;
    const std::string value = core::number_text(*r.rule.outside_value());
    std::string post = post_text_for(r);
    const std::string arrays = "stress_pa = [7.0e8, 1.0e8]\ncycles = [1.0e4, 1.0e7]\n";
    post.replace(post.find(arrays), arrays.size(), "file = \"curve.csv\"\n");
    write_text(d + "/post.toml", post);
    const int file_line =
        static_cast<int>(std::count(post.begin(),
                                    post.begin() + static_cast<long>(post.find("file = ")), '\n')) +
        1;
    const bool stress = r.key == "stress_pa";
    write_text(d + "/curve.csv", "# a table S-N curve\nstress_pa,cycles\n" +
                                     (stress ? value : std::string("7.0e8")) + "," +
                                     (stress ? std::string("1.0e4") : value) + "\n1.0e8,1.0e7\n");
    const auto res = run_dicamp("post '" + d + "/no_results' --config '" + d + "/post.toml'");
    const std::string where = "curve.csv " + r.key + " = " + value;
    EXPECT_EQ(res.exit_code, 2) << where << "\n" << res.err;
    EXPECT_NE(res.err.find(d + "/post.toml:" + std::to_string(file_line) + ": sn_curve[0].file = "),
              std::string::npos)
        << where << "\n"
        << res.err;
    EXPECT_NE(res.err.find(d + "/curve.csv:3: " + r.key + " = " + value + ": " + expected_rule(r)),
              std::string::npos)
        << where << "\n"
        << res.err;
    ++checked;
  }
  EXPECT_EQ(checked, 2);  // stress_pa, cycles
}

// The command line that gives `flag value` to the row's command: the seaway flags on a sea
// state, the flags over a case file on the reference case (--list-channels: a value wrongly let
// through lists the channels instead of running the case).
std::string flag_command(const ParamRow& r, const std::string& flag, const std::string& value) {
  if (r.cli_command == "seaway") return "seaway --sea-state 5 " + flag + " " + value + " --stats";
  if (r.cli_command == "simulate")
    return "simulate '" + kCase + "' " + flag + " " + value + " --list-channels";
  EXPECT_EQ(r.cli_command, "quasistatic") << flag;
  return "quasistatic '" + kCase + "' " + flag + " " + value;
}

TEST(DescribedBounds, EveryRangeIsRefusedAsACommandLineFlag) {
  std::vector<ParamRow> rows = bounded_rows();
  const std::vector<ParamRow> flags = bounded_rows(campaign::described_flags());
  rows.insert(rows.end(), flags.begin(), flags.end());
  int checked = 0, over_a_case = 0;
  for (const ParamRow& r : rows) {
    if (r.cli_command.empty() || !overridable(r)) continue;
    const std::string value = literal(r, *r.rule.outside_value());
    const std::string flag = campaign::flag_of_key(r.key);
    const auto res = run_dicamp(flag_command(r, flag, value));
    EXPECT_EQ(res.exit_code, 2) << r.cli_command << " " << flag << " " << value << "\n" << res.err;
    EXPECT_NE(res.err.find(flag + " " + value + ": " + expected_rule(r)), std::string::npos)
        << r.cli_command << " " << flag << " " << value << "\n"
        << res.err;
    ++checked;
    if (r.cli_command != "seaway") ++over_a_case;
  }
  EXPECT_GE(checked, 10);
  EXPECT_GE(over_a_case, 8);  // simulate: duration, peak window; quasistatic: 7
}

}  // namespace
}  // namespace dicamp::test
