// The two ways from a campaign override to a value must agree (issue 14, toml_overlay.hpp): a
// planned case is read over the campaign's files as parsed once, its phase's and levels' values
// applied where the reader reads their keys (read_planned_case), while the text its results
// carry is the files with the same overrides written in (apply_override) and read back as a
// case file of its own. test_case_overlay.cpp checks one hand-made campaign; this one draws a
// fixed-seed family of campaigns over many override shapes (set and scale; keys of the case
// template, the aircraft and the ship file; tables and keys the files lack; elements of arrays
// and of arrays of tables; integers for doubles; level tables, value axes and phases; inline,
// sub-table and nested spellings) and compares, for every planned case, the parameters read
// both ways, and each override's value against the value it must give. A second test draws bad
// overrides (a value outside its rule, an unknown key, a scale of an absent key, an index out
// of range, a key into what is not a table) and expects `dicamp plan` to name the campaign
// file's line and key of each.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "campaign/config/case_config.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "core/seaway.hpp"
#include "tests/support/input_error.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"
#include "tests/system/record_support.hpp"

using namespace dicamp::test;
using namespace dicamp::campaign;

namespace {

// The seaway's splitmix64: the same draws on every platform (std:: distributions are not
// portable).
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : rng_(seed) {}
  std::uint64_t next() { return rng_.next(); }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
  bool coin() { return below(2) == 1; }
  // How often each way of a knob was drawn (by its first item's key and set or scale): the
  // family leans towards those drawn least, so that every one reaches some case.
  std::map<std::string, int> used;

 private:
  dicamp::core::SplitMix64 rng_;
};

// One override: a dotted key (with its file prefix), set or scale, the value as TOML text.
struct Item {
  std::string key;
  bool scale = false;
  std::vector<std::string> choices;  // value literals (factors for a scale)
  bool needs_operation = false;      // the template's own [operation] (yaw_deg, cg_offset_m)
};

// Overrides of one key (or of keys that go together), never two of them in one case: each way
// is a list of items applied together. Different knobs never share a key (nor an array and its
// elements), so a campaign that gives every phase and axis knobs of their own never sets a key
// twice in one case.
struct Knob {
  std::vector<std::vector<Item>> ways;
};

Item set(std::string key, std::vector<std::string> v, bool needs_operation = false) {
  return {std::move(key), false, std::move(v), needs_operation};
}
Item scale(std::string key, std::vector<std::string> v, bool needs_operation = false) {
  return {std::move(key), true, std::move(v), needs_operation};
}

// Values inside every rule of docs/config-reference.md (relations included: a tire's
// deflection under its radius, a gas volume over its swept volume, Cb against the displacement)
// for any combination of them, so that every drawn campaign plans.
std::vector<Knob> case_knobs() {
  return {
      {{{set("operation.cg_offset_m", {"[0.1, 0.0, 0.0]", "[0, 0.05, -0.02]"})},
        {set("operation.cg_offset_m[1]", {"0.05", "-0.02", "0"}, true)}}},
      {{{set("operation.yaw_deg", {"5.0", "-3"})},
        {scale("operation.yaw_deg", {"1.5", "2"}, true)}}},
      {{{set("operation.tire_servicing", {"0.9", "1.1", "1"})}}},
      {{{set("operation.oleo_servicing", {"0.95", "1.05"})}}},
      {{{set("operation.mass_kg", {"9500", "10200.0"})}}},
      {{{set("operation.surface", {"\"wet\"", "\"oily\""})}}},
      {{{set("securing.probe_preload_n", {"5000.0", "12000"})}}},
      {{{set("securing.probe", {"\"engaged\"", "\"free\""})}}},
      {{{set("wind.offset_deg", {"30.0", "-30", "15.5"})}}},
      {{{set("wind.speed_kn", {"10.0", "20"})}, {scale("wind.speed_kn", {"1.5"})}}},
      {{{set("solver.rel_tol", {"1e-7", "2e-6"})}}},
      {{{set("solver.h_max_s", {"0.02", "0.04"})}}},
      {{{set("solver.max_steps", {"50000000", "1000000"})}}},
      {{{set("case.duration_s", {"2.0", "3"})}, {scale("case.duration_s", {"2", "1.5"})}}},
      {{{set("case.ramp_s", {"1", "2.5"})}, {scale("case.ramp_s", {"0.5"})}}},
      {{{set("case.output_rate_hz", {"20"})}, {scale("case.output_rate_hz", {"2"})}}},
      {{{set("motion.spreading_s", {"2.0", "4"})}}},
      {{{set("motion.omega_max_rad_s", {"3.0", "2"})}}},
      {{{set("motion.gamma", {"2.0", "5"})}}},
      // A whole array of tables the template lacks.
      {{{set("securing.lashing",
             {"[{ name = \"fwd\", stiffness_n_m = 1e6, aircraft_point = \"lash_fwd_left\", "
              "deck_point = \"eye_fwd_left\" }]",
              "[{ name = \"a\", stiffness_n_m = 2e6, slack_m = 0.05, aircraft_point = "
              "\"lash_aft_left\", deck_point = \"eye_aft_left\" }, { name = \"b\", "
              "stiffness_n_m = 2000000, aircraft_point = \"lash_aft_right\", deck_m = [-45.5, "
              "4.5, -5.5] }]"})}}},
  };
}

