// Shared by the libFuzzer targets (tests/fuzz/fuzz_<name>.cpp) and the regression test
// (tests/unit/test_fuzz_regressions.cpp): where an input is written and which real loader reads
// it, so that a regression file goes through exactly the code path that the fuzzer exercised.
//
// Inputs are files because the loaders take paths. Each process gets a workspace directory (under
// $TMPDIR, else /dev/shm, else /tmp) laid out so that the relative paths of the real configs and
// of the test data resolve:
//
//   <ws>/configs -> <source>/configs        "../../../../configs/..." (tests/system/data files)
//   <ws>/d1/d2/d3/d4/                       D: campaign inputs are written here
//   D/aircraft -> <source>/configs/aircraft "aircraft/helo_10t.toml" (campaigns)
//   D/ships -> <source>/configs/ships
//   D/rao/frigate_3200t.csv                 the RAO seed, for rao_file = "../rao/frigate_3200t.csv"
//   D/in/                                   case, aircraft and ship inputs ("../aircraft/...")
//   D/in/motion.csv                         the motion seed, for [motion] kind = "measured"
//   D/out/                                  scratch output (dicamp rainflow --matrix)
//
// Outcome rule: returning normally or throwing dicamp::InputError / RunError is a pass; any other
// exception, a crash or a sanitizer report is a bug.
#pragma once

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "campaign/cli/cli.hpp"
#include "campaign/config/aircraft_config.hpp"
#include "campaign/config/case_config.hpp"
#include "campaign/config/ship_config.hpp"
#include "campaign/io/csv_io.hpp"
#include "campaign/io/motion_io.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/post/post.hpp"
#include "core/error.hpp"
#include "core/rao.hpp"
#include "core/ship_motion.hpp"

