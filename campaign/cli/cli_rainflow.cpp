// `dicamp rainflow`: rainflow-count one signal of a CSV or HDF5 record, streamed in blocks
// (memory independent of the record length: the samples are never held whole, the cycles only
// when printed to the terminal or for --damage-history), by method and residue mode, with
// optional sample indices, a range/mean matrix, the per-cycle table and a damage history.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "campaign/cli/cli.hpp"
#include "campaign/io/csv_io.hpp"
#include "campaign/io/rainflow_io.hpp"
#include "campaign/post/sn_library.hpp"
#include "core/error.hpp"
#include "postproc/cycle_matrix.hpp"
#include "postproc/fatigue.hpp"
#include "postproc/rainflow_methods.hpp"

namespace po = boost::program_options;

namespace dicamp::campaign {
namespace {

using namespace dicamp::postproc;

constexpr std::size_t kBlock = std::size_t{1} << 18;  // samples per read: 2 MiB

struct Args {
  std::string file, column, residual_text, method_text;
  MethodOptions counting;
  bool with_index = false;
  std::optional<BinSpec> range_bins, mean_bins;
  std::string out, matrix, damage_history, sn_curve;
  double thickness_m = 0.0, pa_per_unit = 1.0;
  bool fast() const {
    return counting.method == CountingMethod::astm && !with_index && damage_history.empty();
  }
};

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

ResidualMode parse_residual(const std::string& v) {
  const std::pair<const char*, ResidualMode> names[] = {
      {"half", ResidualMode::half_cycles},
      {"half_cycles", ResidualMode::half_cycles},
      {"repeat", ResidualMode::repeat},
      {"discard", ResidualMode::discard},
      {"full", ResidualMode::full_cycles},
      {"full_cycles", ResidualMode::full_cycles},
      {"clormann-seeger", ResidualMode::clormann_seeger},
      {"clormann_seeger", ResidualMode::clormann_seeger},
      {"din45667", ResidualMode::din45667}};
  for (const auto& [name, mode] : names)
    if (v == name) return mode;
  throw InputError("--residue " + v +
                   ": unknown value (valid values are half, repeat, discard, full, "
                   "clormann-seeger, din45667)");
}

CountingMethod parse_method(const std::string& v) {
  if (v == "astm") return CountingMethod::astm;
  if (v == "4point" || v == "four_point") return CountingMethod::four_point;
  if (v == "hcm") return CountingMethod::hcm;
  throw InputError("--method " + v + ": unknown value (valid values are astm, 4point, hcm)");
}

Args parse_args(const po::variables_map& vm) {
  if (!vm.count("column")) throw InputError("--column is required (see `dicamp rainflow --help`)");
  Args a;
  a.file = vm["file"].as<std::string>();
  a.column = vm["column"].as<std::string>();
  a.counting.gate = vm["gate"].as<double>();
  a.residual_text =
      vm.count("residue") ? vm["residue"].as<std::string>() : vm["residual"].as<std::string>();
  a.counting.residual = parse_residual(a.residual_text);
  a.method_text = vm["method"].as<std::string>();
  a.counting.method = parse_method(a.method_text);
  if (auto e = validate(RainflowOptions{a.counting.gate, a.counting.residual}))
    throw InputError("--gate: " + *e);
  a.with_index = vm["with-index"].as<bool>();
  a.range_bins = parse_bins(vm, "range-bins");
  a.mean_bins = parse_bins(vm, "mean-bins");
  for (auto [flag, field] :
       {std::pair{"out", &a.out}, std::pair{"matrix", &a.matrix},
        std::pair{"damage-history", &a.damage_history}, std::pair{"sn-curve", &a.sn_curve}})
    if (vm.count(flag)) *field = vm[flag].as<std::string>();
  a.thickness_m = vm["thickness-m"].as<double>();
  a.pa_per_unit = vm["pa-per-unit"].as<double>();
  if (!a.damage_history.empty() && a.sn_curve.empty())
    throw InputError(
        "--damage-history needs --sn-curve NAME (a library curve, e.g. "
        "DNV-RP-C203:D:air)");
  if (!(a.pa_per_unit != 0.0) || !std::isfinite(a.pa_per_unit))
    throw InputError("--pa-per-unit: must be finite and not 0");
  if (!(a.thickness_m >= 0.0 && a.thickness_m <= 1.0))
    throw InputError("--thickness-m: must be in [0, 1]");
  return a;
}

struct Summary {
  std::size_t samples = 0, entries = 0;
  double cycles = 0.0, rmax = 0.0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
};

// Damage of each cycle on an S-N curve, placed at the cycle's second reversal (to_index).
struct DamageHistory {
  SnCurve curve;
  double pa_per_unit = 1.0;
  std::vector<std::pair<std::size_t, double>> at;
  void add(const IndexedCycle& c) {
    const double n = cycles_to_failure(curve, 0.5 * std::abs(pa_per_unit) * c.cycle.range);
    if (std::isfinite(n)) at.emplace_back(c.to_index, c.cycle.count / n);
  }
  double write(const std::string& path);
};

double DamageHistory::write(const std::string& path) {
  std::sort(at.begin(), at.end());
  CsvWriter w(path, {"sample_index", "damage", "cumulative_damage"});
  double total = 0.0;
  for (std::size_t i = 0; i < at.size();) {
    const std::size_t index = at[i].first;
    double d = 0.0;
    for (; i < at.size() && at[i].first == index; ++i) d += at[i].second;
    total += d;
    w.row({static_cast<double>(index), d, total});
  }
  w.commit();
  return total;
}

// The cycles' consumers in one counting pass (null: not wanted).
struct Outputs {
  CycleMatrixSink* matrix = nullptr;
  CycleTableWriter* table = nullptr;
  std::vector<Cycle>* kept = nullptr;
  DamageHistory* damage = nullptr;
  bool span = false;  // track the signal's min and max (the default mean bins)
};

void take(const Cycle& c, Summary& s, const Outputs& o) {
  ++s.entries;
  s.cycles += c.count;
  s.rmax = std::max(s.rmax, c.range);
  if (o.matrix) (*o.matrix)(c);
  if (o.kept) o.kept->push_back(c);
}

void span_of(std::span<const double> block, Summary& s) {
  for (const double v : block) s.lo = std::min(s.lo, v), s.hi = std::max(s.hi, v);
}

// The fast path (ASTM, no indices): the summary and the matrix, then `extra` (the table, or
// the cycles kept for the terminal), one instantiation each, so that the counter's inner loop
// of a matrix-only run carries no code for the others (it cost that run a fifth more
// instructions, callgrind).
template <class Extra>
Summary count_fast(const Args& a, const Outputs& o, Extra extra) {
  Summary s;
  RainflowStream stream(RainflowOptions{a.counting.gate, a.counting.residual});
  auto sink = [&](const Cycle& c) {
    ++s.entries;
    s.cycles += c.count;
    s.rmax = std::max(s.rmax, c.range);
    if (o.matrix) (*o.matrix)(c);
    extra(c);
  };
  s.samples = read_signal_prefetched(a.file, a.column, kBlock, [&](std::span<const double> b) {
    if (o.span) span_of(b, s);
    stream.push(b, sink);
  });
  stream.finish(sink);
  return s;
}

// One streaming pass over the signal.
Summary count_pass(const Args& a, const Outputs& o) {
  if (a.fast()) {
    if (o.table) return count_fast(a, o, [&](const Cycle& c) { o.table->add(c); });
    if (o.kept) return count_fast(a, o, [&](const Cycle& c) { o.kept->push_back(c); });
    return count_fast(a, o, [](const Cycle&) {});
  }
  Summary s;
  IndexedTurningPoints tp(a.counting.gate);
  MethodCounter counter(a.counting.method, a.counting.residual);
  std::vector<IndexedPoint> points;
  const IndexedSink sink = [&](const IndexedCycle& c) {
    take(c.cycle, s, o);
    if (o.table && a.with_index) o.table->add(c.cycle, c.from_index, c.to_index);
    if (o.table && !a.with_index) o.table->add(c.cycle);
    if (o.damage) o.damage->add(c);
  };
  auto count = [&] {
    for (const IndexedPoint& p : points) counter.push(p, sink);
    points.clear();
  };
  s.samples = read_signal_prefetched(a.file, a.column, kBlock, [&](std::span<const double> b) {
    if (o.span) span_of(b, s);
    tp.push(b, s.samples, points);
    s.samples += b.size();
    count();
  });
  tp.finish(points);
  count();
  counter.finish(sink);
  return s;
}

void write_matrix(const std::string& path, const CycleMatrix& m, const BinSpec& rb,
                  const BinSpec& mb) {
  CsvWriter w(path, {"range_lo", "range_hi", "mean_lo", "mean_hi", "cycles"});
  for (int i = 0; i < rb.n; ++i)
    for (int j = 0; j < mb.n; ++j)
      w.row({bin_lower(rb, i), bin_lower(rb, i + 1), bin_lower(mb, j), bin_lower(mb, j + 1),
             m.at(i, j)});
  w.commit();
}

void print_cycles(const std::vector<Cycle>& cycles) {
  std::printf("%14s %14s %6s %14s %14s\n", "range", "mean", "count", "from", "to");
  for (const Cycle& c : cycles)
    std::printf("%14.7g %14.7g %6.1f %14.7g %14.7g\n", c.range, c.mean, c.count, c.from, c.to);
}

po::options_description rainflow_options() {
  po::options_description opts(
      "dicamp rainflow: rainflow-count one signal and print or write its cycles, matrix and "
      "damage history.\nThe record is streamed in blocks: memory does not grow with its length "
      "(but for the terminal table and --damage-history).\n\n"
      "usage: dicamp rainflow series.csv|series.h5 --column NAME [--gate X] [--method "
      "astm|4point|hcm]\n"
      "       [--residue half|repeat|discard|full|clormann-seeger|din45667] [--with-index]\n"
      "       [--range-bins lo:hi:n] [--mean-bins lo:hi:n] [--out cycles.csv] [--matrix "
      "matrix.csv]\n"
      "       [--damage-history d.csv --sn-curve DNV-RP-C203:D:air [--thickness-m t] "
      "[--pa-per-unit k]]\n\noptions");
  auto add = opts.add_options();
  add("help,h", "this help");
  add("file", po::value<std::string>(), "CSV (dicamp simulate/seaway --out) or HDF5 record");
  add("column", po::value<std::string>(),
      "column (CSV header name, or /record|/timeseries dataset)");
  add("gate", po::value<double>()->default_value(0.0),
      "hysteresis gate in signal units (reversals <= gate dropped)");
  add("method", po::value<std::string>()->default_value("astm"),
      "astm (E1049 5.4.4), 4point (DIN 45667), hcm (Clormann-Seeger, from the signal's zero)");
  add("residue", po::value<std::string>(),
      "half (ASTM 5.4.4), repeat (5.4.5), discard, full, clormann-seeger, din45667");
  add("residual", po::value<std::string>()->default_value("half_cycles"),
      "the former spelling of --residue (half_cycles, repeat, ...)");
  add("with-index", po::bool_switch(), "--out: add each cycle's reversal sample indices");
  add("range-bins", po::value<std::string>(), "range bins lo:hi:n (default 0:max range:20)");
  add("mean-bins", po::value<std::string>(),
      "mean bins lo:hi:n (default min:max of the signal:20)");
  add("out", po::value<std::string>(), "cycle table CSV (range, mean, count, from, to)");
  add("matrix", po::value<std::string>(),
      "range/mean matrix CSV (range_lo, range_hi, mean_lo, mean_hi, cycles)");
  add("damage-history", po::value<std::string>(),
      "CSV of damage per sample index (at each cycle's second reversal) and its sum");
  add("sn-curve", po::value<std::string>(), "library S-N curve for --damage-history");
  add("thickness-m", po::value<double>()->default_value(0.0), "detail thickness (DNV curves)");
  add("pa-per-unit", po::value<double>()->default_value(1.0), "stress in Pa per signal unit");
  return opts;
}

}  // namespace

int cmd_rainflow(const std::vector<std::string>& args) {
  po::options_description opts = rainflow_options();
  const auto parsed = parse_subcommand(opts, args, "file", "a signal file", "rainflow");
  if (!parsed) return kExitOk;
  const Args a = parse_args(*parsed);
  std::optional<DamageHistory> damage;
  if (!a.damage_history.empty()) {
    const SnLibraryEntry* e = find_library_curve(a.sn_curve);
    if (e == nullptr)
      throw InputError("--sn-curve " + a.sn_curve + ": no such library curve (" +
                       library_names(a.sn_curve.substr(0, a.sn_curve.find(':') + 1)) + ")");
    damage.emplace();
    damage->curve = make_library_curve(*e, 1e3 * a.thickness_m);
    damage->pa_per_unit = a.pa_per_unit;
  }
  // Default bins need the largest range and the signal's span: a first pass finds them.
  Summary s;
  if (!a.range_bins || !a.mean_bins) {
    Outputs first;
    first.span = true;
    Args counting_only;  // no outputs: the same cycles, for their largest range
    counting_only.file = a.file;
    counting_only.column = a.column;
    counting_only.counting = a.counting;
    s = count_pass(counting_only, first);
  }
  const BinSpec rb = a.range_bins.value_or(BinSpec{0.0, s.rmax > 0 ? s.rmax : 1.0, 20});
  const BinSpec mb = a.mean_bins.value_or(BinSpec{s.lo, s.hi > s.lo ? s.hi : s.lo + 1.0, 20});
  CycleMatrix m = make_range_mean_matrix(rb, mb);
  CycleMatrixSink matrix(m);
  std::optional<CycleTableWriter> table;
  if (!a.out.empty()) table.emplace(a.out, a.with_index);
  std::vector<Cycle> kept;
  Outputs o{&matrix, table ? &*table : nullptr, a.out.empty() && a.matrix.empty() ? &kept : nullptr,
            damage ? &*damage : nullptr};
  s = count_pass(a, o);
  std::printf(
      "%s: %zu samples, %zu turning-point cycles entries, %.10g cycles (half cycles count 0.5), "
      "max range %.10g, gate %g, residual %s%s%s\n",
      a.column.c_str(), s.samples, s.entries, s.cycles, s.rmax, a.counting.gate,
      a.residual_text.c_str(), a.counting.method == CountingMethod::astm ? "" : ", method ",
      a.counting.method == CountingMethod::astm ? "" : a.method_text.c_str());
  if (m.clamped > 0)
    std::printf("warning: %.10g cycles fell outside the bins (clamped into the end bins)\n",
                m.clamped);
  if (table) {
    table->commit();
    std::printf("wrote %s\n", a.out.c_str());
  } else if (a.matrix.empty()) {
    print_cycles(kept);
  }
  if (!a.matrix.empty()) {
    write_matrix(a.matrix, m, rb, mb);
    std::printf("wrote %s\n", a.matrix.c_str());
  }
  if (damage) {
    const double total = damage->write(a.damage_history);
    std::printf("damage %.10g on %s; wrote %s\n", total, a.sn_curve.c_str(),
                a.damage_history.c_str());
  }
  return kExitOk;
}

}  // namespace dicamp::campaign