std::vector<Knob> aircraft_knobs() {
  const std::string a = "aircraft_file.";
  std::vector<Knob> k = {
      {{{set(a + "aircraft.mass_kg", {"9500.0", "10500"})},
        {scale(a + "aircraft.mass_kg", {"1.02", "0.97"})}}},
      {{{scale(a + "aircraft.inertia.ixx_kg_m2", {"1.1", "0.9"})}}},
      {{{set(a + "aircraft.inertia.ixy_kg_m2", {"100.0", "-200"})}}},
      {{{set(a + "station[0].tire.stiffness_stage[0].k1_n_m", {"6e5", "550000"})},
        {scale(a + "station[0].tire.stiffness_stage[0].k1_n_m", {"0.9"})}}},
      {{{scale(a + "station[1].tire.stiffness_stage[0].k3_n_m3", {"1.2"})}}},
      {{{set(a + "station[2].tire.stiffness_stage[0].k2_n_m2", {"1e6", "-2000"})}}},
      {{{set(a + "station[0].attach_m[2]", {"0.9", "1"})},
        {set(a + "station[0].attach_m", {"[4.1, 0.0, 0.85]", "[4.3, 0, 0.9]"})}}},
      {{{set(a + "station[1].attach_m[0]", {"-1.2", "-1"})}}},
      {{{scale(a + "probe.vertical_stiffness_n_m", {"0.8"})}}},
      {{{set(a + "probe.tip_m[2]", {"1.70", "1.75"})}}},
      {{{set(a + "probe.radial_damping_n_s_m", {"1.5e4", "10000"})}}},
      {{{scale(a + "aero.side_area_m2", {"1.2"})}, {set(a + "aero.cd_side", {"1", "0.8"})}}},
      {{{set(a + "aero.center_of_pressure_m", {"[-1.0, 0, -0.5]"})}}},
      {{{set(a + "rotor.max_force_fraction", {"0.25"})}}},
      {{{set(a + "limits.oleo_force_n", {"1.1e5", "130000"})}}},
      {{{set(a + "point[4].position_m[0]", {"-7.4", "-7"})}}},
  };
  for (const std::string s : {"station[0].", "station[1].", "station[2]."}) {
    const std::string p = a + s;
    k.push_back({{{set(p + "oleo.precharge_pressure_pa", {"1.8e6", "2000000"})},
                  {scale(p + "oleo.precharge_pressure_pa", {"1.05", "0.95"})}}});
    k.push_back({{{scale(p + "oleo.gas_volume_m3", {"1.1", "0.9"})}}});
    k.push_back({{{set(p + "oleo.polytropic_exponent", {"1.1", "1"})}}});
    k.push_back(
        {{{set(p + "oleo.seal_friction_n", {"250"})}, {scale(p + "oleo.seal_friction_n", {"2"})}}});
    k.push_back({{{scale(p + "oleo.compression_damping[1].coefficient", {"1.2"})},
                  {set(p + "oleo.compression_damping[1].coefficient", {"7000.0"})},
                  {set(p + "oleo.compression_damping[0].exponent", {"1", "1.2"})},
                  // The whole array of tables: a way of its elements' knob, never with them.
                  {set(p + "oleo.compression_damping",
                       {"[{ v_start_m_s = 0.0, coefficient = 35000.0 }, { v_start_m_s = 0.1, "
                        "coefficient = 11000, exponent = 2 }]"})}}});
    // A table the file lacks, with both of its required keys.
    k.push_back({{{set(p + "oleo.extension_relief.crack_force_n", {"60000.0", "70000"}),
                   set(p + "oleo.extension_relief.open_damping_n_s_m", {"3000", "4e3"})}}});
    k.push_back({{{scale(p + "tire.radius_m", {"1.05", "0.95"})}}});
    k.push_back({{{set(p + "tire.lateral_stiffness_n_m", {"3e5", "400000"})}}});
    k.push_back({{{set(p + "tire.damping_ramp_m", {"0.003"})}}});
    k.push_back({{{scale(p + "unsprung_mass_kg", {"1.1"})}}});
  }
  return k;
}

std::vector<Knob> ship_knobs() {
  const std::string s = "ship_file.";
  return {
      {{{set(s + "hull.gm_m", {"1.2", "1"})}, {scale(s + "hull.gm_m", {"1.25", "0.9"})}}},
      {{{scale(s + "hull.roll_damping_ratio", {"0.5"})}}},
      {{{set(s + "hull.roll_period_s", {"11.8", "12"})}}},
      {{{set(s + "hull.roll_gyradius_m", {"5.62"})}}},
      {{{scale(s + "hull.block_coefficient", {"1.02"})}}},
      {{{scale(s + "ship.displacement_t", {"1.01"})}}},
      {{{set(s + "deck.landing_spot_m[0]", {"-41.5", "-43"})},
        {set(s + "deck.landing_spot_m", {"[-42.0, 0.0, -5.0]", "[-40, 0, -5.5]"})}}},
      {{{set(s + "deck.positions.traverse[0]", {"-34.0", "-33"})}}},
      {{{set(s + "deck.point[1].position_m[1]", {"3.2", "3"})}}},
  };
}

