// TomlOverlay (campaign/config/toml_overlay.hpp): values set over a parsed document where the
// reader reads their keys. The expectations are those of the same values written into the file
// (what the planner did before: a patched copy, serialised and parsed again), and each error at
// a value the overlay set is named at the overlay's origin, not at the document's line.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <memory>
#include <string>

#include "campaign/config/key_error.hpp"
#include "campaign/config/toml_overlay.hpp"
#include "campaign/config/toml_reader.hpp"
#include "core/error.hpp"
#include "tests/support/input_error.hpp"

using namespace dicamp::campaign;
using dicamp::test::input_error;

namespace {

constexpr const char* kDoc = R"(name = "base"
[hull]
length_m = 120
beam_m = 16.5
[[station]]
x_m = 1.0
attach_m = [1.0, 2.0, 3.0]
[[station]]
x_m = 2.0
attach_m = [4.0, 5.0, 6.0]
)";

// The overlay's values: nodes of a "campaign" document, which must outlive the reads.
struct Fixture {
  std::shared_ptr<toml::table> doc = std::make_shared<toml::table>(
      toml::parse(std::string_view(kDoc), std::string_view("f.toml")));
  toml::table campaign = toml::parse(std::string_view(R"(beam = 18.0
x = 7.5
elem = 9.5
mode = "wet"
bad = -1.0
)"),
                                     std::string_view("c.toml"));
  std::shared_ptr<TomlOverlay> overlay = std::make_shared<TomlOverlay>();

  OverlayOrigin at(int line, std::string display) { return {"c.toml", line, std::move(display)}; }
  TomlDocument view() const { return TomlDocument::view({doc, doc.get()}, "f.toml", {}, overlay); }
};

}  // namespace

TEST(TomlOverlay, SetValuesReplaceTheFilesAndTheRestIsTheFilesOwn) {
  Fixture f;
  f.overlay->set({{"hull"}, {"beam_m"}}, *f.campaign.get("beam"), f.at(1, "axis[0].values[0]"));
  f.overlay->set({{"station", 1}, {"x_m"}}, *f.campaign.get("x"), f.at(2, "axis[1].values[0]"));
  f.overlay->set({{"station", 0}, {"attach_m", 2}}, *f.campaign.get("elem"), f.at(3, "elem"));
  const TomlDocument doc = f.view();
  const TomlTableReader root = doc.root();
  EXPECT_EQ(root.required_string("name"), "base");
  const TomlTableReader hull = root.required_table("hull");
  EXPECT_EQ(hull.required_double("length_m"), 120.0);
  EXPECT_EQ(hull.required_double("beam_m"), 18.0);
  const auto st = root.table_array("station");
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0].required_double("x_m"), 1.0);
  EXPECT_EQ(st[1].required_double("x_m"), 7.5);
  EXPECT_EQ(st[0].double_array("attach_m"), (std::vector<double>{1.0, 2.0, 9.5}));
  EXPECT_EQ(st[1].double_array("attach_m"), (std::vector<double>{4.0, 5.0, 6.0}));
  root.finish();
  // The document itself is unchanged: the overlay is a view.
  EXPECT_EQ((*f.doc)["hull"]["beam_m"].value<double>(), 16.5);
}

TEST(TomlOverlay, AScaleIsTheFilesValueTimesTheFactorOnce) {
  Fixture f;
  f.overlay->scale({{"hull"}, {"beam_m"}}, 1.1, f.at(4, "phase[0].scale.\"hull.beam_m\""));
  const TomlDocument doc = f.view();
  const TomlTableReader hull = doc.root().required_table("hull");
  EXPECT_TRUE(hull.has("beam_m"));
  EXPECT_EQ(hull.required_double("beam_m"), 16.5 * 1.1);  // the product written into a file
  EXPECT_EQ(hull.required_double("beam_m"), 16.5 * 1.1);  // read twice, scaled once
}

TEST(TomlOverlay, TablesAKeyNeedsExistEmptyForTheReader) {
  Fixture f;
  f.overlay->set({{"wind"}, {"mode"}}, *f.campaign.get("mode"), f.at(5, "axis[2].values[1]"));
  const TomlDocument doc = f.view();
  const TomlTableReader root = doc.root();
  const auto wind = root.optional_table("wind");
  ASSERT_TRUE(wind.has_value());
  EXPECT_EQ(wind->required_string("mode"), "wet");
  EXPECT_FALSE(root.optional_table("hull2").has_value());  // none needs it
}

