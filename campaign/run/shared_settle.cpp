#include "campaign/run/shared_settle.hpp"

#include <string_view>

namespace dicamp::campaign {

std::shared_ptr<core::SettleCache> process_settle_cache() {
  static const auto cache = std::make_shared<core::SettleCache>();
  return cache;
}

std::string settle_configuration_key(const ParameterLog& log) {
  ParameterLog kept = log;
  for (const char* key :
       {"case.name", "case.seed", "case.aircraft", "case.ship", "case.duration_s"})
    kept.erase(key);
  // [motion] reaches the settle only as the ship's sample at t = 0 (the statics, the still deck
  // and the anchors all take the deck there) and, with [wind], as the air velocity over the
  // deck (the sea state's wind, the waves' heading, the ship's speed): the simulation keys both
  // by their bits. [output] does not reach the solver.
  for (const auto& [key, value] : log.entries()) {
    const std::string_view k = key;
    if (k.starts_with("motion.") || k.starts_with("wind.") || k.starts_with("output."))
      kept.erase(key);
  }
  return kept.canonical_text();
}

void share_settle(const CaseSpec& spec, core::Simulation& sim,
                  std::shared_ptr<core::SettleCache> cache) {
  if (!cache || spec.parameters.entries().empty()) return;
  sim.use_settle_cache(std::move(cache), settle_configuration_key(spec.parameters));
}

}  // namespace dicamp::campaign