std::vector<Knob> all_knobs(bool template_operation) {
  std::vector<Knob> out;
  for (auto* list : {&case_knobs, &aircraft_knobs, &ship_knobs})
    for (Knob& k : list()) {
      Knob kept;
      for (auto& way : k.ways) {
        bool can = true;
        for (const Item& it : way) can = can && (template_operation || !it.needs_operation);
        if (can) kept.ways.push_back(std::move(way));
      }
      if (!kept.ways.empty()) out.push_back(std::move(kept));
    }
  return out;
}

// An override as written: where, and as the planner names it in its errors.
struct Written {
  std::string key;
  bool scale = false;
  std::string literal;
  int line = 0;
  std::string display;
  bool bad = false;  // the one bad override of OverlayDifferential.ABadOverride...
};

// A phase or a level: the overrides it applies.
using Block = std::vector<Written>;

// A campaign's text with its line count, and what each phase and level of it overrides (axes
// from 2 on: tiny_campaign's heading and speed are axes 0 and 1).
struct Campaign {
  std::string text;
  int next_line = 1;
  bool template_operation = false;
  std::vector<Block> phases;
  std::map<int, std::vector<Block>> axes;
  // A bad override to place: in phase bad_phase, else in a level of the last axis.
  const Item* bad = nullptr;
  int bad_phase = -1, last_axis = -1;
  int add(const std::string& line) {
    text += line + "\n";
    return next_line++;
  }
};

bool bare(const std::string& k) {
  for (char c : k)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

std::string shown(const std::string& k) { return bare(k) ? k : "\"" + k + "\""; }

// Writes a block's set and scale tables in one of three spellings: inline tables of quoted
// dotted keys, sub-tables of the block (one key a line), or inline tables nested by each key's
// first part. Sub-tables end the block's own keys: they come last.
void write_overrides(Campaign& c, const std::string& display, const std::string& table, Block& b,
                     int style) {
  for (const bool sc : {false, true}) {
    const std::string what = sc ? "scale" : "set";
    std::vector<Written*> list;
    for (Written& w : b)
      if (w.scale == sc) list.push_back(&w);
    if (list.empty()) continue;
    if (style == 1) {
      c.add("[" + table + "." + what + "]");
      for (Written* w : list) {
        w->line = c.add("\"" + w->key + "\" = " + w->literal);
        w->display = display + "." + what + "." + shown(w->key);
      }
      continue;
    }
    std::string line = what + " = { ";
    if (style == 0) {
      for (std::size_t i = 0; i < list.size(); ++i) {
        line += (i ? ", \"" : "\"") + list[i]->key + "\" = " + list[i]->literal;
        list[i]->display = display + "." + what + "." + shown(list[i]->key);
      }
    } else {
      std::map<std::string, std::vector<Written*>> by_first;
      for (Written* w : list) by_first[w->key.substr(0, w->key.find('.'))].push_back(w);
      bool first_table = true;
      for (auto& [first, ws] : by_first) {
        line += std::string(first_table ? "" : ", ") + first + " = { ";
        first_table = false;
        for (std::size_t i = 0; i < ws.size(); ++i) {
          const std::string rest = ws[i]->key.substr(first.size() + 1);
          line += (i ? ", \"" : "\"") + rest + "\" = " + ws[i]->literal;
          ws[i]->display = display + "." + what + "." + first + "." + shown(rest);
        }
        line += " }";
      }
    }
    const int at = c.add(line + " }");
    for (Written* w : list) w->line = at;
  }
}

std::string way_name(const std::vector<Item>& way) {
  return way[0].key + (way[0].scale ? " *=" : " =");
}

// The way of `k` drawn least so far (the first of them from a drawn start), and its count.
std::pair<std::size_t, int> least_drawn(Draws& d, const Knob& k) {
  const std::size_t start = static_cast<std::size_t>(d.below(static_cast<int>(k.ways.size())));
  std::pair<std::size_t, int> best{0, -1};
  for (std::size_t i = 0; i < k.ways.size(); ++i) {
    const std::size_t w = (start + i) % k.ways.size();
    const int n = d.used[way_name(k.ways[w])];
    if (best.second < 0 || n < best.second) best = {w, n};
  }
  return best;
}

// A block's overrides: 1 to 5 knobs of `pool` (each a way with its values drawn; of two knobs
// drawn, the one with a way drawn less), 0 now and then.
Block draw_block(Draws& d, const std::vector<const Knob*>& pool) {
  Block b;
  const int n = d.below(8) == 0 ? 0 : 1 + d.below(std::min<int>(5, static_cast<int>(pool.size())));
  std::vector<const Knob*> left = pool;
  for (int i = 0; i < n && !left.empty(); ++i) {
    std::size_t at = static_cast<std::size_t>(d.below(static_cast<int>(left.size())));
    const std::size_t other = static_cast<std::size_t>(d.below(static_cast<int>(left.size())));
    if (least_drawn(d, *left[other]).second < least_drawn(d, *left[at]).second) at = other;
    const Knob& k = *left[at];
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(at));
    const std::vector<Item>& way = k.ways[least_drawn(d, k).first];
    ++d.used[way_name(way)];
    for (const Item& it : way)
      b.push_back(
          {it.key, it.scale,
           it.choices[static_cast<std::size_t>(d.below(static_cast<int>(it.choices.size())))], 0,
           "", false});
  }
  return b;
}

