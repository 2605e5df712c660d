#include "postproc/fatigue.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "postproc/validation.hpp"

namespace dicamp::postproc {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool positive(double v) { return v > 0.0 && std::isfinite(v); }

std::string count_text(std::size_t n) { return std::to_string(n); }

// Stresses strictly decreasing and cycles strictly increasing, all positive and finite.
std::optional<std::string> check_points(std::string_view prefix, const std::vector<double>& stress,
                                        const std::vector<double>& cycles) {
  if (cycles.size() != stress.size())
    return field_name(prefix, "cycles") + ": " + count_text(cycles.size()) + " values for " +
           count_text(stress.size()) + " stresses: sizes must match";
  for (std::size_t i = 0; i < stress.size(); ++i) {
    if (!positive(stress[i]))
      return field_error(indexed_name(prefix, "stress_pa", i), stress[i], "must be > 0 and finite");
    if (!positive(cycles[i]))
      return field_error(indexed_name(prefix, "cycles", i), cycles[i], "must be > 0 and finite");
    if (i > 0 && !(stress[i] < stress[i - 1]))
      return field_error(indexed_name(prefix, "stress_pa", i), stress[i],
                         "stresses must decrease with cycles");
    if (i > 0 && !(cycles[i] > cycles[i - 1]))
      return field_error(indexed_name(prefix, "cycles", i), cycles[i], "cycles must increase");
  }
  return std::nullopt;
}

std::optional<std::string> check_slopes(std::string_view prefix,
                                        const std::vector<double>& slopes) {
  for (std::size_t i = 0; i < slopes.size(); ++i)
    if (!positive(slopes[i]))
      return field_error(indexed_name(prefix, "slopes", i), slopes[i], "slopes must be > 0");
  return std::nullopt;
}

// first_cycles: the cycles of the curve's first point, which a cut-off must lie beyond.
std::optional<std::string> check_tail(std::string_view prefix, const SnTailParams& tail,
                                      double first_cycles) {
  const std::string name = field_name(prefix, "tail");
  if (tail.kind == SnTail::endurance_limit && !positive(tail.endurance_stress_pa))
    return field_error(field_name(name, "endurance_stress_pa"), tail.endurance_stress_pa,
                       "must be > 0 for an endurance limit");
  if (tail.kind == SnTail::cutoff &&
      !(tail.cutoff_cycles > first_cycles && std::isfinite(tail.cutoff_cycles)))
    return field_error(
        field_name(name, "cutoff_cycles"), tail.cutoff_cycles,
        "must be finite and > the first point's cycles = " + number_text(first_cycles));
  return std::nullopt;
}

void apply_tail(SnCurve& c, const SnTailParams& tail) {
  if (tail.kind == SnTail::endurance_limit) c.endurance_stress_pa = tail.endurance_stress_pa;
  if (tail.kind == SnTail::cutoff) c.endurance_stress_pa = stress_at_cycles(c, tail.cutoff_cycles);
}

// sigma = k F + c applied to one load cycle given by its range and mean.
StressCycle to_stress(double range, double mean, double count, double pa_per_unit,
                      double offset_pa) {
  return StressCycle{0.5 * std::abs(pa_per_unit) * range, pa_per_unit * mean + offset_pa, count};
}

double damage_equivalent_sum(double sum, const DamageEquivalentParams& p) {
  return std::pow(sum / p.reference_cycles, 1.0 / p.slope);
}

}  // namespace

// ---- stress transfer -------------------------------------------------------------------------

std::optional<std::string> validate(const HotspotTransfer& t, std::string_view prefix) {
  if (!std::isfinite(t.radial_pa_per_n))
    return field_error(field_name(prefix, "radial_pa_per_n"), t.radial_pa_per_n, "must be finite");
  if (!std::isfinite(t.vertical_pa_per_n))
    return field_error(field_name(prefix, "vertical_pa_per_n"), t.vertical_pa_per_n,
                       "must be finite");
  if (!std::isfinite(t.offset_pa))
    return field_error(field_name(prefix, "offset_pa"), t.offset_pa, "must be finite");
  return std::nullopt;
}

void hotspot_stress(const HotspotTransfer& t, std::span<const double> radial_n,
                    std::span<const double> vertical_n, std::span<double> out_pa) {
  if (radial_n.size() != vertical_n.size() || radial_n.size() != out_pa.size())
    throw std::invalid_argument(
        "hotspot_stress: radial, vertical and out must have the same length");
  for (std::size_t i = 0; i < radial_n.size(); ++i)
    out_pa[i] = t.radial_pa_per_n * radial_n[i] + t.vertical_pa_per_n * vertical_n[i] + t.offset_pa;
}

