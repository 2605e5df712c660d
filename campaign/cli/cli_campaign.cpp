// `dicamp plan`, `dicamp run`, `dicamp status`: the campaign engine's command line.
#include <unistd.h>

#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "campaign/cli/cli.hpp"
#include "campaign/config/case_config.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/atomic_file.hpp"
#include "campaign/io/campaign_store.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/run/campaign_run.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// Numbers with 17 significant digits (the listing's format so far; it reads back exactly).
// Fields are appended one by one: "," + text trips GCC 12's false -Wrestrict.
std::string cases_csv(const CampaignPlan& plan) {
  std::string s = "id,wave_seed,phases,combinations";
  const auto field = [&s](const std::string& text) { s.append(1, ',').append(text); };
  const auto number = [&field](double v) { field(core::significant_text(v, 17)); };
  for (const auto& a : plan.axes) field(csv_field(a.name));
  s += ",weight,cycles_per_year,cycles_design_life,exposure_h_per_year,duration_s,ramp_s\n";
  for (const auto& c : plan.cases) {
    s += c.id;
    field(std::to_string(c.wave_seed));
    field(csv_field(c.phases));
    field(std::to_string(c.combinations));
    for (const auto& l : c.levels) field(csv_field(l));
    number(c.weight);
    number(c.weight * plan.cycles_per_year);
    number(c.weight * plan.design_life_cycles);
    number(c.exposure_s_per_cycle * plan.cycles_per_year / 3600.0);
    number(c.duration_s);
    number(c.ramp_s);
    s += '\n';
  }
  return s;
}

std::string duration_text(double s) {
  if (s < 120) return core::fixed_text(s, 1) + " s";
  if (s < 7200) return core::fixed_text(s / 60, 1) + " min";
  if (s < 172800) return core::fixed_text(s / 3600, 1) + " h";
  return core::fixed_text(s / 86400, 1) + " days";
}

// The sample both `dicamp plan` and scripts/projection measure: shard 0 of about cases / 20, a
// fixed random subset (by case id) of the campaign, the same on every machine.
Shard calibration_shard(std::size_t cases) {
  return {0, std::max<std::uint64_t>(1, (cases + 10) / 20)};
}

// CPU cost of a case: its set-up (reading, seaway, settle, ramp-in) and the run's CPU per
// simulated second (solver and result sink), by the thread's CPU clock (a shared machine's load
// leaves it alone), over the first cases of the calibration shard. Each runs twice, 1 s and 200 s
// after its ramp-in (the longer one crosses ship-motion window refills, as a long record does): the
// difference is the per-second cost, the rest the set-up.
struct Calibration {
  std::string shard;
  int cases = 0;
  double setup_cpu_s = 0.0, cpu_per_simulated_s = 0.0;
};

Calibration calibrate(const CampaignPlan& plan) {
  const Shard shard = calibration_shard(plan.cases.size());
  const CampaignPlan sample = shard_of(plan, shard);
  Calibration cal{shard.text()};
  double setup = 0.0, per_s = 0.0;
  // A small campaign's shard 0 can be empty (the partition is by hash): then its first cases.
  for (const PlannedCase& c : sample.cases.empty() ? plan.cases : sample.cases) {
    if (cal.cases == 3) break;
    const CaseCpu brief = case_cpu_seconds(plan, c, 1.0);
    const CaseCpu longer = case_cpu_seconds(plan, c, 200.0);
    const double rate =
        longer.simulated_s > brief.simulated_s
            ? (longer.cpu_s - brief.cpu_s) / (longer.simulated_s - brief.simulated_s)
            : longer.cpu_s / std::max(longer.simulated_s, 1e-9);
    per_s += std::max(rate, 0.0);
    setup += std::max(brief.cpu_s - rate * brief.simulated_s, 0.0);
    ++cal.cases;
  }
  if (cal.cases == 0) return cal;
  cal.setup_cpu_s = setup / cal.cases;
  cal.cpu_per_simulated_s = per_s / cal.cases;
  return cal;
}

