// `dicamp rainflow`, `dicamp post`, `dicamp report`: counting any signal, post-processing a
// finished campaign into tables, plots and post.h5, and the self-contained HTML report.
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
#include "core/error.hpp"
#include "postproc/cycle_matrix.hpp"
#include "postproc/rainflow.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

using namespace dicamp::postproc;

// "lo:hi:n" -> BinSpec.
std::optional<BinSpec> parse_bins(const po::variables_map& vm, const std::string& flag) {
  if (!vm.count(flag)) return std::nullopt;
  const std::string v = vm[flag].as<std::string>();
  BinSpec b;
  char tail = 0;
  if (std::sscanf(v.c_str(), "%lf:%lf:%d%c", &b.lo, &b.hi, &b.n, &tail) != 3 || !(b.hi > b.lo) ||
      b.n < 1 || b.n > 100000)
    throw InputError("--" + flag + " " + v +
                     ": expected lo:hi:n with hi > lo and 1 <= n <= 100000");
  return b;
}

std::vector<double> read_signal(const std::string& path, const std::string& column) {
  if (fs::path(path).extension() == ".h5") {
    H5Reader r(path);
    for (const std::string g : {"/record/", "/timeseries/"})
      if (r.exists(g + column)) return r.read_doubles(g + column);
    std::vector<std::string> have;
    for (const std::string g : {"/record", "/timeseries"})
      if (r.exists(g))
        for (const auto& n : r.list(g)) have.push_back(n);
    std::string list;
    for (const auto& h : have) list += (list.empty() ? "" : ", ") + h;
    throw InputError("--column " + column + ": no such record in " + path + " (it has: " + list +
                     ")");
  }
  const CsvTable t = read_numeric_csv(path);
  const int c = t.column(column);
  if (c < 0) {
    std::string list;
    for (const auto& h : t.header) list += (list.empty() ? "" : ", ") + h;
    throw InputError("--column " + column + ": no such column in " + path + " (columns: " + list +
                     ")");
  }
  std::vector<double> v;
  v.reserve(t.rows.size());
  for (const auto& row : t.rows) v.push_back(row[static_cast<std::size_t>(c)]);
  return v;
}

}  // namespace

