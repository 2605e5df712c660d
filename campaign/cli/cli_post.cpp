// `dicamp post`, `dicamp report`: post-processing a finished campaign into tables, plots and
// post.h5, and the self-contained HTML report (`dicamp rainflow`: cli_rainflow.cpp).
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>

#include "campaign/cli/cli.hpp"
#include "campaign/io/atomic_file.hpp"
#include "campaign/io/csv_io.hpp"
#include "campaign/io/folder_lock.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/post/post.hpp"
#include "campaign/post/report.hpp"
#include "core/error.hpp"
#include "postproc/cycle_matrix.hpp"
#include "postproc/rainflow.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

// A path option's value; an empty one is a usage error (exit 2), not "the current folder".
std::string post_path_arg(const po::variables_map& vm, const char* key) {
  const std::string v = vm[key].as<std::string>();
  if (v.empty())
    throw InputError(std::string("--") + key + " \"\": an empty path (give a file or folder name)");
  return v;
}

void add_post_options(po::options_description& opts) {
  opts.add_options()("campaign", po::value<std::string>(),
                     "campaign file whose weights, exposure and design life apply "
                     "(default: the one the store records, as it is now)")(
      "allow-missing", po::bool_switch(),
      "use the verified results only when some are damaged or missing, and state the "
      "excluded weight share (default: name them and exit 1)")(
      "more", po::value<std::vector<std::string>>(),
      "further output folders of the same campaign (the folders of "
      "`dicamp run --shard I/N`), given after the first: dir dir2 ...");
}

PostOptions post_options(const po::variables_map& vm) {
  PostOptions o;
  if (vm.count("campaign")) o.campaign_path = post_path_arg(vm, "campaign");
  o.allow_missing = vm["allow-missing"].as<bool>();
  if (vm.count("more"))
    for (const std::string& d : vm["more"].as<std::vector<std::string>>()) {
      if (d.empty())
        throw InputError("a campaign output folder is required: the name given is empty");
      o.more_dirs.push_back(d);
    }
  return o;
}

void print_excluded(const PostResult& r) {
  if (const std::string s = excluded_summary(r); !s.empty())
    std::fprintf(stderr, "%s\n", s.c_str());
}

}  // namespace

int cmd_post(const std::vector<std::string>& args) {
  po::options_description opts(
      "dicamp post: weighted rainflow spectra, hotspot damage and life, polar peaks and operating "
      "envelopes of a\n"
      "finished campaign, as CSV tables, SVG plots, post.h5 and a MANIFEST in dir/post/ (replaced "
      "as a whole).\n"
      "Every result is checked against the store (size, checksum) first; weights come from the "
      "campaign file\n"
      "as it now stands. Writes nothing inside dir with --out.\n\n"
      "usage: dicamp post dir [dir2 ...] --config post.toml [--out parent] [--campaign c.toml] "
      "[--allow-missing]\n"
      "(several folders: the shards of one campaign, `dicamp run --shard I/N`, read together; the "
      "set goes to the\n"
      "first, or --out)\n\noptions");
  opts.add_options()("help,h", "this help")("dir", po::value<std::string>(),
                                            "campaign output folder")(
      "config", po::value<std::string>(), "post-processing file (README \"Post-processing\")")(
      "out", po::value<std::string>(),
      "folder to put the post/ set in (default: the campaign folder)");
  add_post_options(opts);
  const auto parsed =
      parse_subcommand(opts, args, "dir", "a campaign output folder", "post", "more");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  if (!vm.count("config"))
    throw InputError("--config post.toml is required (see `dicamp post --help`)");
  const std::string dir = vm["dir"].as<std::string>();
  const std::string parent = vm.count("out") ? post_path_arg(vm, "out") : std::string();
  const PostConfig cfg = read_post_config(post_path_arg(vm, "config"));
  const PostResult r = run_post(dir, cfg, post_options(vm));
  // The folder the set goes into is locked while it is written: two posts (or a post and a
  // run) never swap sets under each other.
  const std::string target = parent.empty() ? dir : parent;
  fs::create_directories(target);
  const FolderLock lock(target, "dicamp post " + dir + " --config " + cfg.path);
  const auto files = write_post_outputs(r, cfg, parent);
  print_excluded(r);
  std::printf(
      "post %s: %zu cases read (%zu failed, %zu pending, %zu damaged or missing not included; %zu "
      "results "
      "no longer in the campaign ignored) in %.2f s (%.2f s verifying); design life %.6g years\n",
      r.dir.c_str(), r.cases.size(), r.failed.size(), r.pending, r.excluded.size(),
      r.not_in_campaign, r.seconds, r.verify_seconds, r.design_life_years);
  for (const auto& h : r.hotspots) {
    std::printf("  hotspot %-24s damage %.6g over the design life, life %.6g years", h.name.c_str(),
                h.life.damage, h.life_years);
    // The records' scatter beside the damage, so that a sample's or a short record's damage is
    // not read as exact (README "Precision of the design-life damage").
    const postproc::SumInterval& iv = h.life_interval;
    if (iv.estimated() && h.life.damage > 0) {
      const double pct = 100.0 * iv.half_width / h.life.damage;
      std::printf(" (+-%.*f%% at 95%% from the records' scatter)", pct < 10 ? 1 : 0, pct);
    }
    std::printf("\n");
  }
  std::printf("wrote %zu files in %s\n", files.size(),
              fs::path(files.front()).parent_path().c_str());
  return kExitOk;
}