std::vector<double> hotspot_stress(const HotspotTransfer& t, std::span<const double> radial_n,
                                   std::span<const double> vertical_n) {
  std::vector<double> out(radial_n.size());
  hotspot_stress(t, radial_n, vertical_n, out);
  return out;
}

StressCycle stress_cycle(const Cycle& load, double pa_per_unit, double offset_pa) {
  return to_stress(load.range, load.mean, load.count, pa_per_unit, offset_pa);
}

std::vector<StressCycle> stress_cycles(std::span<const Cycle> load, double pa_per_unit,
                                       double offset_pa) {
  std::vector<StressCycle> out;
  out.reserve(load.size());
  for (const Cycle& c : load) out.push_back(stress_cycle(c, pa_per_unit, offset_pa));
  return out;
}

std::vector<StressCycle> stress_cycles(const CycleMatrix& load, double pa_per_unit,
                                       double offset_pa) {
  std::vector<StressCycle> out;
  for (int r = 0; r < load.rows.n; ++r) {
    for (int c = 0; c < load.cols.n; ++c) {
      const double count = load.at(r, c);
      if (count == 0.0) continue;
      const double a = bin_centre(load.rows, r), b = bin_centre(load.cols, c);
      const bool range_mean = load.kind == MatrixKind::range_mean;
      out.push_back(to_stress(range_mean ? a : std::abs(b - a), range_mean ? b : 0.5 * (a + b),
                              count, pa_per_unit, offset_pa));
    }
  }
  return out;
}

// ---- mean-stress correction ------------------------------------------------------------------

std::optional<std::string> validate(const MeanStressCorrection& c, std::string_view prefix) {
  if (c.rule == MeanStressRule::soderberg && !positive(c.yield_pa))
    return field_error(field_name(prefix, "yield_pa"), c.yield_pa,
                       "must be > 0 for the Soderberg rule");
  if ((c.rule == MeanStressRule::goodman || c.rule == MeanStressRule::gerber) &&
      !positive(c.ultimate_pa))
    return field_error(field_name(prefix, "ultimate_pa"), c.ultimate_pa,
                       c.rule == MeanStressRule::goodman ? "must be > 0 for the Goodman rule"
                                                         : "must be > 0 for the Gerber rule");
  if (c.rule == MeanStressRule::morrow && !positive(c.true_fracture_pa))
    return field_error(field_name(prefix, "true_fracture_pa"), c.true_fracture_pa,
                       "must be > 0 for the Morrow rule");
  if (c.rule == MeanStressRule::walker && !(c.walker_exponent > 0.0 && c.walker_exponent <= 1.0))
    return field_error(field_name(prefix, "walker_exponent"), c.walker_exponent,
                       "must be in (0, 1] for the Walker rule");
  return std::nullopt;
}

EquivalentAmplitude equivalent_amplitude(const MeanStressCorrection& c, double amplitude_pa,
                                         double mean_pa) {
  if (c.rule == MeanStressRule::none || (mean_pa < 0.0 && c.compressive == CompressiveMean::ignore))
    return {amplitude_pa, false};
  if (c.rule == MeanStressRule::swt || c.rule == MeanStressRule::walker) {
    const double max_pa = mean_pa + amplitude_pa;
    if (!(max_pa > 0.0)) return {0.0, false};
    if (c.rule == MeanStressRule::swt) return {std::sqrt(max_pa * amplitude_pa), false};
    return {std::pow(max_pa, 1.0 - c.walker_exponent) * std::pow(amplitude_pa, c.walker_exponent),
            false};
  }
  double denominator = 1.0;
  if (c.rule == MeanStressRule::morrow) denominator = 1.0 - mean_pa / c.true_fracture_pa;
  if (c.rule == MeanStressRule::soderberg) denominator = 1.0 - mean_pa / c.yield_pa;
  if (c.rule == MeanStressRule::goodman) denominator = 1.0 - mean_pa / c.ultimate_pa;
  if (c.rule == MeanStressRule::gerber) {
    const double ratio = mean_pa / c.ultimate_pa;
    denominator = 1.0 - ratio * ratio;
  }
  if (!(denominator > 0.0)) return {kInfinity, true};
  return {amplitude_pa / denominator, false};
}

// ---- S-N curves ------------------------------------------------------------------------------