int cmd_rainflow(const std::vector<std::string>& args) {
  po::options_description opts(
      "dicamp rainflow: rainflow-count one signal (ASTM E1049) and print or write its cycles and "
      "matrix.\n\n"
      "usage: dicamp rainflow series.csv|series.h5 --column NAME [--gate X] [--residual "
      "half_cycles|repeat]\n"
      "       [--range-bins lo:hi:n] [--mean-bins lo:hi:n] [--out cycles.csv] [--matrix "
      "matrix.csv]\n\noptions");
  opts.add_options()("help,h", "this help")("file", po::value<std::string>(),
                                            "CSV (dicamp simulate/seaway --out) or HDF5 record")(
      "column", po::value<std::string>(),
      "column (CSV header name, or /record|/timeseries dataset)")(
      "gate", po::value<double>()->default_value(0.0),
      "hysteresis gate in signal units (reversals <= gate dropped)")(
      "residual", po::value<std::string>()->default_value("half_cycles"),
      "half_cycles (ASTM 5.4.4) or repeat (5.4.5)")("range-bins", po::value<std::string>(),
                                                    "range bins lo:hi:n (default 0:max range:20)")(
      "mean-bins", po::value<std::string>(),
      "mean bins lo:hi:n (default min:max of the signal:20)")(
      "out", po::value<std::string>(), "cycle table CSV (range, mean, count, from, to)")(
      "matrix", po::value<std::string>(),
      "range/mean matrix CSV (range_lo, range_hi, mean_lo, mean_hi, cycles)");
  const auto parsed = parse_subcommand(opts, args, "file", "a signal file", "rainflow");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  if (!vm.count("column")) throw InputError("--column is required (see `dicamp rainflow --help`)");
  RainflowOptions o;
  o.gate = vm["gate"].as<double>();
  const std::string res = vm["residual"].as<std::string>();
  if (res == "half_cycles")
    o.residual = ResidualMode::half_cycles;
  else if (res == "repeat")
    o.residual = ResidualMode::repeat;
  else
    throw InputError("--residual " + res +
                     ": unknown value (valid values are half_cycles, repeat)");
  if (auto e = validate(o)) throw InputError("--gate: " + *e);
  const std::vector<double> x =
      read_signal(vm["file"].as<std::string>(), vm["column"].as<std::string>());
  const std::vector<Cycle> cycles = rainflow(x, o);

  double rmax = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo, n = 0;
  for (const Cycle& c : cycles) rmax = std::max(rmax, c.range), n += c.count;
  for (double v : x) lo = std::min(lo, v), hi = std::max(hi, v);
  BinSpec rb = parse_bins(vm, "range-bins").value_or(BinSpec{0.0, rmax > 0 ? rmax : 1.0, 20});
  BinSpec mb = parse_bins(vm, "mean-bins").value_or(BinSpec{lo, hi > lo ? hi : lo + 1.0, 20});
  CycleMatrix m = make_range_mean_matrix(rb, mb);
  add_cycles(m, cycles);

  std::printf(
      "%s: %zu samples, %zu turning-point cycles entries, %.10g cycles (half cycles count 0.5), "
      "max range %.10g, gate %g, residual %s\n",
      vm["column"].as<std::string>().c_str(), x.size(), cycles.size(), n, rmax, o.gate,
      res.c_str());
  if (m.clamped > 0)
    std::printf("warning: %.10g cycles fell outside the bins (clamped into the end bins)\n",
                m.clamped);
  if (vm.count("out")) {
    CsvWriter w(vm["out"].as<std::string>(), {"range", "mean", "count", "from", "to"});
    for (const Cycle& c : cycles) w.row({c.range, c.mean, c.count, c.from, c.to});
    w.commit();
    std::printf("wrote %s\n", vm["out"].as<std::string>().c_str());
  } else if (!vm.count("matrix")) {
    std::printf("%14s %14s %6s %14s %14s\n", "range", "mean", "count", "from", "to");
    for (const Cycle& c : cycles)
      std::printf("%14.7g %14.7g %6.1f %14.7g %14.7g\n", c.range, c.mean, c.count, c.from, c.to);
  }
  if (vm.count("matrix")) {
    CsvWriter w(vm["matrix"].as<std::string>(),
                {"range_lo", "range_hi", "mean_lo", "mean_hi", "cycles"});
    for (int i = 0; i < rb.n; ++i)
      for (int j = 0; j < mb.n; ++j)
        w.row({bin_lower(rb, i), bin_lower(rb, i + 1), bin_lower(mb, j), bin_lower(mb, j + 1),
               m.at(i, j)});
    w.commit();
    std::printf("wrote %s\n", vm["matrix"].as<std::string>().c_str());
  }
  return kExitOk;
}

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
  for (const auto& h : r.hotspots)
    std::printf("  hotspot %-24s damage %.6g over the design life, life %.6g years\n",
                h.name.c_str(), h.life.damage, h.life_years);
  std::printf("wrote %zu files in %s\n", files.size(),
              fs::path(files.front()).parent_path().c_str());
  return kExitOk;
}

int cmd_report(const std::vector<std::string>& args) {
  po::options_description opts(
      "dicamp report: one self-contained HTML page (inline SVG plots, damage and life per hotspot, "
      "worst and\n"
      "failed cases, campaign facts) that opens offline in any browser. Reads the folder only.\n\n"
      "usage: dicamp report dir -o report.html [--config post.toml] [--campaign c.toml] "
      "[--allow-missing]\n"
      "(without --config, the post.toml that the last `dicamp post dir` used)\n\noptions");
  opts.add_options()("help,h", "this help")("dir", po::value<std::string>(),
                                            "campaign output folder")(
      "out,o", po::value<std::string>(), "HTML file to write")("config", po::value<std::string>(),
                                                               "post-processing file");
  add_post_options(opts);
  const auto parsed =
      parse_subcommand(opts, args, "dir", "a campaign output folder", "report", "more");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  if (!vm.count("out")) throw InputError("-o report.html is required (see `dicamp report --help`)");
  const std::string out = post_path_arg(vm, "out");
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
  write_file_atomically(out, render_report(r, cfg));
  std::printf("wrote %s (%zu cases, %zu hotspots)\n", out.c_str(), r.cases.size(),
              r.hotspots.size());
  return kExitOk;
}

}  // namespace dicamp::campaign