std::string probabilities(std::size_t n, std::size_t k) {
  if (n == 1) return "1.0";
  if (n == 2) return "0.5";
  return k + 1 == n ? "0.5" : "0.25";  // three levels: 0.25, 0.25, 0.5
}

// An axis whose levels are tables (name, p, set/scale), or one of `values` of a key.
void write_axis(Draws& d, Campaign& c, int index, std::vector<const Knob*> pool) {
  const std::string name = "x" + std::to_string(index);
  const std::string display = "axis[" + std::to_string(index) + "]";
  std::vector<Block>& levels = c.axes[index];
  const bool bad_here = c.bad && c.bad_phase < 0 && index == c.last_axis;
  const int kind = bad_here ? 1 + d.below(3) : d.below(4);
  // A values axis: a knob's set item, its choices the values.
  for (std::size_t i = 0; kind == 0 && i < pool.size(); ++i) {
    const std::vector<Item>& way = pool[i]->ways[0];
    if (way.size() != 1 || way[0].scale || way[0].choices.size() < 2 || way[0].choices[0][0] == '[')
      continue;  // (levels of array values would all be named "0")
    const Item& it = way[0];
    c.add("[[axis]]");
    c.add("name = \"" + name + "\"");
    c.add("key = \"" + it.key + "\"");
    std::string vals = "values = [", ps = "p = [";
    for (std::size_t k = 0; k < it.choices.size(); ++k) {
      vals += (k ? ", " : "") + it.choices[k];
      ps += (k ? ", " : "") + probabilities(it.choices.size(), k);
    }
    const int line = c.add(vals + "]");
    c.add(ps + "]");
    for (std::size_t k = 0; k < it.choices.size(); ++k)
      levels.push_back({{it.key, false, it.choices[k], line,
                         display + ".values[" + std::to_string(k) + "]", false}});
    return;
  }
  c.add("[[axis]]");
  c.add("name = \"" + name + "\"");
  // A key whose value each level gives (`value`), beside their own set and scale.
  const Item* keyed = nullptr;
  if (kind == 1 && pool.size() > 1 && pool[0]->ways[0].size() == 1 && !pool[0]->ways[0][0].scale) {
    keyed = &pool[0]->ways[0][0];
    pool.erase(pool.begin());
    c.add("key = \"" + keyed->key + "\"");
  }
  const std::size_t n = 2 + static_cast<std::size_t>(d.below(2));
  const std::size_t bad_level =
      bad_here ? static_cast<std::size_t>(d.below(static_cast<int>(n))) : n;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string at = display + ".levels[" + std::to_string(k) + "]";
    Block b = draw_block(d, pool);
    if (k == bad_level) b.push_back({c.bad->key, c.bad->scale, c.bad->choices[0], 0, "", true});
    c.add("[[axis.levels]]");
    c.add("name = \"l" + std::to_string(k) + "\"");
    c.add("p = " + probabilities(n, k));
    Written value;
    if (keyed) {
      value = {keyed->key, false, keyed->choices[k % keyed->choices.size()], 0, "", false};
      value.line = c.add("value = " + value.literal);
      value.display = at + ".value";
    }
    write_overrides(c, at, "axis.levels", b, d.below(3));
    if (keyed) b.push_back(value);
    levels.push_back(std::move(b));
  }
}

// The key an override changes, less the element it may index: "probe.tip_m" of "probe.tip_m[2]".
std::string whole_key(const std::string& key) {
  return key.back() == ']' ? key.substr(0, key.rfind('[')) : key;
}

// Whether overrides of `a` and `b` change one value: the same key, or one inside the other.
bool overlapping(const std::string& a, const std::string& b) {
  const std::string x = whole_key(a), y = whole_key(b);
  const auto inside = [](const std::string& in, const std::string& of) {
    return in.size() > of.size() && in.compare(0, of.size(), of) == 0 &&
           (in[of.size()] == '.' || in[of.size()] == '[');
  };
  return x == y || inside(x, y) || inside(y, x);
}

// Whether a good override at `a` could hide or change the error of a bad one at `b`: one value,
// or keys of one table (a table a good override creates with its required keys).
bool near(const std::string& a, const std::string& b) {
  const std::string x = whole_key(a), y = whole_key(b);
  return overlapping(a, b) || x.substr(0, x.rfind('.')) == y.substr(0, y.rfind('.'));
}

bool overlap(const Knob& a, const Knob& b) {
  for (const auto& wa : a.ways)
    for (const Item& x : wa)
      for (const auto& wb : b.ways)
        for (const Item& y : wb)
          if (overlapping(x.key, y.key)) return true;
  return false;
}

