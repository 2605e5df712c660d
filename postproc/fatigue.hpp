// Fatigue of a hotspot from counted load cycles: stress transfer (the reference paper 002's
// eq. 6), mean-stress correction to an equivalent fully reversed amplitude (eq. 7 and its
// Goodman/Gerber relatives), S-N curves (multi-slope Basquin or tables, endurance limit or
// cut-off, strength modifying factors, life reduction below 1e4 cycles) and Palmgren-Miner
// damage (eqs. 8-9). Stresses are in Pa; every S-N stress is a fully reversed amplitude.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "postproc/cycle_matrix.hpp"
#include "postproc/rainflow.hpp"

namespace dicamp::postproc {

// ---- stress transfer -------------------------------------------------------------------------

// sigma = a F_radial + b F_vertical + c at one hotspot (the paper's eq. 6 plus an offset, e.g. a
// preload). a and b come from unit-load FE cases; several hotspots share the same loads.
struct HotspotTransfer {
  double radial_pa_per_n = 0.0;    // a
  double vertical_pa_per_n = 0.0;  // b
  double offset_pa = 0.0;          // c
};

std::optional<std::string> validate(const HotspotTransfer& t, std::string_view prefix = "hotspot");

// sigma(t) sample by sample. When both channels load the hotspot, count this signal: cycles of
// a sum are not sums of cycles. Sizes must match (std::invalid_argument otherwise).
void hotspot_stress(const HotspotTransfer& t, std::span<const double> radial_n,
                    std::span<const double> vertical_n, std::span<double> out_pa);
std::vector<double> hotspot_stress(const HotspotTransfer& t, std::span<const double> radial_n,
                                   std::span<const double> vertical_n);

struct StressCycle {
  double amplitude_pa;  // half the range, >= 0
  double mean_pa;
  double count;
};

// Single-channel hotspot, sigma = k F + c: a load cycle maps to amplitude |k| range / 2 and mean
// k mean + c (a negative k swaps peaks and valleys; the range scales by |k|).
StressCycle stress_cycle(const Cycle& load, double pa_per_unit, double offset_pa);
std::vector<StressCycle> stress_cycles(std::span<const Cycle> load, double pa_per_unit,
                                       double offset_pa);
// From a load matrix at bin centres: (range centre, mean centre) of a range/mean matrix, or
// range |to - from| and mean (from + to) / 2 of the from/to bin centres. Empty bins are
// skipped. Bin centres are the usual choice: they neither over- nor under-state on average;
// put the bin edges where the damage is sensitive if that matters.
std::vector<StressCycle> stress_cycles(const CycleMatrix& load, double pa_per_unit,
                                       double offset_pa);

// ---- mean-stress correction ------------------------------------------------------------------

enum class MeanStressRule {
  none,       // sigma_e = sigma_a
  soderberg,  // sigma_e = sigma_a / (1 - sigma_m / sigma_y), the paper's eq. 7
  goodman,    // sigma_e = sigma_a / (1 - sigma_m / sigma_u)
  gerber,     // sigma_e = sigma_a / (1 - (sigma_m / sigma_u)^2)
  // [DOWLING09]: sigma_max = sigma_m + sigma_a; at sigma_max <= 0 the cycle does no damage
  // (the parameter is 0: Dowling's "infinite life" for a fully compressive cycle).
  morrow,  // sigma_e = sigma_a / (1 - sigma_m / sigma_f'), sigma_f' the true fracture strength
  swt,     // Smith-Watson-Topper: sigma_e = sqrt(sigma_max sigma_a)
  walker,  // sigma_e = sigma_max^(1 - gamma) sigma_a^gamma (gamma = 0.5 is SWT)
};

// Compressive means (sigma_m < 0): `ignore` (default) uses sigma_e = sigma_a, the common
// conservative choice, because Soderberg and Goodman would otherwise credit compression with a
// lower equivalent amplitude. `apply` uses the formula as written (Gerber, being even in
// sigma_m, then penalises compression like tension).
enum class CompressiveMean { ignore, apply };

struct MeanStressCorrection {
  MeanStressRule rule = MeanStressRule::soderberg;
  double yield_pa = 0.0;     // sigma_y, needed by Soderberg
  double ultimate_pa = 0.0;  // sigma_u, needed by Goodman and Gerber
  CompressiveMean compressive = CompressiveMean::ignore;
  double true_fracture_pa = 0.0;  // sigma_f', needed by Morrow
  // Walker's material exponent, in (0, 1]: ~0.5 for many steels, lower for higher strength
  // ([DOWLING09] fits gamma = 0.8818 - 0.0002 sigma_u/MPa for steels).
  double walker_exponent = 0.5;
};

std::optional<std::string> validate(const MeanStressCorrection& c,
                                    std::string_view prefix = "mean_stress");

// A mean at or beyond the strength the rule divides by (denominator <= 0) is a static failure:
// no finite equivalent amplitude exists, so amplitude_pa is +inf and the flag is set; Miner
// damage reports such cycles apart instead of folding an infinity into D.
struct EquivalentAmplitude {
  double amplitude_pa;
  bool static_failure;
};

EquivalentAmplitude equivalent_amplitude(const MeanStressCorrection& c, double amplitude_pa,
                                         double mean_pa);

// ---- S-N curves ------------------------------------------------------------------------------

// What the curve does below its last segment.
enum class SnTail {
  extrapolate,      // the last slope continues: every stress > 0 has a finite life
  endurance_limit,  // stresses below endurance_stress_pa do no damage
  cutoff,           // flat beyond cutoff_cycles: S(cutoff_cycles) is a hard endurance limit
};

struct SnTailParams {
  SnTail kind = SnTail::extrapolate;
  double endurance_stress_pa = 0.0;  // endurance_limit
  double cutoff_cycles = 0.0;        // cutoff
};

// Piecewise Basquin: N = N_k (S / S_k)^(-m_k) on segment k; the knees are given in cycles and
// their stresses follow from continuity.
struct BasquinParams {
  double stress_pa = 0.0;           // S_0, a point of the first segment
  double cycles = 0.0;              // N_0 at S_0
  std::vector<double> slopes;       // m_0, m_1, ... (> 0), from low to high cycles
  std::vector<double> knee_cycles;  // N_1 < N_2 < ... where the slope changes (slopes - 1 values)
  SnTailParams tail;
};

// Tabulated curve, log-log interpolation between the points; beyond the first point the first
// segment's slope continues, beyond the last one the tail decides (extrapolate: last slope).
struct SnTableParams {
  std::vector<double> stress_pa;  // strictly decreasing
  std::vector<double> cycles;     // strictly increasing
  SnTailParams tail;
};

// The canonical curve both forms build: anchor k is (S_k, N_k), and the segment below it has
// slope m_k, N = N_k (S / S_k)^(-m_k) for S in (S_{k+1}, S_k]. Segment 0 also covers S > S_0 and
// the last segment every S <= S_K. A stress exactly at an anchor gets exactly N_k.
struct SnCurve {
  std::vector<double> stress_pa;
  std::vector<double> cycles;
  std::vector<double> slopes;
  double endurance_stress_pa = 0.0;  // S < this: infinite life; 0 = none
};

std::optional<std::string> validate(const BasquinParams& p, std::string_view prefix = "sn");
std::optional<std::string> validate(const SnTableParams& p, std::string_view prefix = "sn");
// Also checks that every anchor lies on the segment above it (1e-9 relative).
std::optional<std::string> validate(const SnCurve& c, std::string_view prefix = "sn");

// Parameters must be valid (validate them first).
SnCurve make_sn_curve(const BasquinParams& p);
SnCurve make_sn_curve(const SnTableParams& p);

// Cycles to failure on the curve at a fully reversed amplitude; +inf below the endurance stress
// (a stress exactly at the endurance stress has the finite life of the curve there).
double cycles_to_failure(const SnCurve& c, double amplitude_pa);
// The curve's stress at a cycle count, ignoring the endurance stress (its inverse elsewhere).
double stress_at_cycles(const SnCurve& c, double cycles);

// ---- working curve: modifying factors and life reduction -------------------------------------

// Low-cycle life reduction: N_working = N / f for N < below_cycles (the paper applies it to
// "cycles less than 1e4"). Taken literally (`step`) the curve jumps by f at 1e4 cycles. `fade`
// (default) keeps the full reduction below 1e4 and removes it gradually, linearly in log N,
// between N = 1e4 and N = f * 1e4: N_working = N^2 / (f * 1e4) there, continuous at both ends.
enum class LifeReductionJoin { fade, step };

// Multiplicative strength factors (each in (0, 1] normally; > 0 required). Their product k_total
// scales the curve's stresses: the working curve has S_working(N) = k_total S(N), i.e. an
// applied amplitude sigma is read on the mean curve at sigma / k_total; the endurance stress
// scales the same way.
struct SnModifiers {
  double surface = 1.0;
  double size = 1.0;
  double impact = 1.0;
  double reliability = 1.0;
  double temperature = 1.0;
  double corrosion = 1.0;
  double flaw = 1.0;            // degradation for initial flaws (fatigue flaw tolerance)
  double life_reduction = 1.0;  // f >= 1
  double life_reduction_below_cycles = 1e4;
  LifeReductionJoin join = LifeReductionJoin::fade;
};

std::optional<std::string> validate(const SnModifiers& m, std::string_view prefix = "modifiers");
double strength_factor(const SnModifiers& m);  // k_total
// The life-reduction rule applied to cycles read on the (degraded) curve.
double reduced_life(const SnModifiers& m, double cycles);
// Working-curve cycles at an equivalent fully reversed amplitude.
double working_cycles(const SnCurve& c, const SnModifiers& m, double amplitude_pa);

// ---- Palmgren-Miner --------------------------------------------------------------------------

// The fatigue description of one hotspot's material and detail.
struct FatigueModel {
  MeanStressCorrection mean_stress;
  SnCurve sn;
  SnModifiers modifiers;
};

std::optional<std::string> validate(const FatigueModel& m);

struct DamageResult {
  double damage = 0.0;                  // D = sum n_i / N_i over cycles with a finite life
  double cycles = 0.0;                  // sum n_i, all cycles given
  double cycles_below_endurance = 0.0;  // sum n_i with infinite life (no damage)
  double static_failure_cycles = 0.0;   // sum n_i whose mean reached the strength
  bool static_failure() const { return static_failure_cycles > 0.0; }
};

DamageResult miner_damage(std::span<const StressCycle> cycles, const FatigueModel& model);

// Fatigue life = design life / D (eq. 9), in the unit of design_life: +inf when D = 0, and 0
// when any cycle failed statically.
double fatigue_life(double design_life, const DamageResult& damage);

// Damage-equivalent value at `reference_cycles` for slope m: S_eq = (sum n_i S_i^m / N_ref)^(1/m),
// the constant-amplitude level that does the same single-slope damage.
struct DamageEquivalentParams {
  double slope = 0.0;             // m > 0
  double reference_cycles = 0.0;  // N_ref > 0
};

std::optional<std::string> validate(const DamageEquivalentParams& p,
                                    std::string_view prefix = "del");
// Of the cycle ranges (a damage-equivalent load range when the cycles are loads).
double damage_equivalent(std::span<const Cycle> cycles, const DamageEquivalentParams& p);
// Of the ranges at bin centres (see stress_cycles for the centre convention).
double damage_equivalent(const CycleMatrix& matrix, const DamageEquivalentParams& p);
// Of stress amplitudes.
double damage_equivalent(std::span<const StressCycle> cycles, const DamageEquivalentParams& p);

}  // namespace dicamp::postproc
