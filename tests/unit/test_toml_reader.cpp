#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "campaign/config/toml_reader.hpp"
#include "core/error.hpp"
#include "tests/support/input_error.hpp"

namespace fs = std::filesystem;
using dicamp::InputError;
using namespace dicamp::campaign;

namespace {

std::string write_toml(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(DICAMP_TEST_TMP) / "toml_reader";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

using dicamp::test::input_error;

enum class Surface { dry, wet, oily };
constexpr std::array<std::pair<std::string_view, Surface>, 3> kSurfaceNames{
    {{"dry", Surface::dry}, {"wet", Surface::wet}, {"oily", Surface::oily}}};

}  // namespace

TEST(TomlReader, ReadsTypedValuesNestedTablesArraysAndFallbacks) {
  const std::string path = write_toml("ok.toml", R"(# a campaign
name = "quickstart"
seed = 42
verbose = true
rao_file = "data/rao.csv"
heading_deg = [0, 45, 90.5]

[hull]
length_m = 120        # an integer where a double is asked
beam_m = 16.5
surface = "wet"

[gear.stations]
x_m = 1.0

[[sea_states]]
hs_m = 2.0
tp_s = 8

[[sea_states]]
hs_m = 3.5
tp_s = 9.5
inline = { a = 1, b.c = 2 }
)");
  const TomlDocument doc = TomlDocument::parse_file(path);
  EXPECT_EQ(doc.path(), path);
  const TomlTableReader root = doc.root();
  EXPECT_EQ(root.required_string("name"), "quickstart");
  EXPECT_EQ(root.required_int64("seed", Rule::positive()), 42);
  EXPECT_TRUE(root.required_bool("verbose"));
  EXPECT_FALSE(root.optional_bool("dry_run", false));
  EXPECT_EQ(root.optional_string("label", "none"), "none");
  EXPECT_EQ(root.optional_int64("threads", 4), 4);
  EXPECT_EQ(root.optional_double("dt_s", 0.01), 0.01);
  EXPECT_EQ(root.path_relative_to_file("rao_file"),
            (fs::path(path).parent_path() / "data/rao.csv").string());
  EXPECT_EQ(root.double_array("heading_deg", 3, Rule::range(0, 360)),
            (std::vector<double>{0.0, 45.0, 90.5}));

  const TomlTableReader hull = root.required_table("hull");
  EXPECT_EQ(hull.prefix(), "hull");
  EXPECT_EQ(hull.line(), 8);
  EXPECT_EQ(hull.required_double("length_m", Rule::positive()), 120.0);
  EXPECT_EQ(hull.required_double("beam_m"), 16.5);
  EXPECT_EQ(hull.required_enum("surface", kSurfaceNames), Surface::wet);
  EXPECT_EQ(hull.optional_enum("coating", Surface::dry, kSurfaceNames), Surface::dry);
  EXPECT_EQ(enum_name(Surface::oily, kSurfaceNames), "oily");

  const auto stations = root.required_table("gear").required_table("stations");
  EXPECT_EQ(stations.prefix(), "gear.stations");
  EXPECT_EQ(stations.required_double("x_m"), 1.0);
  EXPECT_FALSE(root.optional_table("aircraft").has_value());

  const auto seas = root.table_array("sea_states");
  ASSERT_EQ(seas.size(), 2u);
  EXPECT_EQ(seas[1].prefix(), "sea_states[1]");
  EXPECT_EQ(seas[1].line(), 20);
  EXPECT_EQ(seas[0].required_double("hs_m"), 2.0);
  EXPECT_EQ(seas[0].required_double("tp_s"), 8.0);
  EXPECT_EQ(seas[1].required_double("tp_s"), 9.5);
  EXPECT_EQ(seas[1].line_of("tp_s"), 22);
  const auto in = seas[1].required_table("inline");
  EXPECT_EQ(in.required_int64("a"), 1);
  EXPECT_EQ(in.required_table("b").required_int64("c"), 2);
  EXPECT_TRUE(root.table_array("no_such_array").empty());
  EXPECT_EQ(input_error([&] { root.finish(); }),
            path + ":21: sea_states[1].hs_m: unknown key (valid keys: tp_s, inline)");
  EXPECT_EQ(seas[1].required_double("hs_m"), 3.5);
  root.finish();
}

TEST(TomlReader, RuleViolationNamesFileLineAndDottedKey) {
  std::string text = "# sea states\n# for the quickstart\n# campaign\n";
  for (int i = 0; i < 3; ++i)
    text += "\n[[sea_states]]\nhs_m = " + std::string(i == 2 ? "-1" : "2") + "\ntp_s = 9\n";
  // Line 14 holds the third hs_m.
  const std::string path = write_toml("quickstart.toml", text);
  const auto root = TomlDocument::parse_file(path).root();
  const auto seas = root.table_array("sea_states");
  ASSERT_EQ(seas.size(), 3u);
  EXPECT_EQ(seas[1].required_double("hs_m", Rule::positive()), 2.0);
  EXPECT_EQ(input_error([&] { seas[2].required_double("hs_m", Rule::positive()); }),
            path + ":14: sea_states[2].hs_m = -1: must be > 0");
  EXPECT_EQ(input_error([&] { seas[2].required_double("tp_s", Rule::range(0, 1)); }),
            path + ":15: sea_states[2].tp_s = 9: must be in [0, 1]");
  EXPECT_EQ(
      input_error([&] { seas[2].optional_int64("tp_s", 1, {.max = 5, .max_exclusive = true}); }),
      path + ":15: sea_states[2].tp_s = 9: must be < 5");
}

TEST(TomlReader, RuleDescriptions) {
  EXPECT_EQ(Rule::positive().describe(), "must be > 0");
  EXPECT_EQ(Rule::non_negative().describe(), "must be >= 0");
  EXPECT_EQ(Rule::range(0, 1).describe(), "must be in [0, 1]");
  EXPECT_EQ((Rule{.min = 0, .max = 360, .max_exclusive = true}).describe(), "must be in [0, 360)");
  EXPECT_EQ((Rule{.min = 0.5, .max = 2.25, .min_exclusive = true}).describe(),
            "must be in (0.5, 2.25]");
  EXPECT_EQ((Rule{.max = 10}).describe(), "must be <= 10");
  EXPECT_EQ(Rule{}.describe(), "");
  EXPECT_TRUE(Rule{}.allows(-1e300));
  EXPECT_FALSE(Rule::positive().allows(0.0));
  EXPECT_TRUE(Rule::non_negative().allows(0.0));
  EXPECT_TRUE(Rule::range(0, 1).allows(1.0));
  EXPECT_FALSE(Rule::range(0, 1).allows(1.0000001));
}

TEST(TomlReader, WrongTypeMessages) {
  const std::string path = write_toml("types.toml", R"(n = 3
[hull]
length_m = "abc"
count = 2.5
flag = 1
name = 7
speed = nan
list = [1, "x", 3]
table = { a = 1 }
)");
  const auto root = TomlDocument::parse_file(path).root();
  const auto hull = root.required_table("hull");
  EXPECT_EQ(input_error([&] { hull.required_double("length_m"); }),
            path + ":3: hull.length_m = \"abc\": expected a number");
  EXPECT_EQ(input_error([&] { hull.required_int64("count"); }),
            path + ":4: hull.count = 2.5: expected an integer");
  EXPECT_EQ(input_error([&] { hull.optional_bool("flag", false); }),
            path + ":5: hull.flag = 1: expected true or false");
  EXPECT_EQ(input_error([&] { hull.required_string("name"); }),
            path + ":6: hull.name = 7: expected a string");
  EXPECT_EQ(input_error([&] { hull.required_double("speed"); }),
            path + ":7: hull.speed = nan: must be a finite number");
  EXPECT_EQ(input_error([&] { hull.double_array("list"); }),
            path + ":8: hull.list[1] = \"x\": expected a number");
  EXPECT_EQ(input_error([&] { hull.double_array("list", 2); }),
            path + ":8: hull.list = [1, \"x\", 3]: expected 2 numbers, got 3");
  EXPECT_EQ(input_error([&] { hull.double_array("count"); }),
            path + ":4: hull.count = 2.5: expected an array of numbers");
  EXPECT_EQ(input_error([&] { hull.required_double("table"); }),
            path + ":9: hull.table = {...}: expected a number");
  EXPECT_EQ(input_error([&] { root.required_table("n"); }), path + ":1: n = 3: expected a table");
  EXPECT_EQ(input_error([&] { root.table_array("hull"); }),
            path + ":2: hull = {...}: expected an array of tables");
}

TEST(TomlReader, MissingRequiredKeyGivesLineOfTable) {
  const std::string path = write_toml("missing.toml", R"(title = "x"

[hull]
length_m = 100

[[gear]]
x_m = 1
[[gear]]
y_m = 2
)");
  const auto root = TomlDocument::parse_file(path).root();
  EXPECT_EQ(input_error([&] { root.required_table("hull").required_double("beam_m"); }),
            path + ":3: hull.beam_m: missing required key");
  EXPECT_EQ(input_error([&] { root.table_array("gear")[1].required_double("x_m"); }),
            path +
                ":8: gear[1].x_m: missing required key (found unknown key 'y_m' at line 9: "
                "misspelt?)");
  EXPECT_EQ(input_error([&] { root.required_int64("seed"); }),
            path + ":1: seed: missing required key");
  EXPECT_EQ(input_error([&] { root.required_table("ship"); }),
            path + ":1: ship: missing required key");
  EXPECT_EQ(input_error([&] { root.required_enum("surface", kSurfaceNames); }),
            path + ":1: surface: missing required key");
}

TEST(TomlReader, UnknownKeyInNestedTable) {
  const std::string path = write_toml("case.toml", R"(# case
title = "c"

[hull]
length_m = 100
beam_m = 15
lenght_m = 101
)");
  const auto root = TomlDocument::parse_file(path).root();
  root.required_string("title");
  const auto hull = root.required_table("hull");
  hull.required_double("length_m");
  hull.required_double("beam_m");
  hull.optional_double("draft_m", 5.0);
  const std::string expected =
      path + ":7: hull.lenght_m: unknown key (valid keys: length_m, beam_m, draft_m)";
  EXPECT_EQ(input_error([&] { hull.finish(); }), expected);
  EXPECT_EQ(input_error([&] { root.finish(); }), expected);  // root finishes its children
}

TEST(TomlReader, UnknownKeysInArraysOfTablesAndAtRoot) {
  const std::string path = write_toml("gear.toml", R"(mass_kg = 5000
colour = "grey"
[gear]
[[gear.stations]]
x_m = 1.0
[[gear.stations]]
x_m = 2.0
x_mm = 3.0
)");
  {
    const auto root = TomlDocument::parse_file(path).root();
    root.required_double("mass_kg");
    for (const auto& st : root.required_table("gear").table_array("stations"))
      st.required_double("x_m");
    EXPECT_EQ(input_error([&] { root.finish(); }),
              path + ":2: colour: unknown key (valid keys: mass_kg, gear)");
    root.has("colour");  // has() makes a key valid
    EXPECT_EQ(input_error([&] { root.finish(); }),
              path + ":8: gear.stations[1].x_mm: unknown key (valid keys: x_m)");
  }
  {  // a table nobody asked about is an unknown key of its parent; several are listed
    const auto root = TomlDocument::parse_file(path).root();
    EXPECT_EQ(input_error([&] { root.finish(); }),
              path +
                  ":1: mass_kg: unknown key (no keys are expected here); also unknown: "
                  "colour (line 2), gear (line 3)");
  }
}

TEST(TomlReader, EnumErrorsListValidValues) {
  const std::string path = write_toml("enum.toml", "[deck]\nsurface = \"wett\"\nother = 3\n");
  const auto deck = TomlDocument::parse_file(path).root().required_table("deck");
  EXPECT_EQ(input_error([&] { deck.required_enum("surface", kSurfaceNames); }),
            path + ":2: deck.surface = \"wett\": unknown value (valid values are dry, wet, oily)");
  EXPECT_EQ(input_error([&] { deck.optional_enum("other", Surface::dry, kSurfaceNames); }),
            path + ":3: deck.other = 3: expected a string (valid values are dry, wet, oily)");
}

TEST(TomlReader, SyntaxErrorsAndMissingFile) {
  const std::string path = write_toml("bad.toml", "a = 1\nb = \n");
  const std::string msg = input_error([&] { TomlDocument::parse_file(path); });
  EXPECT_EQ(msg.rfind(path + ":2:5: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("expected value"), std::string::npos) << msg;
  const std::string dup = write_toml("dup.toml", "a = 1\n\na = 2\n");
  EXPECT_EQ(input_error([&] { TomlDocument::parse_file(dup); }).rfind(dup + ":3:", 0), 0u);
  const std::string missing = (fs::path(DICAMP_TEST_TMP) / "toml_reader/absent.toml").string();
  EXPECT_EQ(input_error([&] { TomlDocument::parse_file(missing); }), "no such file: " + missing);
}

TEST(TomlReader, FailLineOfAndHasUseTheSameFormat) {
  const std::string path = write_toml("fail.toml", "[ship]\nspeed_kn = 40\n");
  const auto ship = TomlDocument::parse_file(path).root().required_table("ship");
  EXPECT_TRUE(ship.has("speed_kn"));
  EXPECT_FALSE(ship.has("heading_deg"));
  EXPECT_EQ(ship.line_of("speed_kn"), 2);
  EXPECT_EQ(ship.line_of("heading_deg"), 1);
  EXPECT_EQ(ship.dotted("speed_kn"), "ship.speed_kn");
  EXPECT_EQ(ship.dotted("odd key"), "ship.\"odd key\"");
  EXPECT_EQ(input_error([&] { ship.fail("speed_kn", "exceeds the ship's maximum of 30"); }),
            path + ":2: ship.speed_kn = 40: exceeds the ship's maximum of 30");
  EXPECT_EQ(input_error([&] { ship.fail("heading_deg", "required when speed_kn > 0"); }),
            path + ":1: ship.heading_deg: required when speed_kn > 0");
  ship.finish();
}

TEST(TomlReader, SameTableTwiceSharesTheKeysRead) {
  const std::string path = write_toml("twice.toml", "[hull]\na = 1\nb = 2\n");
  const auto root = TomlDocument::parse_file(path).root();
  root.required_table("hull").required_double("a");
  root.required_table("hull").required_double("b");
  root.finish();
}

TEST(TomlReader, PathsAndInMemoryDocuments) {
  const auto root = TomlDocument::parse_string(
                        "rel = \"../data/rao.csv\"\nabs = \"/opt/x.csv\"\nempty = \"\"\n"
                        "stations = []\n",
                        "configs/case.toml")
                        .root();
  EXPECT_EQ(root.path_relative_to_file("rel"), "data/rao.csv");
  EXPECT_EQ(root.path_relative_to_file("abs"), "/opt/x.csv");
  EXPECT_EQ(input_error([&] { root.path_relative_to_file("empty"); }),
            "configs/case.toml:3: empty = \"\": must not be empty");
  EXPECT_TRUE(root.table_array("stations").empty());
  root.finish();
  const auto bare = TomlDocument::parse_string("p = \"x.csv\"\n", "case.toml").root();
  EXPECT_EQ(bare.path_relative_to_file("p"), "x.csv");
}

TEST(TomlReader, KindNamesTheReadThatAcceptsEachValue) {
  const TomlDocument doc = TomlDocument::parse_string(R"(i = 3
x = 2.5
big = inf
b = false
s = "dry"
t = { a = 1 }
rows = [{ a = 1 }, { a = 2 }]
xs = [1, 2.5]
empty = []
names = ["a", "b"]
mixed = [1, "a"]
nested = [[1]]
bad = [1.0, nan]
day = 2026-12-17
)",
                                                      "kinds.toml");
  const TomlTableReader t = doc.root();
  EXPECT_EQ(t.kind("i"), TomlKind::integer);
  EXPECT_EQ(t.kind("x"), TomlKind::number);
  EXPECT_EQ(t.kind("big"), TomlKind::other);  // required_double rejects inf
  EXPECT_EQ(t.kind("b"), TomlKind::boolean);
  EXPECT_EQ(t.kind("s"), TomlKind::string);
  EXPECT_EQ(t.kind("t"), TomlKind::table);
  EXPECT_EQ(t.kind("rows"), TomlKind::table_array);
  EXPECT_EQ(t.kind("xs"), TomlKind::number_array);
  EXPECT_EQ(t.kind("empty"), TomlKind::number_array);
  EXPECT_EQ(t.kind("names"), TomlKind::string_array);
  EXPECT_EQ(t.kind("mixed"), TomlKind::other);
  EXPECT_EQ(t.kind("nested"), TomlKind::other);
  EXPECT_EQ(t.kind("bad"), TomlKind::other);
  EXPECT_EQ(t.kind("day"), TomlKind::other);
  EXPECT_EQ(t.kind("nope"), TomlKind::absent);
  EXPECT_EQ(t.double_array("xs"), (std::vector<double>{1.0, 2.5}));
  for (const TomlTableReader& row : t.table_array("rows")) EXPECT_GT(row.required_int64("a"), 0);
  t.finish();  // kind() marked every present key as valid
}