// A campaign of tiny_campaign's single heading and speed with 0 to 2 phases and 1 to 3 axes,
// the knobs dealt out so that no two of them in one case set the same key; with `bad`, that
// override too (in a phase or a level of the last axis), and no knob near it.
// template_operation: whether the template has its own [operation] (-1: drawn).
Campaign draw_campaign(Draws& d, const std::string& name, const Item* bad = nullptr,
                       int template_operation = -1) {
  Campaign c;
  const std::string head = tiny_campaign(name, 1, 1);
  c.next_line = 1 + static_cast<int>(std::count(head.begin(), head.end(), '\n'));
  c.text = head;
  c.template_operation = template_operation < 0 ? d.coin() : template_operation == 1;
  if (c.template_operation) {
    c.add("[template.operation]");
    c.add("yaw_deg = 2");  // an integer for a double, scaled into a double
    c.add("cg_offset_m = [0.0, 0.0, 0.0]");
  }
  const std::vector<Knob> knobs = all_knobs(c.template_operation);
  std::vector<const Knob*> deck;
  for (const Knob& k : knobs) {
    bool clear = true;
    for (const auto& way : k.ways)
      for (const Item& it : way) clear = clear && !(bad && near(it.key, bad->key));
    if (clear) deck.push_back(&k);
  }
  for (std::size_t i = deck.size(); i > 1; --i)
    std::swap(deck[i - 1], deck[static_cast<std::size_t>(d.below(static_cast<int>(i)))]);
  const int n_axes = 1 + d.below(3);
  const int n_phases = d.below(3);
  c.bad = bad;
  c.last_axis = 1 + n_axes;
  if (bad && n_phases > 0 && d.coin()) c.bad_phase = d.below(n_phases);
  // Slot 0 the phases', slot 1 + a axis a's; a knob that overlaps one of another slot (an
  // element and its whole array) is left out: a contradiction (AnArrayAndItsElementInOneCase...).
  const std::size_t per = deck.size() / static_cast<std::size_t>(n_axes + 1);
  std::vector<std::vector<const Knob*>> pools(static_cast<std::size_t>(n_axes + 1));
  for (std::size_t i = 0; i < per * pools.size(); ++i) {
    bool clear = true;
    for (std::size_t slot = 0; slot < pools.size(); ++slot)
      for (const Knob* other : pools[slot])
        clear = clear && (slot == i / per || !overlap(*deck[i], *other));
    if (clear) pools[i / per].push_back(deck[i]);
  }
  auto pool = [&](int slot) { return pools[static_cast<std::size_t>(slot)]; };
  for (int p = 0; p < n_phases; ++p) {
    const std::string display = "phase[" + std::to_string(p) + "]";
    c.phases.push_back(draw_block(d, pool(0)));
    if (p == c.bad_phase)
      c.phases.back().push_back({bad->key, bad->scale, bad->choices[0], 0, "", true});
    c.add("[[phase]]");
    c.add("name = \"ph" + std::to_string(p) + "\"");
    c.add("time_s = " + std::to_string(p + 1) + ".0");
    write_overrides(c, display, "phase", c.phases.back(), d.below(3));
  }
  if (c.phases.empty()) c.phases.emplace_back();  // the one phase "all"
  for (int a = 0; a < n_axes; ++a) write_axis(d, c, 2 + a, pool(1 + a));
  return c;
}

// The bad override of a campaign drawn with one.
const Written& bad_of(const Campaign& c) {
  for (const Block& b : c.phases)
    for (const Written& w : b)
      if (w.bad) return w;
  for (const auto& [a, levels] : c.axes)
    for (const Block& b : levels)
      for (const Written& w : b)
        if (w.bad) return w;
  throw std::logic_error("no bad override placed");
}

// The entries in which two logs differ, "key: a | b" a line ("" if none): a whole dump is
// three hundred lines.
std::string differences(const ParameterLog& a, const ParameterLog& b) {
  std::map<std::string, std::pair<std::string, std::string>> both;
  for (const auto& [k, v] : a.entries()) both[k].first = logged_text(v);
  for (const auto& [k, v] : b.entries()) both[k].second = logged_text(v);
  std::string out;
  for (const auto& [k, v] : both)
    if (v.first != v.second && k != "case.aircraft" && k != "case.ship")
      out += "\n  " + k + ": " + (v.first.empty() ? "(absent)" : v.first) + " | " +
             (v.second.empty() ? "(absent)" : v.second);
  return out;
}

std::vector<double> numbers(std::string list) {
  for (char& ch : list)
    if (ch == '[' || ch == ']' || ch == ',') ch = ' ';
  std::istringstream in(list);
  std::vector<double> v;
  for (std::string w; in >> w;) v.push_back(std::strtod(w.c_str(), nullptr));
  return v;
}