namespace dicamp::fuzz {

namespace fs = std::filesystem;

enum class Target {
  campaign,
  aircraft,
  case_file,
  ship,
  rao_csv,
  motion_csv,
  rainflow_csv,
  post_toml,
  result_h5
};

struct TargetInfo {
  Target target;
  const char* name;       // fuzz_<name>, tests/fuzz/{seeds,regressions}/<name>/
  const char* file_name;  // the input's file name in the workspace
};

inline constexpr std::array<TargetInfo, 9> kTargets{{
    {Target::campaign, "campaign", "campaign.toml"},
    {Target::aircraft, "aircraft", "aircraft.toml"},
    {Target::case_file, "case", "case.toml"},
    {Target::ship, "ship", "ship.toml"},
    {Target::rao_csv, "rao_csv", "rao.csv"},
    {Target::motion_csv, "motion_csv", "motion_in.csv"},
    {Target::rainflow_csv, "rainflow_csv", "signal.csv"},
    {Target::post_toml, "post_toml", "post.toml"},
    {Target::result_h5, "result_h5", "0123456789abcdef.h5"},
}};

inline const TargetInfo& info(Target t) {
  for (const auto& i : kTargets)
    if (i.target == t) return i;
  std::abort();
}

// Seed inputs of a target besides tests/fuzz/seeds/<name>/: files (relative to the source
// directory) or directories whose *.toml files are seeds. scripts/fuzz copies the same list.
inline std::vector<std::string> extra_seeds(Target t) {
  switch (t) {
    case Target::campaign:
      return {"configs/quickstart.toml", "configs/probe_fatigue.toml", "configs/shol_wind.toml",
              "tests/system/data/bad_campaigns"};
    case Target::aircraft:
      return {"configs/aircraft"};
    case Target::case_file:
      return {"configs/cases"};
    case Target::ship:
      return {"configs/ships"};
    case Target::post_toml:
      return {"configs/post_quickstart.toml", "configs/post_probe_fatigue.toml",
              "configs/post_shol_wind.toml"};
    default:
      return {};
  }
}

class Workspace {
 public:
  explicit Workspace(const std::string& source_dir) {
    const char* tmp = std::getenv("TMPDIR");
    fs::path base = tmp && *tmp ? fs::path(tmp) : fs::path("/dev/shm");
    std::error_code ec;
    if (!fs::is_directory(base, ec)) base = "/tmp";
    // Workspaces of processes that died (a crash found, a killed run) are removed here.
    for (const auto& e : fs::directory_iterator(base, ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("dicamp-fuzz-", 0) != 0) continue;
      const long pid = std::strtol(name.c_str() + 12, nullptr, 10);
      if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
        fs::remove_all(e.path(), ec);
    }
    root_ = base / ("dicamp-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(root_, ec);
    const fs::path src(source_dir);
    dir_ = root_ / "d1" / "d2" / "d3" / "d4";
    fs::create_directories(dir_ / "in");
    fs::create_directories(dir_ / "rao");
    fs::create_directories(dir_ / "out");
    fs::create_directories(dir_ / "results" / "cases");
    fs::create_directory_symlink(src / "configs", root_ / "configs");
    fs::create_directory_symlink(src / "configs" / "aircraft", dir_ / "aircraft");
    fs::create_directory_symlink(src / "configs" / "ships", dir_ / "ships");
    fs::copy_file(src / "tests/fuzz/seeds/rao_csv/frigate_3200t.csv",
                  dir_ / "rao" / "frigate_3200t.csv");
    fs::copy_file(src / "tests/fuzz/seeds/motion_csv/motion.csv", dir_ / "in" / "motion.csv");
  }
  ~Workspace() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  // Where a target's input is written.
  std::string input_path(Target t) const {
    if (t == Target::result_h5) return (dir_ / "results" / "cases" / info(t).file_name).string();
    const fs::path d = t == Target::campaign ? dir_ : dir_ / "in";
    return (d / info(t).file_name).string();
  }
  std::string out_dir() const { return (dir_ / "out").string(); }
  std::string results_dir() const { return (dir_ / "results").string(); }

  std::string write(Target t, const std::uint8_t* data, std::size_t size) const {
    const std::string path = input_path(t);
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    f.close();
    if (!f) std::abort();  // the workspace is broken: not a finding
    return path;
  }

 private:
  fs::path root_, dir_;
};

// The real reader of `t` on the file at `path`, followed by what its callers do first with the
// result (building the case's motion source, looking up the RAO table, ...).
inline void load(Target t, const Workspace& ws, const std::string& path) {
  using namespace dicamp::campaign;
  switch (t) {
    case Target::campaign:
      (void)plan_campaign(path);
      break;
    case Target::aircraft:
      (void)load_aircraft_config(path);
      break;
    case Target::case_file: {
      const CaseSpec spec = load_case_file(path);
      // What `dicamp simulate` does next: the motion source and the Simulation, whose first
      // second of ship motion is then evaluated.
      const PreparedCase prepared = prepare_case(spec);
      if (prepared.motion.source) {
        core::MotionEvaluator ev(prepared.motion.source);
        (void)ev(std::min(1.0, spec.sim.ramp_s + spec.sim.duration_s));
      }
      break;
    }
    case Target::ship: {
      const core::ShipModel ship = load_ship_config(path);
      (void)rao_function(ship)(0.5, 1.0, 2.0);
      break;
    }
    case Target::rao_csv: {
      const core::RaoTable tab = read_rao_csv(path);
      for (const double w :
           {0.0, tab.omega.front(), 0.5 * (tab.omega.front() + tab.omega.back()), 1e3})
        for (const double h : {0.0, 1.0, 3.0, 5.0})
          (void)core::interpolate(tab, w, h, tab.speed.back());
      break;
    }
    case Target::motion_csv: {
      core::MeasuredMotion m = read_motion_csv(path);  // then as build_motion() and the evaluator
      auto src = std::make_shared<core::SampledSource>(std::move(m.t), std::move(m.dofs),
                                                       std::move(m.wave));
      core::MotionEvaluator ev(src);
      (void)ev(src->t_begin());
      (void)ev(0.5 * (src->t_begin() + src->t_end()));
      break;
    }
    case Target::rainflow_csv: {
      // `dicamp rainflow FILE --column <last column> --matrix OUT` (stdout is discarded by the
      // fuzz targets; the regression test lets it print).
      const CsvTable table = read_numeric_csv(path);
      if (table.header.empty()) break;
      (void)cmd_rainflow(
          {path, "--column=" + table.header.back(), "--matrix", ws.out_dir() + "/matrix.csv"});
      break;
    }
    case Target::post_toml:
      (void)read_post_config(path);
      break;
    case Target::result_h5: {
      // One result file in a folder without a store, through the whole post chain (quickstart's
      // post.toml): damaged bytes must be a RunError/InputError naming the file, not a crash.
      static const PostConfig cfg =
          read_post_config(std::string(DICAMP_SOURCE_DIR) + "/configs/post_quickstart.toml");
      (void)run_post(ws.results_dir(), cfg);
      break;
    }
  }
}

}  // namespace dicamp::fuzz