int cmd_report(const std::vector<std::string>& args) {
  po::options_description opts(
      "dicamp report: one self-contained HTML page that opens offline in any browser: a summary "
      "(damage, life\n"
      "and verdict per hotspot, the limits' verdicts), damage contributions by sea state, "
      "heading, speed and\n"
      "phase, the worst cases with their stored time series around the peak, every plot as "
      "inline SVG, the\n"
      "inputs' provenance, and with --compare the comparison with another post-processed "
      "campaign. Reads the\n"
      "folders only.\n\n"
      "usage: dicamp report dir -o report.html [--config post.toml] [--campaign c.toml] "
      "[--allow-missing]\n"
      "                     [--compare other_dir]\n"
      "(without --config, the post.toml that the last `dicamp post dir` used)\n\noptions");
  opts.add_options()("help,h", "this help")("dir", po::value<std::string>(),
                                            "campaign output folder")(
      "out,o", po::value<std::string>(), "HTML file to write")("config", po::value<std::string>(),
                                                               "post-processing file")(
      "compare", po::value<std::string>(),
      "another campaign folder after `dicamp post` (or its post/ set): the section of "
      "`dicamp compare dir other_dir` (dir's post set is A)");
  add_post_options(opts);
  const auto parsed =
      parse_subcommand(opts, args, "dir", "a campaign output folder", "report", "more");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  if (!vm.count("out")) throw InputError("-o report.html is required (see `dicamp report --help`)");
  const std::string out = post_path_arg(vm, "out");
  ReportOptions ro;
  if (vm.count("compare")) ro.compare_dir = post_path_arg(vm, "compare");
  const std::string dir = vm["dir"].as<std::string>();
  std::string config;
  if (vm.count("config")) {
    config = post_path_arg(vm, "config");
  } else {
    std::string h5 = (fs::path(dir) / "post" / "post.h5").string();
    if (!fs::exists(h5))
      h5 = (fs::path(dir) / "post.h5").string();  // folders of dicamp 0.1 before the set
    if (!fs::exists(h5))
      throw InputError(dir + ": no post/post.h5: run `dicamp post " + dir +
                       " --config post.toml` first or give --config");
    config = H5Reader(h5, H5Open::sealed).attr_string("/", "post_config_path");
  }
  const PostConfig cfg = read_post_config(config);
  const PostResult r = run_post(dir, cfg, post_options(vm));
  print_excluded(r);
  write_file_atomically(out, render_report(r, cfg, ro));
  std::printf("wrote %s (%zu cases, %zu hotspots)\n", out.c_str(), r.cases.size(),
              r.hotspots.size());
  return kExitOk;
}

}  // namespace dicamp::campaign