// What the log of a case with override `w` must hold at its key, as logged_text writes it: the
// literal's value, the base value times a factor (in doubles, as a scale written into the file
// is), an array with one element set.
std::pair<std::string, std::string> expected(const Written& w, const ParameterLog& base) {
  std::string key = w.key;
  int element = -1;
  if (key.back() == ']') {
    const auto br = key.rfind('[');
    element = std::atoi(key.c_str() + br + 1);
    key.erase(br);
  }
  const auto b = base.entries().find(key);
  if (w.scale) {
    if (b == base.entries().end()) return {key, "(not in the base case)"};
    const double x = b->second.kind == LoggedValue::integer
                         ? static_cast<double>(b->second.integer_value)
                         : b->second.number_value;
    return {key,
            logged_text({LoggedValue::number, 0, x * std::strtod(w.literal.c_str(), nullptr), ""})};
  }
  if (w.literal[0] == '"')
    return {key,
            logged_text({LoggedValue::string, 0, 0.0, w.literal.substr(1, w.literal.size() - 2)})};
  if (element >= 0) {
    if (b == base.entries().end()) return {key, "(not in the base case)"};
    std::vector<double> v = numbers(b->second.text_value);
    v.at(static_cast<std::size_t>(element)) = std::strtod(w.literal.c_str(), nullptr);
    return {key, number_list_text(v)};
  }
  if (w.literal.starts_with("[{")) return {"", ""};  // tables: their keys' values, not checked
  if (w.literal[0] == '[') return {key, number_list_text(numbers(w.literal))};
  const double x = std::strtod(w.literal.c_str(), nullptr);
  if (b != base.entries().end() && b->second.kind == LoggedValue::integer)
    return {key, logged_text({LoggedValue::integer, static_cast<std::int64_t>(x), 0.0, ""})};
  return {key, logged_text({LoggedValue::number, 0, x, ""})};
}

// The parameters of tiny_campaign's one case with no overrides (and the template's
// [operation] of draw_campaign, or not).
ParameterLog base_parameters(const std::string& dir, bool template_operation) {
  const std::string path = dir + "/base" + std::to_string(template_operation) + ".toml";
  write_text(path, tiny_campaign("base", 1, 1) +
                       (template_operation
                            ? "[template.operation]\nyaw_deg = 2\ncg_offset_m = [0.0, 0.0, 0.0]\n"
                            : ""));
  const CampaignPlan p = plan_campaign(path);
  return read_planned_case(p, p.cases.at(0)).parameters;
}

// The overrides of a planned case's first combination: its phase's and its levels'.
std::vector<Written> overrides_of(const Campaign& c, const PlannedCase& pc) {
  std::vector<Written> out = c.phases.at(pc.phase);
  for (const auto& [a, levels] : c.axes)
    if (pc.chosen.at(static_cast<std::size_t>(a)) >= 0) {
      const Block& b = levels.at(static_cast<std::size_t>(pc.chosen[static_cast<std::size_t>(a)]));
      out.insert(out.end(), b.begin(), b.end());
    }
  return out;
}

std::string described(const std::vector<Written>& ws) {
  std::string s;
  for (const Written& w : ws)
    s += "\n  line " + std::to_string(w.line) + ": " + w.display + (w.scale ? " *= " : " = ") +
         w.literal;
  return s;
}

}  // namespace

constexpr int kCampaigns = 32;

TEST(OverlayDifferential, TheOverlayAndTheRecordTextReadTheSameValues) {
  const std::string dir = scratch_dir("overlay_differential");
  const ParameterLog base[2] = {base_parameters(dir, false), base_parameters(dir, true)};
  Draws d(0x5eed0012);
  std::size_t cases = 0, overrides = 0;
  // Every way of every knob, set or scale, reaches some case of the family.
  std::map<std::string, int> drawn;
  for (const Knob& k : all_knobs(true))
    for (const auto& way : k.ways)
      for (const Item& it : way) drawn[it.key + (it.scale ? " *=" : " =")] = 0;
  for (int g = 0; g < kCampaigns; ++g) {
    const Campaign c = draw_campaign(d, "diff" + std::to_string(g));
    const std::string path = dir + "/c" + std::to_string(g) + ".toml";
    write_text(path, c.text);
    CampaignPlan p;
    try {
      p = plan_campaign(path);
    } catch (const std::exception& e) {
      ADD_FAILURE() << path << " does not plan: " << e.what();
      continue;
    }
    for (const PlannedCase& pc : p.cases) {
      const std::vector<Written> ws = overrides_of(c, pc);
      const ParameterLog read = read_planned_case(p, pc).parameters;
      const ParameterLog record = record_parameters(p, pc, dir);
      EXPECT_TRUE(canonical(record) == canonical(read))
          << path << " case " << pc.id << ", record | overlay:" << differences(record, read)
          << "\n after" << described(ws);
      for (const Written& w : ws) {
        ++drawn[w.key + (w.scale ? " *=" : " =")];
        const auto [key, value] = expected(w, base[c.template_operation]);
        if (key.empty()) continue;
        const auto it = read.entries().find(key);
        EXPECT_EQ(it == read.entries().end() ? "(absent)" : logged_text(it->second), value)
            << path << " case " << pc.id << ": " << key << " after" << described({w});
        ++overrides;
      }
      ++cases;
    }
  }
  // The family is large enough to mean something (the counts are those of the fixed seed).
  EXPECT_GT(cases, 100u);
  EXPECT_GT(overrides, 300u);
  for (const auto& [what, n] : drawn) EXPECT_GT(n, 0) << what << " reached no case";
  std::printf("%zu cases, %zu overrides checked\n", cases, overrides);
}

