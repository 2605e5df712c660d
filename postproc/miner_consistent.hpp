// Haibach's consistent Miner rule ("konsequente Miner-Regel", [HAIBACH06] 3.2.9 and 3.2.11,
// eqs. 3.2-44 and 3.2-59), the option rfcnt offers [RFCNT]: the endurance limit falls as damage
// accumulates, S_D(D) = S_D (1 - D)^(1/q), so cycles below the original endurance limit start
// to do damage once larger cycles have lowered it. Every damaging cycle is read on the curve
// without its endurance limit (the last slope continued: "elementary" Miner).
//
// For a spectrum that repeats until failure: while S_D(D) falls from one amplitude level to the
// next, the damaging cycles are those at or above the current limit, doing their elementary
// damage D_el per repetition; the repetitions that phase takes are the fall of (S_D(D)/S_D)^q
// over D_el. The damage per repetition is one over the repetitions to failure. With every cycle
// at or above S_D this is elementary (= original) Miner; with none, no damage at all.
#pragma once

#include <map>
#include <span>
#include <vector>

#include "postproc/fatigue.hpp"

namespace dicamp::postproc {

enum class MinerRule {
  original,    // miner_damage: no damage below the endurance limit, ever
  consistent,  // this file's rule
};

struct ConsistentMinerParams {
  // q > 0; 0 = the slope of the curve's last segment minus 1 (Haibach's recommendation and
  // rfcnt's default, q = k - 1).
  double depression_exponent = 0.0;
};

std::optional<std::string> validate(const ConsistentMinerParams& p,
                                    std::string_view prefix = "miner");

// The q actually used for a curve.
double depression_exponent(const ConsistentMinerParams& p, const SnCurve& curve);

// The damage of one repetition of the cycles (amplitudes and means, mean-stress corrected and
// read on the working curve of `model`, as miner_damage does). A curve without an endurance
// limit gives miner_damage's damage. cycles_below_endurance counts the cycles below the
// original endurance limit (they may do damage here).
DamageResult consistent_miner_damage(std::span<const StressCycle> cycles, const FatigueModel& model,
                                     const ConsistentMinerParams& p = {});

// The rule itself over amplitude levels: each level's equivalent amplitude (working-curve
// terms, Pa) and the elementary damage per repetition of its cycles; the endurance limit of
// the working curve. Returns the damage per repetition.
struct DamageLevel {
  double amplitude_pa;
  double elementary_damage;
};
double consistent_miner(std::vector<DamageLevel> levels, double limit_pa, double q);

// A spectrum too large to keep (a campaign's weighted cycles): each cycle's elementary damage
// is summed exactly into a log-spaced amplitude bin (bins_per_decade, anchored at the endurance
// limit); a bin joins the damaging set at its upper edge, i.e. at most one bin width (0.23% in
// stress at 1000 per decade) before its cycles would: conservative by that much.
class ConsistentMinerSpectrum {
 public:
  ConsistentMinerSpectrum(const FatigueModel& model, const ConsistentMinerParams& p,
                          int bins_per_decade = 1000);
  // `weight` multiplies the cycle's count (a case's repeats).
  void add(const StressCycle& c, double weight);
  DamageResult result() const;

 private:
  FatigueModel model_, elementary_;
  double limit_ = 0.0, q_ = 1.0;
  int bins_per_decade_;
  DamageResult sums_;             // cycles, below endurance, static failures
  std::map<long, double> bins_;   // bin -> elementary damage
  double unbinned_damage_ = 0.0;  // no endurance limit: original Miner, no bins needed
};

}  // namespace dicamp::postproc