TEST(TomlOverlay, ABadValueIsNamedWhereTheOverlaySetIt) {
  Fixture f;
  f.overlay->set({{"hull"}, {"beam_m"}}, *f.campaign.get("bad"), f.at(5, "axis[0].values[1]"));
  f.overlay->set({{"station", 0}, {"attach_m", 1}}, *f.campaign.get("bad"), f.at(6, "elem"));
  const TomlDocument doc = f.view();
  const TomlTableReader root = doc.root();
  EXPECT_EQ(
      input_error([&] { root.required_table("hull").required_double("beam_m", Rule::positive()); }),
      "c.toml:5: axis[0].values[1] = -1: must be > 0");
  // One element the overlay set: its origin names it whole; the file's own elements stay the
  // file's.
  const TomlTableReader s0 = root.table_array("station")[0];
  EXPECT_EQ(input_error([&] { s0.double_array("attach_m", 0, Rule::positive()); }),
            "c.toml:6: elem = -1: must be > 0");
  EXPECT_EQ(input_error([&] { s0.double_array("attach_m", 0, Rule{.max = 1.5}); }),
            "f.toml:7: station[0].attach_m[2] = 3: must be <= 1.5");
}

TEST(TomlOverlay, AKeyNoReaderAsksForIsUnknownAtTheOverlaysLine) {
  Fixture f;
  f.overlay->set({{"hull"}, {"beem_m"}}, *f.campaign.get("beam"), f.at(7, "axis[0].values[0]"));
  const TomlDocument doc = f.view();
  const TomlTableReader root = doc.root();
  (void)root.required_string("name");
  const TomlTableReader hull = root.required_table("hull");
  (void)hull.required_double("length_m");
  (void)hull.required_double("beam_m");
  (void)root.table_array("station");
  for (const auto& s : root.table_array("station")) {
    (void)s.required_double("x_m");
    (void)s.double_array("attach_m");
  }
  EXPECT_EQ(input_error([&] { root.finish(); }),
            "c.toml:7: axis[0].values[0]: unknown key (valid keys: length_m, beam_m)");
}

TEST(TomlOverlay, WhatCannotBeAppliedIsRefusedAtTheOverlaysLine) {
  Fixture f;
  f.overlay->scale({{"hull"}, {"draft_m"}}, 2.0, f.at(8, "phase[1].scale.\"hull.draft_m\""));
  f.overlay->set({{"station", 1}, {"attach_m", 5}}, *f.campaign.get("elem"), f.at(9, "far"));
  const TomlDocument doc = f.view();
  const TomlTableReader root = doc.root();
  EXPECT_EQ(input_error([&] { (void)root.required_table("hull").has("draft_m"); }),
            "c.toml:8: phase[1].scale.\"hull.draft_m\": cannot scale 'hull.draft_m': not set in "
            "the template or file");
  EXPECT_EQ(input_error([&] { (void)root.table_array("station")[1].double_array("attach_m"); }),
            "c.toml:9: far: index 5 out of range ('attach_m' has 3 entries)");
}

// A cache of files read by text and overlay keys on the signature: equal for equal values, and
// unequal for values one rounding apart.
TEST(TomlOverlay, TheSignatureTellsValuesApartToTheLastBit) {
  toml::table c = toml::parse(std::string_view("a = 0.30000000000000004\nb = 0.3\n"));
  TomlOverlay x, y, z;
  x.set({{"k"}}, *c.get("a"), {});
  y.set({{"k"}}, *c.get("a"), {});
  z.set({{"k"}}, *c.get("b"), {});
  EXPECT_EQ(x.signature(), y.signature());
  EXPECT_NE(x.signature(), z.signature());
  TomlOverlay s1, s2;
  s1.scale({{"k"}}, 1.1, {});
  s2.scale({{"k"}}, 1.1000000000000001, {});  // the next double up... or the same
  EXPECT_EQ(s1.signature() == s2.signature(), 1.1 == 1.1000000000000001);
}
