#include "postproc/miner_consistent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "postproc/validation.hpp"

namespace dicamp::postproc {

std::optional<std::string> validate(const ConsistentMinerParams& p, std::string_view prefix) {
  if (!(p.depression_exponent >= 0.0) || !std::isfinite(p.depression_exponent))
    return field_error(field_name(prefix, "depression_exponent"), p.depression_exponent,
                       "must be finite and >= 0 (0: the last slope minus 1)");
  return std::nullopt;
}

double depression_exponent(const ConsistentMinerParams& p, const SnCurve& curve) {
  if (p.depression_exponent > 0.0) return p.depression_exponent;
  // A last slope of 1 or less would give q <= 0: fall back to q = 1 (a linear decline in D).
  return std::max(1.0, curve.slopes.back() - 1.0);
}

namespace {

FatigueModel without_limit(FatigueModel m) {
  m.sn.endurance_stress_pa = 0.0;
  return m;
}

double working_limit(const FatigueModel& m) {
  return m.sn.endurance_stress_pa * strength_factor(m.modifiers);
}

// Adds one cycle's counts to r; returns its elementary damage (0 when it does none) and its
// equivalent amplitude.
DamageLevel classify(const StressCycle& c, double weight, const FatigueModel& model,
                     const FatigueModel& elementary, double limit, DamageResult& r) {
  const double n_cycles = c.count * weight;
  r.cycles += n_cycles;
  const EquivalentAmplitude e = equivalent_amplitude(model.mean_stress, c.amplitude_pa, c.mean_pa);
  if (e.static_failure) {
    r.static_failure_cycles += n_cycles;
    return {0.0, 0.0};
  }
  const double n = working_cycles(elementary.sn, elementary.modifiers, e.amplitude_pa);
  if (e.amplitude_pa < limit || !std::isfinite(n)) r.cycles_below_endurance += n_cycles;
  return {e.amplitude_pa, std::isfinite(n) ? n_cycles / n : 0.0};
}

}  // namespace

double consistent_miner(std::vector<DamageLevel> levels, double limit_pa, double q) {
  std::sort(levels.begin(), levels.end(), [](const DamageLevel& x, const DamageLevel& y) {
    return x.amplitude_pa > y.amplitude_pa;
  });
  double rate = 0.0;  // elementary damage per repetition of the cycles at or above the limit
  double current = limit_pa;  // the current (lowered) endurance limit
  double repetitions = 0.0;   // to failure
  std::size_t i = 0;
  for (; i < levels.size() && levels[i].amplitude_pa >= limit_pa; ++i)
    rate += levels[i].elementary_damage;
  while (true) {
    const double next = i < levels.size() ? levels[i].amplitude_pa : 0.0;
    const double fall = std::pow(current / limit_pa, q) - std::pow(next / limit_pa, q);
    if (fall > 0.0) {
      // No damaging cycle while the limit has to fall: it never falls, no damage.
      if (rate == 0.0) return 0.0;
      repetitions += fall / rate;
    }
    if (i == levels.size()) break;
    for (; i < levels.size() && levels[i].amplitude_pa == next; ++i)
      rate += levels[i].elementary_damage;
    current = next;
  }
  return 1.0 / repetitions;
}

DamageResult consistent_miner_damage(std::span<const StressCycle> cycles, const FatigueModel& model,
                                     const ConsistentMinerParams& p) {
  const double limit = working_limit(model);
  const FatigueModel elementary = without_limit(model);
  std::vector<DamageLevel> levels;
  DamageResult r;
  for (const StressCycle& c : cycles) {
    if (c.count == 0.0) continue;
    const DamageLevel l = classify(c, 1.0, model, elementary, limit, r);
    if (l.elementary_damage > 0.0) levels.push_back(l);
  }
  if (limit == 0.0) {  // no endurance limit: nothing to fall, original Miner
    for (const DamageLevel& l : levels) r.damage += l.elementary_damage;
    return r;
  }
  r.damage = consistent_miner(std::move(levels), limit, depression_exponent(p, model.sn));
  return r;
}

ConsistentMinerSpectrum::ConsistentMinerSpectrum(const FatigueModel& model,
                                                 const ConsistentMinerParams& p,
                                                 int bins_per_decade)
    : model_(model),
      elementary_(without_limit(model)),
      limit_(working_limit(model)),
      q_(depression_exponent(p, model.sn)),
      bins_per_decade_(bins_per_decade) {}

void ConsistentMinerSpectrum::add(const StressCycle& c, double weight) {
  if (c.count == 0.0 || weight == 0.0) return;
  const DamageLevel l = classify(c, weight, model_, elementary_, limit_, sums_);
  if (!(l.elementary_damage > 0.0)) return;
  if (limit_ == 0.0) {
    unbinned_damage_ += l.elementary_damage;
    return;
  }
  const long bin =
      static_cast<long>(std::floor(std::log10(l.amplitude_pa / limit_) * bins_per_decade_));
  bins_[bin] += l.elementary_damage;
}

DamageResult ConsistentMinerSpectrum::result() const {
  DamageResult r = sums_;
  if (limit_ == 0.0) {
    r.damage = unbinned_damage_;
    return r;
  }
  std::vector<DamageLevel> levels;
  for (const auto& [bin, d] : bins_)
    levels.push_back({limit_ * std::pow(10.0, static_cast<double>(bin + 1) / bins_per_decade_), d});
  r.damage = consistent_miner(std::move(levels), limit_, q_);
  return r;
}

}  // namespace dicamp::postproc
