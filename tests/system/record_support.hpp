// A planned case's record (its /case/toml text and resolved aircraft and ship files) read back
// as a case file of its own, for the tests that hold it to the parameters the run reads
// (test_case_overlay.cpp, test_overlay_differential.cpp).
#pragma once

#include <string>

#include "campaign/config/case_config.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "tests/system/cli_runner.hpp"

namespace dicamp::test {

// The dump less the keys that name files rather than values.
inline std::string canonical(campaign::ParameterLog log) {
  for (const char* k : {"case.aircraft", "case.ship"}) log.erase(k);
  return log.canonical_text();
}

// The parameters of `c`'s record read as a case file, its resolved files written to `dir`
// under the names its placeholders are replaced with.
inline campaign::ParameterLog record_parameters(const campaign::CampaignPlan& p,
                                                const campaign::PlannedCase& c,
                                                const std::string& dir) {
  std::string text = c.case_text;
  const auto name_file = [&](int index, const std::string& placeholder, const std::string& name) {
    if (index < 0) return;
    write_text(dir + "/" + name, p.resolved_files[static_cast<std::size_t>(index)]);
    if (const auto at = text.find(placeholder); at != std::string::npos)
      text.replace(at, placeholder.size(), name);
  };
  name_file(c.aircraft_text, "@dicamp:resolved-aircraft@", "air_" + c.id + ".toml");
  name_file(c.ship_text, "@dicamp:resolved-ship@", "ship_" + c.id + ".toml");
  campaign::ParameterLog log;
  const campaign::TomlDocument doc = campaign::TomlDocument::parse_string(
      text, dir + "/record.toml", campaign::LogTarget{&log, {}});
  const campaign::TomlTableReader root = doc.root();
  (void)campaign::read_case(root);
  root.finish();
  return log;
}

}  // namespace dicamp::test
