// The quasi-static DI check ([FERRIER12] eqs 4-15, core/quasistatic.hpp) against the
// dynamic model on the same ship motion:
// - sea state 3: the quasi-static and dynamic turnover margins agree within 10%;
// - unsecured, brakes on, rising sea state: the dynamic slide appears where the quasi-static
//   slide margin crosses zero.
// Dynamic turnover margin (defined here): for each tip line the normal contact forces' centre of
// pressure lies d_i inside the line; margin_i = atan(TOD_i / h) - atan((TOD_i - d_i) / h), which
// is the quasi-static margin's definition (the load's line of action crossing the deck d_i inside
// the edge) with the load the aircraft actually puts on its tires, inertia of its own rocking
// included. At rest on a level deck it equals the turnover angle; it is 0 when the centre of
// pressure reaches the line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "campaign/config/aircraft_config.hpp"
#include "campaign/config/ship_config.hpp"
#include "core/quasistatic.hpp"
#include "core/ship_model.hpp"
#include "core/simulation.hpp"
#include "tests/support/sample_rows.hpp"

using namespace dicamp::core;

namespace {

const std::string kRoot = DICAMP_SOURCE_DIR;

using Rows = dicamp::test::SampleRows;

struct DeckCase {
  std::shared_ptr<AircraftModel> model;
  ShipModel ship;
  SimulationOptions sim;
  BuiltMotion motion;
};

DeckCase beam_seas(double hs, double tp, DeckFriction friction, double duration) {
  DeckCase s;
  s.model = std::make_shared<AircraftModel>(
      *dicamp::campaign::load_aircraft_config(kRoot + "/configs/aircraft/helo_10t.toml"));
  s.ship = dicamp::campaign::load_ship_config(kRoot + "/configs/ships/frigate_3200t.toml");
  MotionSpec spec;
  spec.seaway.spectrum = {SpectrumKind::bretschneider, hs, tp};
  spec.seaway.heading_rad = deg2rad(90);
  spec.seaway.seed = 3;
  s.motion = build_ship_motion(spec, s.ship);
  s.sim.duration_s = duration;
  s.sim.ramp_s = 20;
  s.sim.deck.z_S = s.ship.landing_spot_S.z();
  s.sim.deck.friction = friction;
  s.sim.placement.x_S = s.ship.landing_spot_S.x();
  return s;
}

QuasiStaticParams qs_params(const DeckCase& s) {
  QuasiStaticAero aero;  // no wind in these comparisons: the ship motion alone
  return quasistatic_params(*s.model, aero, s.sim.deck.friction.mu_static);
}

QuasiStaticSeries qs_series(const DeckCase& s, const std::vector<double>& t) {
  QuasiStaticOperation op;
  op.placement = s.sim.placement;
  op.deck_z_S = s.sim.deck.z_S;
  MotionEvaluator ev(s.motion.source);
  std::vector<MotionSample> m;
  for (double ti : t) m.push_back(ev(ti));
  return quasistatic_series(qs_params(s), op, t, m);
}

}  // namespace

