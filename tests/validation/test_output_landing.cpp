// dopri54's steps end on the output instants where that saves evaluations, and such an output
// reads the step's own end-point evaluation instead of evaluating the equations of motion again
// (core/integrator.hpp landing_time, Simulation::channel_values). Checked on the SS5 probe case
// at the reference campaign's solver settings against the same run with every output
// interpolated inside its step (land_on_outputs = false): fewer evaluations, the same channels
// within the integration error, and the same result on a second run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "campaign/config/case_config.hpp"
#include "core/simulation.hpp"

using namespace dicamp;

namespace {

struct CaseRun {
  core::SimulationSummary summary;
  std::vector<std::string> names;
};

// The SS5 probe case at the reference campaign's solver settings, for duration_s after its ramp.
campaign::PreparedCase probe_case(double duration_s, bool land) {
  campaign::CaseSpec spec = campaign::load_case_file(std::string(DICAMP_SOURCE_DIR) +
                                                     "/configs/cases/ss5_probe_campaign.toml");
  spec.sim.duration_s = duration_s;
  spec.sim.integrator.land_on_outputs = land;
  return campaign::prepare_case(spec);
}

CaseRun run_probe_case(bool land) {
  auto pc = probe_case(120.0, land);
  CaseRun r{pc.simulation->run(), {}};
  for (int c = 0; c < pc.simulation->channels().size(); ++c)
    r.names.push_back(pc.simulation->channels()[c].name);
  return r;
}

}  // namespace

TEST(OutputLanding, FewerEvaluationsAndTheSameChannelsWithinTheIntegrationError) {
  const CaseRun landed = run_probe_case(true), interpolated = run_probe_case(false);
  ASSERT_TRUE(landed.summary.completed()) << landed.summary.integration.reason;
  ASSERT_TRUE(interpolated.summary.completed()) << interpolated.summary.integration.reason;
  // 20 Hz outputs against ~22 steps per simulated second: without landing each output costs an
  // evaluation of its own (~13% of them); with it most read their step's end point.
  const auto& a = landed.summary.integration;
  const auto& b = interpolated.summary.integration;
  const std::int64_t outputs = 20 * (120 + 20);
  std::printf(
      "evaluations: %lld + %lld for outputs landing, %lld + %lld without; steps %lld, %lld\n",
      static_cast<long long>(a.rhs_evaluations),
      static_cast<long long>(landed.summary.output_evaluations),
      static_cast<long long>(b.rhs_evaluations),
      static_cast<long long>(interpolated.summary.output_evaluations),
      static_cast<long long>(a.steps_accepted), static_cast<long long>(b.steps_accepted));
  // All but the one at t1 (a step end in any case), and the one at t = 0.
  EXPECT_EQ(interpolated.summary.output_evaluations, outputs);
  EXPECT_LT(landed.summary.output_evaluations, outputs / 2);
  EXPECT_LT(a.rhs_evaluations + landed.summary.output_evaluations,
            b.rhs_evaluations + interpolated.summary.output_evaluations);
  // The load channels' extremes and standard deviations: the two runs take different steps, so
  // they differ by the integration error; the campaign's tolerance keeps peaks within 0.5%
  // when halved (CampaignAccuracy), and both runs are at it, so 0.5% of the channel's range
  // bounds what a wrong reused evaluation (another state's forces) would far exceed.
  for (std::size_t c = 0; c < landed.names.size(); ++c) {
    const std::string& n = landed.names[c];
    if (n.rfind("gear.", 0) != 0 && n.rfind("probe.", 0) != 0 && n.rfind("tire.", 0) != 0) continue;
    if (n.find(".fz") == std::string::npos && n.find("oleo.force") == std::string::npos &&
        n.find("radial") == std::string::npos && n.find("vertical") == std::string::npos)
      continue;
    SCOPED_TRACE(n);
    const core::ChannelStats& x = landed.summary.stats[c];
    const core::ChannelStats& y = interpolated.summary.stats[c];
    const double range = y.max - y.min;
    ASSERT_GT(range, 0.0);
    EXPECT_LT(std::abs(x.max - y.max), 0.005 * range);
    EXPECT_LT(std::abs(x.min - y.min), 0.005 * range);
    EXPECT_LT(std::abs(x.stddev() - y.stddev()), 0.005 * y.stddev());
  }
  // Deterministic: a second run gives the same bits.
  const CaseRun again = run_probe_case(true);
  for (std::size_t c = 0; c < landed.names.size(); ++c) {
    EXPECT_EQ(again.summary.stats[c].max, landed.summary.stats[c].max) << landed.names[c];
    EXPECT_EQ(again.summary.stats[c].sum_sq, landed.summary.stats[c].sum_sq) << landed.names[c];
  }
}

// A second run on the same Simulation counts its own output evaluations, not the first run's
// too. (Its results are not the first run's bit for bit: the force balance's warm starts carry
// over; a campaign prepares every case afresh.)
TEST(OutputLanding, ASecondRunCountsItsOwnOutputEvaluations) {
  auto pc = probe_case(30.0, true);
  const core::SimulationSummary first = pc.simulation->run();
  const core::SimulationSummary second = pc.simulation->run();
  ASSERT_TRUE(first.completed() && second.completed());
  EXPECT_GT(first.output_evaluations, 0);
  EXPECT_NEAR(static_cast<double>(second.output_evaluations),
              static_cast<double>(first.output_evaluations),
              0.2 * static_cast<double>(first.output_evaluations));
}
