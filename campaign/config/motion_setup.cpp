#include "campaign/config/motion_setup.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <map>
#include <mutex>

#include "campaign/io/motion_io.hpp"

namespace dicamp::campaign {

core::EnergyBand known_energy_band(const core::SpectrumParams& s) {
  // By the bits, not the values: -0.0 and 0.0 (or two NaNs) are not taken for one spectrum.
  using Key = std::array<std::uint64_t, 6>;
  static std::mutex mutex;
  static std::map<Key, core::EnergyBand> known;
  const Key key{static_cast<std::uint64_t>(s.kind),      std::bit_cast<std::uint64_t>(s.hs_m),
                std::bit_cast<std::uint64_t>(s.tp_s),    std::bit_cast<std::uint64_t>(s.gamma),
                std::bit_cast<std::uint64_t>(s.sigma_a), std::bit_cast<std::uint64_t>(s.sigma_b)};
  static_assert(sizeof(core::SpectrumParams) == 6 * 8, "a new spectrum parameter: add it to Key");
  {
    const std::lock_guard lock(mutex);
    if (const auto it = known.find(key); it != known.end()) return it->second;
  }
  const core::EnergyBand band = core::energy_band(s);
  const std::lock_guard lock(mutex);
  if (known.size() > 4096) known.clear();  // bounded: a campaign sweeping Hs finely
  known.emplace(key, band);
  return band;
}

core::BuiltMotion build_motion(const core::MotionSpec& spec, const core::ShipModel& ship) {
  if (spec.kind == core::MotionKind::seaway) {
    const core::EnergyBand band = known_energy_band(spec.seaway.spectrum);
    return core::build_ship_motion(spec, ship, {}, &band);
  }
  if (spec.kind != core::MotionKind::measured) return core::build_ship_motion(spec, ship);
  return core::build_ship_motion(spec, ship, read_motion_csv(spec.measured_file));
}

}  // namespace dicamp::campaign