namespace {

// The campaign of one phase and one level that set `phase` and `level` (dotted key = value).
CampaignPlan plan_of_two(const std::string& dir, const std::string& phase,
                         const std::string& level) {
  const std::string path = dir + "/c.toml";
  write_text(path, tiny_campaign("order", 1, 1) +
                       "[[phase]]\nname = \"a\"\ntime_s = 1.0\nset = { " + phase +
                       " }\n[[axis]]\nname = \"l\"\n[[axis.levels]]\nname = \"l0\"\np = 1.0\n" +
                       "set = { " + level + " }\n");
  return plan_campaign(path);
}

// What the two ways read at `key` in the one case of a campaign: the record's, the overlay's.
std::pair<std::string, std::string> both_at(const CampaignPlan& p, const std::string& dir,
                                            const std::string& key) {
  const ParameterLog read = read_planned_case(p, p.cases.at(0)).parameters;
  const ParameterLog record = record_parameters(p, p.cases.at(0), dir);
  return {logged_text(record.entries().at(key)), logged_text(read.entries().at(key))};
}

}  // namespace

// Two elements of one array set by two overrides of one case: both ways give both elements
// over the file's array.
TEST(OverlayDifferential, ElementsOfOneArrayReadTheSameValues) {
  const std::string dir = scratch_dir("overlay_two_elements");
  const std::string key = "aircraft_file.station[0].attach_m";
  auto [record, read] =
      both_at(plan_of_two(dir, "\"" + key + "[0]\" = 4", "\"" + key + "[2]\" = 1"), dir, key);
  EXPECT_EQ(record, "[4, 0, 1]");
  EXPECT_EQ(read, record);
}

// An array and one of its elements (or a key inside an element of an array of tables) set by
// two overrides of one case, in either order: which one holds would depend on the order of the
// phases and axes, so the planner refuses the pair as a contradiction, at the later override's
// line. Before (session 12, found by this test): not refused; the record text applied them in
// order while the overlay read the element over the array whatever came first, so the solver's
// case and the record its results carry disagreed.
TEST(OverlayDifferential, AnArrayAndItsElementInOneCaseAreAContradiction) {
  const std::string dir = scratch_dir("overlay_array_and_element");
  const std::string key = "aircraft_file.station[0].attach_m";
  const std::string damping = "aircraft_file.station[1].oleo.compression_damping";
  const std::string stages = "[{ v_start_m_s = 0.0, coefficient = 35000.0 }]";
  for (const auto& [phase, level] : std::vector<std::pair<std::string, std::string>>{
           {"\"" + key + "\" = [4.1, 0.0, 0.8]", "\"" + key + "[2]\" = 0.9"},
           {"\"" + key + "[2]\" = 0.9", "\"" + key + "\" = [4.1, 0.0, 0.8]"},
           {"\"" + damping + "\" = " + stages, "\"" + damping + "[0].exponent\" = 1.5"},
           {"\"" + damping + "[0].exponent\" = 1.5", "\"" + damping + "\" = " + stages}}) {
    const std::string message =
        dicamp::test::input_error([&] { (void)plan_of_two(dir, phase, level); });
    EXPECT_NE(message.find("c.toml:"), std::string::npos) << message;
    EXPECT_NE(message.find(": contradicts phase[0].set."), std::string::npos) << message;
    EXPECT_NE(message.find("in one case; make their conditions exclusive"), std::string::npos)
        << message;
  }
}