TEST(QuasiStaticVsDynamic, TurnoverMarginsAgreeInSeaState3) {
  DeckCase s = beam_seas(0.88, 7.5, deck_friction(DeckSurface::dry), 600);
  Simulation sim(s.model, s.sim, s.motion.source);
  Rows rec;
  const auto summary = sim.run(&rec);
  ASSERT_TRUE(summary.completed()) << summary.integration.reason;
  std::vector<double> t;
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < rec.times.size(); ++i)
    if (rec.times[i] >= s.sim.ramp_s) {
      t.push_back(rec.times[i]);
      rows.push_back(i);
    }
  const QuasiStaticSeries qs = qs_series(s, t);
  const QuasiStaticParams p = qs_params(s);
  const FootprintGeometry g = footprint_geometry(p);
  // Wheel normal loads in the same order as the quasi-static contacts (station, wheel).
  std::vector<std::size_t> fz;
  for (const auto& c : sim.channels().all())
    if (c.name.rfind("tire.", 0) == 0 && c.name.size() > 3 &&
        c.name.substr(c.name.size() - 3) == ".fz")
      fz.push_back(static_cast<std::size_t>(sim.channels().find(c.name)));
  ASSERT_EQ(fz.size(), p.contacts.size());
  double dyn_min = 1e9, qs_min = 1e9;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const auto& v = rec.rows[rows[k]];
    double total = 0;
    Vec2 cop = Vec2::Zero();
    for (std::size_t c = 0; c < fz.size(); ++c) {
      total += v[fz[c]];
      cop += v[fz[c]] * p.contacts[c].r_D;
    }
    cop /= total;
    double margin = 1e9;
    for (const TipLine& line : g.tip_lines) {
      const Vec2 e = p.contacts[static_cast<std::size_t>(line.a)].r_D;
      const double d = line.normal_in.dot(cop - e);
      margin = std::min(margin, line.angle_rad - std::atan((line.tod_m - d) / p.cg_height_m));
    }
    dyn_min = std::min(dyn_min, margin);
    qs_min = std::min(qs_min, qs.turnover_margin_rad[k]);
  }
  std::printf(
      "SS3 beam seas: min turnover margin quasi-static %.3f deg, dynamic %.3f deg (TOR %.3f deg)\n",
      rad2deg(qs_min), rad2deg(dyn_min), rad2deg(g.tor_rad));
  // Issue tolerance 10%. The gap comes from the dynamic aircraft rocking on its gear (its own roll
  // acceleration shifts the centre of pressure) and from the footprint the quasi-static check
  // holds rigid; in SS3 both are small next to the ~35 deg turnover angle.
  EXPECT_NEAR(dyn_min, qs_min, 0.10 * qs_min);
}

TEST(QuasiStaticVsDynamic, SlideAppearsWhereTheSlideMarginCrossesZero) {
  const DeckFriction oily = deck_friction(DeckSurface::oily);
  double hs_qs = -1, hs_dyn = -1;
  for (double hs = 2.5; hs <= 5.51; hs += 0.5) {
    DeckCase s = beam_seas(hs, 9.7, oily, 200);
    // Every wheel braked and the nose unable to castor, so that every tire resists sliding as the
    // quasi-static check assumes (a castoring nose lets the aircraft slew about the mains).
    s.model->stations[0].swivel = Swivel::fixed;
    for (auto& st : s.model->stations) st.brakes = true;
    Simulation sim(s.model, s.sim, s.motion.source);
    Rows rec;
    const auto summary = sim.run(&rec);
    bool slid = false;
    for (const auto& e : summary.events) slid = slid || e.name == "first_slide";
    std::vector<double> t;
    for (double ti : rec.times)
      if (ti >= s.sim.ramp_s) t.push_back(ti);
    const QuasiStaticSeries qs = qs_series(s, t);
    std::printf("Hs %.1f m: quasi-static min slide margin %+.3f, dynamic slide %s\n", hs,
                qs.summary.slide.value, slid ? "yes" : "no");
    if (hs_qs < 0 && qs.summary.slide.value <= 0) hs_qs = hs;
    if (hs_dyn < 0 && slid) hs_dyn = hs;
  }
  ASSERT_GT(hs_qs, 0) << "the sweep must reach the quasi-static slide limit";
  ASSERT_GT(hs_dyn, 0) << "the sweep must make the aircraft slide";
  // Documented closeness: within one 0.5 m step of Hs (measured: the dynamic slide first appears
  // at Hs 2.5 m, the quasi-static margin crosses zero between 2.5 and 3.0 m). The dynamic model
  // slides a little earlier: the aircraft rocking on its gear raises the lateral-to-normal load
  // ratio at the tires above the rigid quasi-static value, tire compliance lets the footprint
  // creep, and once a tire slips it holds only mu_dynamic.
  EXPECT_LE(std::abs(hs_dyn - hs_qs), 0.5 + 1e-9)
      << "quasi-static " << hs_qs << " m, dynamic " << hs_dyn << " m";
}