std::optional<std::string> validate(const BasquinParams& p, std::string_view prefix) {
  if (!positive(p.stress_pa))
    return field_error(field_name(prefix, "stress_pa"), p.stress_pa, "must be > 0 and finite");
  if (!positive(p.cycles))
    return field_error(field_name(prefix, "cycles"), p.cycles, "must be > 0 and finite");
  if (p.slopes.empty()) return field_name(prefix, "slopes") + ": at least one slope is needed";
  if (auto e = check_slopes(prefix, p.slopes)) return e;
  if (p.knee_cycles.size() + 1 != p.slopes.size())
    return field_name(prefix, "knee_cycles") + ": " + count_text(p.knee_cycles.size()) +
           " values for " + count_text(p.slopes.size()) +
           " slopes: there must be one knee fewer than slopes";
  double previous = p.cycles;
  for (std::size_t i = 0; i < p.knee_cycles.size(); ++i) {
    if (!(p.knee_cycles[i] > previous) || !std::isfinite(p.knee_cycles[i]))
      return field_error(indexed_name(prefix, "knee_cycles", i), p.knee_cycles[i],
                         "knees must increase and lie beyond " + field_name(prefix, "cycles") +
                             " = " + number_text(p.cycles));
    previous = p.knee_cycles[i];
  }
  return check_tail(prefix, p.tail, p.cycles);
}

std::optional<std::string> validate(const SnTableParams& p, std::string_view prefix) {
  if (p.stress_pa.size() < 2)
    return field_name(prefix, "stress_pa") + ": " + count_text(p.stress_pa.size()) +
           " points: a table needs at least 2";
  if (auto e = check_points(prefix, p.stress_pa, p.cycles)) return e;
  return check_tail(prefix, p.tail, p.cycles.front());
}

std::optional<std::string> validate(const SnCurve& c, std::string_view prefix) {
  if (c.stress_pa.empty()) return field_name(prefix, "stress_pa") + ": the curve has no points";
  if (auto e = check_points(prefix, c.stress_pa, c.cycles)) return e;
  if (c.slopes.size() != c.stress_pa.size())
    return field_name(prefix, "slopes") + ": " + count_text(c.slopes.size()) + " values for " +
           count_text(c.stress_pa.size()) + " points: sizes must match";
  if (auto e = check_slopes(prefix, c.slopes)) return e;
  for (std::size_t k = 0; k + 1 < c.stress_pa.size(); ++k) {
    const double expected =
        c.cycles[k] * std::pow(c.stress_pa[k + 1] / c.stress_pa[k], -c.slopes[k]);
    if (!(std::abs(c.cycles[k + 1] - expected) <= 1e-9 * expected))
      return field_error(indexed_name(prefix, "cycles", k + 1), c.cycles[k + 1],
                         "not on the segment above it (" + number_text(expected) + " expected)");
  }
  if (!(c.endurance_stress_pa >= 0.0) || !std::isfinite(c.endurance_stress_pa))
    return field_error(field_name(prefix, "endurance_stress_pa"), c.endurance_stress_pa,
                       "must be finite and >= 0");
  return std::nullopt;
}

SnCurve make_sn_curve(const BasquinParams& p) {
  SnCurve c;
  c.stress_pa.push_back(p.stress_pa);
  c.cycles.push_back(p.cycles);
  c.slopes.push_back(p.slopes[0]);
  for (std::size_t k = 0; k < p.knee_cycles.size(); ++k) {
    // The knee's stress on the segment above it, so that the curve is continuous.
    const double n = p.knee_cycles[k];
    c.stress_pa.push_back(c.stress_pa.back() *
                          std::pow(n / c.cycles.back(), -1.0 / c.slopes.back()));
    c.cycles.push_back(n);
    c.slopes.push_back(p.slopes[k + 1]);
  }
  apply_tail(c, p.tail);
  return c;
}

SnCurve make_sn_curve(const SnTableParams& p) {
  SnCurve c;
  c.stress_pa = p.stress_pa;
  c.cycles = p.cycles;
  for (std::size_t k = 0; k + 1 < p.stress_pa.size(); ++k)
    c.slopes.push_back(std::log(p.cycles[k + 1] / p.cycles[k]) /
                       std::log(p.stress_pa[k] / p.stress_pa[k + 1]));
  c.slopes.push_back(c.slopes.back());  // below the last point the last segment continues
  apply_tail(c, p.tail);
  return c;
}

double cycles_to_failure(const SnCurve& c, double amplitude_pa) {
  if (amplitude_pa < c.endurance_stress_pa) return kInfinity;
  std::size_t k = 0;
  while (k + 1 < c.stress_pa.size() && amplitude_pa <= c.stress_pa[k + 1]) ++k;
  return c.cycles[k] * std::pow(amplitude_pa / c.stress_pa[k], -c.slopes[k]);
}