namespace {

// Bad overrides, each in a campaign of good ones: `dicamp plan` must refuse it (exit 2) at the
// campaign file's line and key of that override. template_operation as for draw_campaign.
struct Bad {
  Item item;
  int template_operation = -1;
};

std::vector<Bad> bad_overrides() {
  const std::string a = "aircraft_file.", s = "ship_file.";
  return {
      // A value outside its rule (or of the wrong type), set or scaled into it.
      {set(a + "aircraft.mass_kg", {"-5.0"})},
      {set(s + "hull.gm_m", {"0"})},
      {set("operation.tire_servicing", {"2.0"})},
      {set("solver.rel_tol", {"0.5"})},
      {set(a + "station[1].tire.stiffness_stage[0].k1_n_m", {"-1"})},
      {set(a + "station[0].attach_m[2]", {"1000.0"})},
      {set(s + "deck.landing_spot_m[0]", {"600"})},
      {set("operation.cg_offset_m", {"[0.1, 0.0, 20]"})},
      {set("operation.cg_offset_m", {"[0.1, 0.0]"})},
      {set("operation.cg_offset_m[2]", {"-11"}), 1},
      {scale(s + "hull.gm_m", {"100"})},
      {scale(a + "aircraft.mass_kg", {"-1"})},
      {scale("motion.components", {"2.5"})},
      {scale("operation.yaw_deg", {"1000"}), 1},
      {set("wind.offset_deg", {"\"x\""})},
      {set("securing.probe_preload_n", {"-1"})},
      {set("operation.surface", {"\"icy\""})},
      {set(a + "station[2].oleo.polytropic_exponent", {"2"})},
      // An unknown key, in a table the file has or lacks.
      {set("operation.yaw_degs", {"1.0"})},
      {set(a + "station[0].oleo.presure", {"1.0"})},
      {set(s + "hull.gm", {"1.0"})},
      {set("securing.probe_preloadn", {"1.0"})},
      {set(a + "station[0].tire.stiffness_stage[0].k4_n_m4", {"1.0"})},
      {set("rotorr.x", {"1"})},
      {set(s + "deck.positions.garage", {"[0.0, 0.0]"})},
      {set(a + "station[1].oleo.compression_relief.crack_force_nn", {"1e5"})},
      // A scale of a key the template or file does not set.
      {scale("operation.mu_static", {"1.1"})},
      {scale(a + "aircraft.inertia.ixy_kg_m2", {"2"})},
      {scale(s + "hull.roll_period_s", {"1.1"})},
      {scale("solver.rel_tol", {"0.5"})},
      {scale(a + "station[0].oleo.extension_relief.crack_force_n", {"1.1"})},
      {scale("operation.cg_offset_m", {"2"}), 0},
      // An index out of range.
      {set(a + "station[3].oleo.seal_friction_n", {"1.0"})},
      {set(a + "station[0].attach_m[3]", {"1.0"})},
      {set(s + "deck.landing_spot_m[5]", {"1.0"})},
      {set(a + "station[0].tire.stiffness_stage[1].k1_n_m", {"1e5"})},
      {set(s + "deck.point[4].name", {"\"x\""})},
      {set("operation.cg_offset_m[3]", {"0.1"}), 1},
      // A key into what is not a table (or an element of what is not an array).
      {set(a + "aircraft.mass_kg.x", {"1"})},
      {set(s + "hull.gm_m.x", {"1"})},
      {set(a + "station[0].name.x", {"1"})},
      {set("wind.speed_kn.x", {"1"})},
      {set(a + "station[0].attach_m[0].x", {"1"})},
      {set(s + "ship.name[0]", {"\"x\""})},
      {set("operation.yaw_deg[0]", {"1"}), 1},
      {scale(a + "station[0].attach_m[2]", {"1.1"})},
      {scale(a + "aircraft.name", {"2"})},
  };
}

// Each of `bads` in a campaign drawn with it: `dicamp plan` exits 2 with
// "c.toml:<line>: <display>" and the rule, key or range after it.
void expect_named_at_their_lines(const std::vector<Bad>& bads, std::uint64_t seed,
                                 const std::string& name) {
  Draws d(seed);
  int n = 0;
  for (const Bad& bad : bads) {
    const Campaign c =
        draw_campaign(d, name + std::to_string(n), &bad.item, bad.template_operation);
    const std::string dir = scratch_dir(name + "_" + std::to_string(n++));
    write_text(dir + "/c.toml", c.text);
    const Written& w = bad_of(c);
    const std::string where = "error: c.toml:" + std::to_string(w.line) + ": " + w.display;
    const CliResult r = run_dicamp("plan c.toml --no-calibrate", dir);
    EXPECT_EQ(r.exit_code, 2) << dir << "/c.toml: " << w.display << "\n" << r.err;
    const auto at = r.err.find(where);
    const char next = at == std::string::npos ? '?' : r.err[at + where.size()];
    EXPECT_TRUE(at != std::string::npos && (next == ':' || next == ' ' || next == '['))
        << dir << "/c.toml: expected '" << where << "...', got: " << r.err;
  }
}

}  // namespace

TEST(OverlayDifferential, ABadOverrideIsNamedAtItsLineOfTheCampaign) {
  expect_named_at_their_lines(bad_overrides(), 0xbad0012, "overlay_bad");
}

// Bad values inside what an override alone makes: a whole array of tables it sets, a table it
// creates. Each is named at the override's line and key, the path below it after the key
// ("...set.\"aircraft_file.point\"[0].position_m[2] = 500"); a required key missing from a
// table only the override creates, at the override that creates it, with the campaign's
// misspelt key as the hint. Before (session 12, found by this test): the aircraft or ship
// file's name with the campaign's line, or the template's [template] line, or the file's line
// of the table above.
TEST(OverlayDifferential, ABadValueInsideAnOverridesTablesIsNamedAtItsLine) {
  const std::string lashing =
      "[{ name = \"l\", aircraft_point = \"lash_fwd_left\", deck_point = "
      "\"eye_fwd_left\", stiffness_n_m = ";
  expect_named_at_their_lines(
      {
          {set("aircraft_file.point", {"[{ name = \"p\", position_m = [0, 0, 500] }]"})},
          {set("ship_file.deck.point", {"[{ name = \"p\", position_m = [0, 0, 5000] }]"})},
          {set("securing.lashing", {lashing + "-1e6 }]"})},
          {set("securing.lashing", {lashing + "1e6, extra = 1 }]"})},
          {set("aircraft_file.station[1].oleo.compression_damping",
               {"[{ v_start_m_s = 0.0, coefficient = -1.0 }]"})},
          {set("aircraft_file.station[1].oleo.extension_relief.crack_force_nn", {"1e5"})},
      },
      0xbad0013, "overlay_bad_inside");
}
