// The command-line flags that override a case file's values (`dicamp simulate`, `dicamp
// quasistatic`) as described parameters (core/param.hpp): campaign/cli/param_flags.hpp turns
// them into flags, campaign/config/param_reference.cpp lists them (described_flags()) for the
// reference and the generated bad-flag tests. The rules are the case file's own (core::ranges),
// so a flag cannot allow what the file refuses, nor the other way round.
// (Here and not in campaign/cli: the reference in dicamp_campaign reads the descriptions, and
// dicamp_campaign does not depend on dicamp_cli.)
#pragma once

#include <string>

#include "core/param.hpp"
#include "core/physical_ranges.hpp"

namespace dicamp::campaign {

// --duration-s: the case file's [case] duration_s, with its rule.
template <class V>
void describe_duration_override(V& v, double& duration_s) {
  v.number({"duration_s", "simulated time, over the case file's [case] duration_s",
            core::ranges::duration_s(), false, core::KeyUnit::si, "the case file's duration_s"},
           duration_s);
}

// The flags of `dicamp simulate` over a case file's [case] duration and [output] keys. The
// defaults are the case file's (default_doc): the command starts from the file's values.
struct SimulateOverrides {
  double duration_s = 0.0;
  std::string channels;
  double peak_window_s = 0.0;
  std::string peak_channel;
};

template <class V>
void describe_simulate_overrides(V& v, SimulateOverrides& o) {
  describe_duration_override(v, o.duration_s);
  v.text({"channels",
          "channels to write and print, comma-separated globs ('gear.*.oleo.force,tire.*.fz')",
          {},
          false,
          core::KeyUnit::si,
          "the case file's [output] channels"},
         o.channels);
  v.number({"peak_window_s",
            "keep only this many seconds around the peak of each --peak-channel (0: the whole "
            "record)",
            core::ranges::peak_window_s(), false, core::KeyUnit::si,
            "the case file's [output] peak_window_s"},
           o.peak_window_s);
  v.text({"peak_channel",
          "channels whose peaks the windows frame (globs)",
          {},
          false,
          core::KeyUnit::si,
          "the case file's [output] peak_channels"},
         o.peak_channel);
}

}  // namespace dicamp::campaign