double stress_at_cycles(const SnCurve& c, double cycles) {
  std::size_t k = 0;
  while (k + 1 < c.cycles.size() && cycles >= c.cycles[k + 1]) ++k;
  return c.stress_pa[k] * std::pow(cycles / c.cycles[k], -1.0 / c.slopes[k]);
}

// ---- working curve ---------------------------------------------------------------------------

std::optional<std::string> validate(const SnModifiers& m, std::string_view prefix) {
  const std::pair<const char*, double> factors[] = {{"surface", m.surface},
                                                    {"size", m.size},
                                                    {"impact", m.impact},
                                                    {"reliability", m.reliability},
                                                    {"temperature", m.temperature},
                                                    {"corrosion", m.corrosion},
                                                    {"flaw", m.flaw}};
  for (const auto& [name, value] : factors)
    if (!positive(value)) return field_error(field_name(prefix, name), value, "must be > 0");
  if (!(m.life_reduction >= 1.0) || !std::isfinite(m.life_reduction))
    return field_error(field_name(prefix, "life_reduction"), m.life_reduction,
                       "must be >= 1 (it divides the life)");
  if (!positive(m.life_reduction_below_cycles))
    return field_error(field_name(prefix, "life_reduction_below_cycles"),
                       m.life_reduction_below_cycles, "must be > 0");
  return std::nullopt;
}

double strength_factor(const SnModifiers& m) {
  return m.surface * m.size * m.impact * m.reliability * m.temperature * m.corrosion * m.flaw;
}

double reduced_life(const SnModifiers& m, double cycles) {
  const double f = m.life_reduction, below = m.life_reduction_below_cycles;
  if (m.join == LifeReductionJoin::step) return cycles < below ? cycles / f : cycles;
  if (cycles <= below) return cycles / f;
  if (cycles < f * below) return cycles * (cycles / (f * below));
  return cycles;
}

double working_cycles(const SnCurve& c, const SnModifiers& m, double amplitude_pa) {
  return reduced_life(m, cycles_to_failure(c, amplitude_pa / strength_factor(m)));
}

// ---- Palmgren-Miner --------------------------------------------------------------------------

std::optional<std::string> validate(const FatigueModel& m) {
  if (auto e = validate(m.mean_stress)) return e;
  if (auto e = validate(m.sn)) return e;
  return validate(m.modifiers);
}

DamageResult miner_damage(std::span<const StressCycle> cycles, const FatigueModel& model) {
  DamageResult r;
  for (const StressCycle& c : cycles) {
    if (c.count == 0.0) continue;
    r.cycles += c.count;
    const EquivalentAmplitude e =
        equivalent_amplitude(model.mean_stress, c.amplitude_pa, c.mean_pa);
    if (e.static_failure) {
      r.static_failure_cycles += c.count;
      continue;
    }
    const double n = working_cycles(model.sn, model.modifiers, e.amplitude_pa);
    if (std::isinf(n)) {
      r.cycles_below_endurance += c.count;
    } else {
      r.damage += c.count / n;
    }
  }
  return r;
}

double fatigue_life(double design_life, const DamageResult& damage) {
  if (damage.static_failure()) return 0.0;
  if (damage.damage == 0.0) return kInfinity;
  return design_life / damage.damage;
}

std::optional<std::string> validate(const DamageEquivalentParams& p, std::string_view prefix) {
  if (!positive(p.slope)) return field_error(field_name(prefix, "slope"), p.slope, "must be > 0");
  if (!positive(p.reference_cycles))
    return field_error(field_name(prefix, "reference_cycles"), p.reference_cycles, "must be > 0");
  return std::nullopt;
}

double damage_equivalent(std::span<const Cycle> cycles, const DamageEquivalentParams& p) {
  double sum = 0.0;
  for (const Cycle& c : cycles) sum += c.count * std::pow(c.range, p.slope);
  return damage_equivalent_sum(sum, p);
}

double damage_equivalent(const CycleMatrix& matrix, const DamageEquivalentParams& p) {
  // Unit transfer: amplitude = range / 2 at the bin centres, so twice it is the range.
  double sum = 0.0;
  for (const StressCycle& c : stress_cycles(matrix, 1.0, 0.0))
    sum += c.count * std::pow(2.0 * c.amplitude_pa, p.slope);
  return damage_equivalent_sum(sum, p);
}

double damage_equivalent(std::span<const StressCycle> cycles, const DamageEquivalentParams& p) {
  double sum = 0.0;
  for (const StressCycle& c : cycles) sum += c.count * std::pow(c.amplitude_pa, p.slope);
  return damage_equivalent_sum(sum, p);
}

}  // namespace dicamp::postproc
