// Every described parameter (core/param.hpp) of the aircraft, ship, case, post, campaign and
// sea-state files as rows: the generated configuration reference (docs/config-reference.md, `dicamp
// config-reference`) and the tests that walk every parameter and generate bad values for each
// rule (tests/unit/test_param_descriptions.cpp, tests/system/test_described_bounds.cpp) read
// them. A table described in core joins by one line in param_reference.cpp's table list.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/param.hpp"

namespace dicamp::campaign {

// number_list: an array of numbers of any length; texts: a list of strings ("[\"a\", \"b\"]");
// a file is a text; number_table: a table of numbers by data keys ("{ \"probe.radial\" = 2 }");
// nested: a value its file's reader interprets (ParamRow::shape says what it holds).
enum class ParamKind {
  number,
  integer,
  choice,
  flag,
  numbers,
  number_list,
  name,
  text,
  texts,
  number_table,
  nested
};

struct ParamRow {
  std::string file;   // "aircraft", "case", "ship", "post", "campaign", "sea-state table"
  std::string table;  // as written in the file: "[station.oleo]", "[motion]"
  std::string where;  // "" or the condition under which the table applies (kind = "seaway")
  std::string key;
  ParamKind kind = ParamKind::number;
  std::string unit;  // of the key as written: "m", "N/m", "deg", "" when dimensionless
  bool required = false;
  std::string default_text;           // "" when required
  bool default_from_context = false;  // default_text says where it comes from (Param::default_doc)
  int count = 1;                      // numbers: how many ("[x, y, z]": 3)
  core::Rule rule;                    // on the value as written
  std::string choices;                // "gas, linear" for a choice
  std::string shape;                  // nested: "a table of dotted keys = values"
  std::string condition;              // "" or the key's own condition ("spring = \"gas\"")
  std::string doc;
  // Where a generated test puts a value: the dotted key of a campaign override
  // ("aircraft_file.station[0].oleo.stroke_max_m", "motion.heading_deg"), and the
  // `dicamp <command>` taking it as --<flag> ("" when none does).
  std::string override_key;
  std::string cli_command;
};

std::vector<ParamRow> described_parameters();

// The flag-only parameters of the commands that run a case file (`dicamp simulate`,
// `dicamp quasistatic`: campaign/config/case_overrides.hpp, core/quasistatic.hpp): file
// "command line", table "dicamp <command>", cli_command the command.
std::vector<ParamRow> described_flags();

// The unit a key's suffix names ("_n_s_m" -> "N s/m"), "" when it names none.
std::string unit_of_key(const std::string& key);

// docs/config-reference.md, generated: one table per described file table.
std::string config_reference_markdown();

// "--heading-deg" for "heading_deg": a described parameter's CLI flag; option_of_key gives it
// without the dashes (as Boost.Program_options names options).
std::string flag_of_key(const std::string& key);
std::string option_of_key(std::string_view key);

}  // namespace dicamp::campaign
