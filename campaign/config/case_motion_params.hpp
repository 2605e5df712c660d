// Described keys (core/param.hpp) of a case file's [motion] table beside core's SpectrumParams,
// SeawayParams and sinusoids, and of [solver] beside core's describe_solver: the motion's kind,
// its node interval, a fixed ship's heel and trim, a measured record's file, a seaway's named
// sea state and alternative periods, and the DOFs a case freezes.
//
// Beyond core/param.hpp's visitor, these descriptions use (campaign's two visitors, the reader
// TomlParams and the reference's RowCollector, take them; core's have no need):
//   v.number(const Param&, std::optional<double>&)   an optional key with no default: absent,
//   v.numbers(const Param&, std::optional<std::array<double, N>>&)   the value stays empty and
//   v.text(const Param&, std::optional<std::string>&)                nothing enters the case's
//   v.texts(const Param&, std::optional<std::vector<std::string>>&)  parameters (a case that
//                                              does not give tz_s is not one that gives 0);
//                                              Param::default_doc says what absence means
//   v.file(const Param&, std::string&)        a file the case reads (relative to the file that
//                                              names it; it must exist; the parameters hold its
//                                              content checksum, not its path)
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/param.hpp"
#include "core/physical_ranges.hpp"

namespace dicamp::campaign {

// [motion] kind: a core::MotionKind, or a ship held fixed (no motion source at all).
enum class MotionTableKind { seaway, measured, sinusoidal, fixed };
inline constexpr std::array<std::pair<std::string_view, MotionTableKind>, 4> kMotionTableKindNames{
    {{"seaway", MotionTableKind::seaway},
     {"measured", MotionTableKind::measured},
     {"sinusoidal", MotionTableKind::sinusoidal},
     {"fixed", MotionTableKind::fixed}}};

struct MotionKeys {
  MotionTableKind kind = MotionTableKind::seaway;
  double node_interval_s = 0.0;
};
template <class V>
void describe(V& v, MotionKeys& m) {
  v.choice({"kind",
            "ship motion: a seaway, a measured record, sinusoids per DOF or a fixed heel and trim",
            {},
            core::kRequired},
           m.kind, kMotionTableKindNames);
  v.when(m.kind != MotionTableKind::fixed, "kind is not \"fixed\"", [&] {
    // 0 or at least 1e-5 s (the reader checks the gap): see kMinNodeInterval in case_config.cpp.
    v.number({"node_interval_s", "motion evaluator's node spacing (0: automatic; else >= 1e-5)",
              core::Rule::range(0.0, 1.0)},
             m.node_interval_s);
  });
}

// kind = "fixed": the ship's static heel and trim.
struct FixedPose {
  double roll_rad = 0.0, pitch_rad = 0.0;
};
template <class V>
void describe(V& v, FixedPose& p) {
  v.number({"roll_deg", "static heel (positive starboard down)", core::Rule::range(-60.0, 60.0),
            false, core::KeyUnit::deg},
           p.roll_rad);
  v.number({"pitch_deg", "static trim (positive bow up)", core::Rule::range(-30.0, 30.0), false,
            core::KeyUnit::deg},
           p.pitch_rad);
}

// kind = "measured": the record.
struct MeasuredMotionFile {
  std::string file;
};
template <class V>
void describe(V& v, MeasuredMotionFile& m) {
  v.file({"file",
          "measured ship motion record (CSV: time_s and the 6 DOFs), relative to this file",
          {},
          core::kRequired},
         m.file);
}

// kind = "seaway": a named sea state, read before the spectrum (its Hs and Tp are the defaults
// of hs_m and tp_s).
struct SeaStateName {
  std::optional<std::string> sea_state;
};
template <class V>
void describe(V& v, SeaStateName& s) {
  v.text({"sea_state",
          "a named sea state (\"0-1\" to \"5\", [PROBE] Table 1): its Hs, Tp and wind",
          {},
          false,
          core::KeyUnit::si,
          "none (hs_m and a period are then required)"},
         s.sea_state);
}

// kind = "seaway": the peak period from another period of the same spectrum, and the
// Pierson-Moskowitz spectrum's wind; read after the spectrum's shape.
struct SeaPeriods {
  bool from_wind = false;  // spectrum = "pierson_moskowitz": the reader sets it first
  std::optional<double> tz_s, t1_s;
  double wind_speed_m_s = 0.0;
};
template <class V>
void describe(V& v, SeaPeriods& p) {
  namespace rg = core::ranges;
  v.number({"tz_s", "mean zero-crossing period, converted to tp_s by the spectrum's shape",
            rg::wave_period_s(), false, core::KeyUnit::si, "none (tp_s)"},
           p.tz_s);
  v.number({"t1_s", "mean period T1, converted to tp_s by the spectrum's shape",
            rg::wave_period_s(), false, core::KeyUnit::si, "none (tp_s)"},
           p.t1_s);
  v.when(p.from_wind, "spectrum = \"pierson_moskowitz\"", [&] {
    v.number({"wind_speed_kn", "wind speed at 19.5 m that sets the fully developed sea",
              rg::wind_speed_kn(), core::kRequired, core::KeyUnit::kn},
             p.wind_speed_m_s);
  });
}

// [solver] freeze: DOF subsets held fixed (checked against the aircraft's stations).
struct SolverFreeze {
  std::optional<std::vector<std::string>> freeze;
};
template <class V>
void describe(V& v, SolverFreeze& f) {
  v.texts({"freeze",
           "DOFs held fixed: aircraft_x/y/z/roll/pitch/yaw, aircraft_translation, "
           "aircraft_rotation, stations, station:<name>",
           {},
           false,
           core::KeyUnit::si,
           "none"},
          f.freeze);
}

}  // namespace dicamp::campaign
