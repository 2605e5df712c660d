// The reference fatigue campaign's solver settings (configs/probe_fatigue.toml [template.solver])
// are converged: on a fixed random sample of its cases, the peak loads of the fatigue channels
// stay within 0.5% of a run at half the tolerances (the convergence criterion of the overnight
// issue). The sample spans the campaign's sea states, headings, speeds, phases and weights.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "campaign/config/case_config.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "core/simulation.hpp"
#include "tests/support/sample_cases.hpp"

namespace fs = std::filesystem;
using namespace dicamp;

TEST(CampaignAccuracy, ReferenceCampaignToleranceConvergesPeakLoadsWithinHalfAPercent) {
  const auto plan = campaign::plan_campaign(
      std::string(DICAMP_SOURCE_DIR) + "/configs/probe_fatigue.toml", {.validate = false});
  const char* channels[] = {"probe.radial", "probe.vertical", "gear.nose.oleo.force",
                            "gear.main_left.oleo.force", "gear.main_right.oleo.force"};
  double worst = 0.0, worst_reference = 0.0;
  for (std::size_t k : dicamp::test::sample_indices(plan.cases.size(), 8, 2026)) {
    const auto& c = plan.cases[k];
    std::vector<std::vector<double>> peaks;
    // 1/100 of the tolerances is the reference: halving alone could hide a slowly converging
    // error that both runs share.
    for (double scale : {1.0, 0.5, 0.01}) {
      campaign::CaseSpec spec = campaign::read_planned_case(plan, c);
      // 300 s holds a few hundred wave encounters: enough for peaks well inside the distribution's
      // tail, short enough for the default tier.
      spec.sim.duration_s = 300.0;
      spec.sim.integrator.rel_tol *= scale;
      spec.sim.integrator.abs_tol *= scale;
      auto pc = campaign::prepare_case(spec);
      const auto s = pc.simulation->run();
      ASSERT_TRUE(s.completed()) << c.id << ": " << s.integration.reason;
      std::vector<double> p;
      for (const char* ch : channels) {
        const auto& st = s.stats[static_cast<std::size_t>(pc.simulation->channels().find(ch))];
        p.push_back(std::max(std::abs(st.max), std::abs(st.min)));
      }
      peaks.push_back(p);
    }
    for (std::size_t i = 0; i < std::size(channels); ++i) {
      const double rel = std::abs(peaks[0][i] / peaks[1][i] - 1.0);
      const double to_reference = std::abs(peaks[0][i] / peaks[2][i] - 1.0);
      worst = std::max(worst, rel);
      worst_reference = std::max(worst_reference, to_reference);
      EXPECT_LT(rel, 0.005) << c.id << " (" << c.phases << ") " << channels[i] << ": "
                            << peaks[0][i] << " N vs " << peaks[1][i]
                            << " N at half the tolerances";
      EXPECT_LT(to_reference, 0.005)
          << c.id << " (" << c.phases << ") " << channels[i] << ": " << peaks[0][i] << " N vs "
          << peaks[2][i] << " N at 1/100 of the tolerances";
    }
  }
  std::printf("largest peak-load change at half the tolerances: %.3f%%, at 1/100: %.3f%%\n",
              100.0 * worst, 100.0 * worst_reference);
}