void print_estimate(const CampaignPlan& plan, int jobs) {
  const Calibration cal = calibrate(plan);
  if (cal.cases == 0 || !(cal.cpu_per_simulated_s > 0)) return;
  const double cpu_s = static_cast<double>(plan.cases.size()) * cal.setup_cpu_s +
                       cal.cpu_per_simulated_s * plan.simulated_s();
  std::printf(
      "calibration: %d cases of shard %s, CPU %.1f ms set-up per case and %.3g s per 1000 "
      "simulated s (%.0fx real time per core)\n",
      cal.cases, cal.shard.c_str(), 1e3 * cal.setup_cpu_s, 1e3 * cal.cpu_per_simulated_s,
      1.0 / cal.cpu_per_simulated_s);
  std::printf("estimated run time %.1f CPU hours: %s on %d free cores\n", cpu_s / 3600.0,
              duration_text(cpu_s / jobs).c_str(), jobs);
}

}  // namespace

int cmd_plan(const std::vector<std::string>& args) {
  po::options_description opts(
      "dicamp plan: expand a campaign file into its weighted cases and report counts, weight "
      "sums,\n"
      "simulated time and an estimated run time (from a short calibration run).\n\n"
      "usage: dicamp plan campaign.toml [--list cases.csv] [--jobs N] [--no-calibrate]\n\noptions");
  opts.add_options()("help,h", "this help")("campaign", po::value<std::string>(),
                                            "campaign file (TOML)")(
      "list", po::value<std::string>(), "write the case table as CSV")(
      "jobs,j", po::value<int>()->default_value(0),
      "threads assumed for the estimate (0: all cores)")("no-calibrate",
                                                         "skip the calibration run");
  const auto parsed = parse_subcommand(opts, args, "campaign", "a campaign file", "plan");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  const CampaignPlan plan = plan_campaign(vm["campaign"].as<std::string>());
  std::printf("campaign %s (%s, seed %llu)\n", plan.name.c_str(), plan.path.c_str(),
              static_cast<unsigned long long>(plan.seed));
  std::printf("%-22s %7s %12s  %s\n", "axis", "levels", "applies in", "condition");
  for (const auto& a : plan.axes)
    std::printf("%-22s %7zu %12zu  %s\n", a.name.c_str(), a.levels.size(), a.active,
                a.when.empty() ? "always" : a.when.c_str());
  std::printf("%-22s %7s %12s %14s %12s\n", "phase", "time_s", "combinations", "sum of p",
              "time share");
  double wsum = 0.0;
  for (const auto& p : plan.phases) {
    std::printf("%-22s %7.1f %12zu %14.12f %12.6f\n", p.name.c_str(), p.time_s, p.combinations,
                p.p_sum, p.share);
  }
  for (const auto& c : plan.cases) wsum += c.weight;
  std::printf("combinations %zu, distinct cases %zu, weight sum %.12f\n", plan.combinations,
              plan.cases.size(), wsum);
  const double sim_s = plan.simulated_s();
  std::printf(
      "simulated time %.2f h (ramp-in included); exposure: %.0f cycles/year, %.0f cycles "
      "over the design life\n",
      sim_s / 3600.0, plan.cycles_per_year, plan.design_life_cycles);
  if (!vm.count("no-calibrate") && !plan.cases.empty()) {
    int jobs = vm["jobs"].as<int>();
    if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    print_estimate(plan, jobs);
  }
  if (vm.count("list")) {
    write_file_atomically(vm["list"].as<std::string>(), cases_csv(plan));
    std::printf("wrote %s (%zu cases)\n", vm["list"].as<std::string>().c_str(), plan.cases.size());
  }
  return kExitOk;
}

