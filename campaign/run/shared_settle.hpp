// The settle shared between the cases of one configuration (core/settle_cache.hpp) in a
// campaign run: one cache per process, keyed by each case's parameters.
#pragma once

#include <memory>
#include <string>

#include "campaign/config/case_config.hpp"
#include "core/settle_cache.hpp"
#include "core/simulation.hpp"

namespace dicamp::campaign {

// The cache of this process's campaign runs (every case it computes, on any thread).
std::shared_ptr<core::SettleCache> process_settle_cache();

// A case's configuration as the settle sees it: its parameter log (every value that reaches the
// solver, the aircraft and ship files' values included) less the entries that cannot reach the
// settle: the case's name, wave seed, file names (their values are in the log), duration and
// [output], and [motion] and [wind], whose only ways into the settle (the ship's sample at t = 0
// and the air velocity over the deck) the simulation adds to the key itself by their bits
// (Simulation::use_settle_cache).
std::string settle_configuration_key(const ParameterLog& log);

// Settles `sim` through `cache` when the case has a parameter log (a campaign case always has);
// without one nothing could tell its configuration from another's, so it settles on its own.
void share_settle(const CaseSpec& spec, core::Simulation& sim,
                  std::shared_ptr<core::SettleCache> cache = process_settle_cache());

}  // namespace dicamp::campaign