int cmd_run(const std::vector<std::string>& args) {
  po::options_description opts(
      "dicamp run: run (or resume) a campaign into an output folder: SQLite store\n"
      "campaign.sqlite and one HDF5 result per case under cases/. Interrupting (Ctrl-C, SIGTERM)\n"
      "leaves the folder resumable: run the same command again. Under mpirun or srun --mpi=pmix,\n"
      "rank 0 owns the store and hands out cases in chunks; every rank runs cases.\n\n"
      "usage: dicamp run campaign.toml --out dir [--jobs N] [--retry-failed] [--verify] [--shard "
      "I/N]\n\noptions");
  opts.add_options()("help,h", "this help")("campaign", po::value<std::string>(),
                                            "campaign file (TOML)")(
      "out,o", po::value<std::string>(), "output folder (created if needed)")(
      "jobs,j", po::value<int>()->default_value(0), "threads per process (0: all cores)")(
      "retry-failed", "run failed cases again")(
      "verify",
      "on resume, read every recorded result whole and check its checksum (default: its size "
      "and modification time; post checks every result it reads by checksum)")(
      "limit", po::value<int>(), "run at most this many pending cases")(
      "shard", po::value<std::string>(),
      "I/N: run only shard I (0-based) of N, a stable partition of the case ids, "
      "into a folder of its own (job arrays without MPI; post reads the N folders "
      "together)");
  const auto parsed = parse_subcommand(opts, args, "campaign", "a campaign file", "run");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  if (!vm.count("out")) throw InputError("--out is required (the output folder)");
  RunOptions o;
  o.out_dir = vm["out"].as<std::string>();
  o.jobs = vm["jobs"].as<int>();
  if (o.jobs < 0) throw InputError("--jobs " + std::to_string(o.jobs) + ": must be >= 0");
  o.retry_failed = vm.count("retry-failed") > 0;
  o.verify = vm.count("verify") > 0;
  if (vm.count("limit")) o.limit = vm["limit"].as<int>();
  o.command = "dicamp run";
  for (const auto& a : args) o.command += " " + a;
  // Plan (and validate) before anything is written.
  CampaignPlan plan = plan_campaign(vm["campaign"].as<std::string>());
  if (vm.count("shard")) plan = shard_of(plan, parse_shard(vm["shard"].as<std::string>()));
  check_launch(launch_info());
  if (mpi_launched()) return run_campaign_mpi(plan, o);
  return run_campaign(plan, o);
}

int cmd_status(const std::vector<std::string>& args) {
  po::options_description opts(
      "dicamp status: report a campaign output folder (counts per status, failures).\n\n"
      "usage: dicamp status dir [--cases]\n\noptions");
  opts.add_options()("help,h", "this help")("dir", po::value<std::string>(), "output folder")(
      "cases", "list every case");
  const auto parsed = parse_subcommand(opts, args, "dir", "an output folder", "status");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  const std::string dir = vm["dir"].as<std::string>();
  if (!CampaignStore::exists(dir))
    throw InputError(dir + ": no campaign store (campaign.sqlite) here");
  CampaignStore store(dir, StoreAccess::read_only);
  const StoreCounts c = store.counts();
  const std::string shard = store.shard().empty() ? "" : " (shard " + store.shard() + ")";
  std::printf(
      "campaign %s%s: %lld cases: %lld done, %lld failed, %lld running, %lld pending "
      "(%lld older cases no longer in the campaign)\n",
      store.campaign_name().c_str(), shard.c_str(), static_cast<long long>(c.total),
      static_cast<long long>(c.done), static_cast<long long>(c.failed),
      static_cast<long long>(c.running), static_cast<long long>(c.pending),
      static_cast<long long>(c.retired));
  for (const auto& r : store.cases()) {
    if (r.status == "failed" && r.in_plan)
      std::printf("failed %s (%s, %d attempts): %s\n", r.id.c_str(), r.termination.c_str(),
                  r.attempts, r.error.c_str());
    else if (r.status == "pending" && r.in_plan && r.error.rfind("re-queued: ", 0) == 0)
      std::printf("pending %s: %s\n", r.id.c_str(),
                  r.error.c_str());  // its result file was damaged
    else if (vm.count("cases"))
      std::printf("%s %-8s %s %.6g %s\n", r.id.c_str(), r.status.c_str(), r.phases.c_str(),
                  r.weight, r.levels.c_str());
  }
  return c.failed ? kExitRunFailure : kExitOk;
}

}  // namespace dicamp::campaign
