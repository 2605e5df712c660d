// Long tier (CTest label `long`, `scripts/test --long`; README "Fuzzing", mutation study):
// every reference input file mutated at random, each mutation fed to every command that reads
// that kind of file, each outcome classified.
//
// Sources: configs/aircraft/*.toml, configs/ships/*.toml, configs/cases/*.toml (paths made
// absolute, 2 s cases), configs/post_quickstart.toml and the RAO table
// tests/fuzz/seeds/rao_csv/frigate_3200t.csv (the reference ships use the parametric hull, so
// the table is read through a copy of the frigate with hull.rao_file). Commands:
//   aircraft, ship: dicamp plan (configs/quickstart.toml's template on the file), simulate and
//                   quasistatic (a 2 s case on it)
//   case:           dicamp simulate and quasistatic
//   post:           dicamp post on a finished quick-start campaign (run once per process)
//   RAO:            dicamp plan and simulate through the ship that refers to it
// Mutation kinds (cycled, positions drawn): delete a key line, number -> string, string ->
// number, array -> scalar, nan, inf, -inf, 1e308, -1e308, 0, negated number, duplicated key
// line, truncation at a random byte, binary garbage inserted, UTF-8 BOM, CRLF, NUL or '/' in a
// name, a 100,000-character string. The RAO table gets the same kinds on its fields and rows.
//
// Clean: exit 0 (the mutation was harmless), or exit 2 within the time limit with an error that
// starts `<mutated file>:<line>:` (or `<referring file>:<line>:` and names the mutated file
// as well) and nothing in the command's output folder. Unclean: a signal or an
// exit status >= 128, a hang (exit 124 from `timeout 60`), exit 1 or any other status, exit 2
// without file:line, or exit 2 with a file written. The test prints a table per source file and
// the overall figure `clean / total`, and fails on any unclean outcome.
//
// Seed: 20261216 unless DICAMP_MUTATION_SEED=<n> (printed in the log; the same n and files
// give the same mutations, one SplitMix64 stream per source file). DICAMP_MUTATIONS=<n>
// sets the mutations per file (default 100: 1,800 runs; 30 under AddressSanitizer),
// DICAMP_MUTATION_ONLY=<s> keeps only the source files whose name contains s, and
// DICAMP_MUTATION_EXE=<path> runs the study on another dicamp (an older build, for a before/after).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "campaign_support.hpp"
#include "cli_runner.hpp"
#include "core/seaway.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;
using Clock = std::chrono::steady_clock;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

constexpr int kTimeoutS = 60;

// ---- running one command ---------------------------------------------------------------------

struct CmdRun {
  int status = 0;  // waitpid status of `timeout`
  std::string out, err;
  double wall_s = 0;
};

// dicamp under `timeout -k 5 60`, stdout/stderr to files; 4 GiB of address space at most
// (not under ASan, which reserves far more), so that a runaway allocation fails instead of
// taking the machine.
CmdRun run_cli(const std::vector<std::string>& args, const std::string& scratch) {
  const std::string out_file = scratch + "/cmd.out", err_file = scratch + "/cmd.err";
  const auto t0 = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (o < 0 || e < 0 || in < 0) _exit(126);
    dup2(in, STDIN_FILENO);
    dup2(o, STDOUT_FILENO);
    dup2(e, STDERR_FILENO);
    if (!kSanitized) {
      const rlimit as{4ull << 30, 4ull << 30};
      setrlimit(RLIMIT_AS, &as);
    }
    if (::chdir(scratch.c_str()) != 0) _exit(126);
    const char* exe = std::getenv("DICAMP_MUTATION_EXE");
    std::vector<std::string> all{"timeout", "-k", "5", std::to_string(kTimeoutS),
                                 exe && *exe ? exe : DICAMP_EXE};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp("timeout", argv.data());
    _exit(127);
  }
  CmdRun r;
  waitpid(pid, &r.status, 0);
  // 125-127: `timeout` could not start dicamp (say, while a build relinks it): no outcome of
  // dicamp's, so try again a few times.
  static thread_local int retries = 0;
  if (WIFEXITED(r.status) && WEXITSTATUS(r.status) >= 125 && WEXITSTATUS(r.status) <= 127 &&
      retries < 5) {
    ++retries;
    ::sleep(2);
    CmdRun again = run_cli(args, scratch);
    --retries;
    return again;
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  return r;
}

// ---- the files ---------------------------------------------------------------------------------

struct Span {
  std::size_t begin = 0, end = 0;  // [begin, end) in the text; end excludes the '\n'
  int line = 0;                    // 1-based
};

std::vector<Span> lines_of(const std::string& t) {
  std::vector<Span> out;
  std::size_t b = 0;
  int n = 1;
  while (b < t.size()) {
    std::size_t e = t.find('\n', b);
    if (e == std::string::npos) e = t.size();
    out.push_back({b, e, n++});
    b = e + 1;
  }
  return out;
}

std::string trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return std::string(s);
}

bool is_key_line(const std::string& t, const Span& l) {
  const std::string s = trimmed(std::string_view(t).substr(l.begin, l.end - l.begin));
  return !s.empty() && s[0] != '#' && s[0] != '[' && s.find('=') != std::string::npos;
}

std::string key_of(const std::string& t, const Span& l) {
  const std::string s(t, l.begin, l.end - l.begin);
  return trimmed(s.substr(0, s.find('=')));
}

enum class Tok { number, string, array };
struct Token {
  Tok type;
  std::size_t pos, len;
  int line;
};

bool number_start(const std::string& t, std::size_t i, std::size_t end) {
  const auto digit = [&](std::size_t k) {
    return k < end && std::isdigit(static_cast<unsigned char>(t[k]));
  };
  const bool starts = digit(i) || ((t[i] == '-' || t[i] == '+') && digit(i + 1));
  if (!starts || i == 0) return starts;
  const char p = t[i - 1];
  return !(std::isalnum(static_cast<unsigned char>(p)) || p == '_' || p == '.' || p == '-');
}

// Numbers, strings and arrays in the values of the file's key lines (not in comments or keys).
std::vector<Token> toml_tokens(const std::string& t) {
  std::vector<Token> out;
  for (const Span& l : lines_of(t)) {
    if (!is_key_line(t, l)) continue;
    std::size_t i = t.find('=', l.begin) + 1;
    std::vector<std::size_t> open;  // '[' positions
    while (i < l.end) {
      const char c = t[i];
      if (c == '#') break;
      if (c == '"' || c == '\'') {
        std::size_t j = i + 1;
        while (j < l.end && t[j] != c) j += (c == '"' && t[j] == '\\') ? 2 : 1;
        if (j >= l.end) break;
        // A quoted key inside an inline table (`{ "a.b" = 2 }`) is no value.
        std::size_t k = j + 1;
        while (k < l.end && t[k] == ' ') ++k;
        if (k >= l.end || t[k] != '=') out.push_back({Tok::string, i, j + 1 - i, l.line});
        i = j + 1;
      } else if (c == '[') {
        open.push_back(i++);
      } else if (c == ']') {
        if (!open.empty()) {
          out.push_back({Tok::array, open.back(), i + 1 - open.back(), l.line});
          open.pop_back();
        }
        ++i;
      } else if (number_start(t, i, l.end)) {
        std::size_t j = i + 1;
        while (j < l.end &&
               (std::isalnum(static_cast<unsigned char>(t[j])) || t[j] == '.' || t[j] == '_' ||
                ((t[j] == '-' || t[j] == '+') && (t[j - 1] == 'e' || t[j - 1] == 'E'))))
          ++j;
        out.push_back({Tok::number, i, j - i, l.line});
        i = j;
      } else {
        ++i;
      }
    }
  }
  return out;
}

enum class Kind {
  delete_line,
  number_to_string,
  string_to_number,
  array_to_scalar,
  nan,
  inf,
  neg_inf,
  big,
  neg_big,
  zero,
  negated,
  duplicate_line,
  truncate,
  garbage,
  bom,
  crlf,
  nul_in_name,
  slash_in_name,
  long_string
};
constexpr int kKinds = 19;
const char* kind_name(Kind k) {
  static const char* names[kKinds] = {
      "delete line", "number->string", "string->number", "array->scalar", "nan",
      "inf",         "-inf",           "1e308",          "-1e308",        "0",
      "negated",     "duplicate line", "truncate",       "garbage",       "BOM",
      "CRLF",        "NUL in name",    "'/' in name",    "long string"};
  return names[static_cast<int>(k)];
}

struct Mutation {
  Kind kind;
  std::string text;  // the mutated file
  std::string what;  // kind and place, for the table
};

struct Rng {
  dicamp::core::SplitMix64 g;
  std::size_t below(std::size_t n) { return n ? static_cast<std::size_t>(g.next() % n) : 0; }
};

std::string excerpt(std::string s, std::size_t n = 60) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) >= 127) c = '?';
  if (s.size() > n) s = s.substr(0, n) + "...";
  return s;
}

std::string place(const std::string& t, int line) {
  const auto ls = lines_of(t);
  const Span& l = ls.at(static_cast<std::size_t>(line - 1));
  return "line " + std::to_string(line) + " `" +
         excerpt(trimmed(std::string_view(t).substr(l.begin, l.end - l.begin))) + "`";
}

// Byte-level mutations common to both formats; nullopt when `k` is not one of them.
std::optional<Mutation> byte_mutation(Kind k, const std::string& t, Rng& rng) {
  Mutation m{k, t, kind_name(k)};
  switch (k) {
    case Kind::truncate: {
      const std::size_t at = rng.below(t.size());
      m.text = t.substr(0, at);
      m.what += " at byte " + std::to_string(at) + " of " + std::to_string(t.size());
      return m;
    }
    case Kind::garbage: {
      const std::size_t at = rng.below(t.size() + 1), n = 1 + rng.below(16);
      std::string g;
      for (std::size_t i = 0; i < n; ++i) g.push_back(static_cast<char>(rng.below(256)));
      m.text.insert(at, g);
      m.what += " (" + std::to_string(n) + " bytes) at byte " + std::to_string(at);
      return m;
    }
    case Kind::bom:
      m.text = "\xEF\xBB\xBF" + t;
      return m;
    case Kind::crlf: {
      std::string o;
      for (char c : t) {
        if (c == '\n') o += '\r';
        o += c;
      }
      m.text = o;
      return m;
    }
    default:
      return std::nullopt;
  }
}

// One mutation of kind `k` of a TOML file, or nullopt when the file has no place for it.
std::optional<Mutation> toml_mutation(Kind k, const std::string& t, Rng& rng) {
  if (auto m = byte_mutation(k, t, rng)) return m;
  const auto ls = lines_of(t);
  std::vector<Span> keys;
  for (const Span& l : ls)
    if (is_key_line(t, l)) keys.push_back(l);
  const auto toks = toml_tokens(t);
  auto of = [&](Tok type, const std::function<bool(const Token&)>& also = nullptr) {
    std::vector<Token> v;
    for (const Token& x : toks)
      if (x.type == type && (!also || also(x))) v.push_back(x);
    return v;
  };
  auto replace = [&](const Token& x, const std::string& with) -> std::optional<Mutation> {
    Mutation m{k, t, kind_name(k)};
    m.what += " at " + place(t, x.line);
    m.text.replace(x.pos, x.len, with);
    return m;
  };
  auto pick = [&](const std::vector<Token>& v) -> std::optional<Token> {
    if (v.empty()) return std::nullopt;
    return v[rng.below(v.size())];
  };
  const auto numbers = of(Tok::number);
  std::optional<Token> num;
  switch (k) {
    case Kind::delete_line:
    case Kind::duplicate_line: {
      if (keys.empty()) return std::nullopt;
      const Span& l = keys[rng.below(keys.size())];
      Mutation m{k, t, std::string(kind_name(k)) + " " + place(t, l.line)};
      const std::size_t end = std::min(l.end + 1, t.size());
      if (k == Kind::delete_line)
        m.text.erase(l.begin, end - l.begin);
      else
        m.text.insert(end, t.substr(l.begin, end - l.begin) + (l.end == t.size() ? "\n" : ""));
      return m;
    }
    case Kind::number_to_string:
      if (!(num = pick(numbers))) return std::nullopt;
      return replace(*num, "\"" + t.substr(num->pos, num->len) + "\"");
    case Kind::string_to_number: {
      const std::optional<Token> s = pick(of(Tok::string));
      if (!s) return std::nullopt;
      return replace(*s, "42");
    }
    case Kind::array_to_scalar: {
      const std::optional<Token> a = pick(of(Tok::array));
      if (!a) return std::nullopt;
      std::string first = t.substr(a->pos + 1, a->len - 2);
      first = trimmed(first.substr(0, first.find(',')));
      return replace(*a, first.empty() || first[0] == '[' ? "1.0" : first);
    }
    case Kind::nan:
    case Kind::inf:
    case Kind::neg_inf:
    case Kind::big:
    case Kind::neg_big:
    case Kind::zero: {
      if (!(num = pick(numbers))) return std::nullopt;
      static const std::map<Kind, std::string> v = {{Kind::nan, "nan"},        {Kind::inf, "inf"},
                                                    {Kind::neg_inf, "-inf"},   {Kind::big, "1e308"},
                                                    {Kind::neg_big, "-1e308"}, {Kind::zero, "0"}};
      return replace(*num, v.at(k));
    }
    case Kind::negated: {
      if (!(num = pick(numbers))) return std::nullopt;
      std::string s = t.substr(num->pos, num->len);
      if (s[0] == '-')
        s.erase(0, 1);
      else
        s = "-" + (s[0] == '+' ? s.substr(1) : s);
      return replace(*num, s);
    }
    case Kind::nul_in_name:
    case Kind::slash_in_name: {
      const std::optional<Token> s = pick(of(Tok::string, [&](const Token& x) {
        for (const Span& l : keys)
          if (l.line == x.line) return key_of(t, l) == "name" && x.len > 2;
        return false;
      }));
      if (!s) return std::nullopt;
      const std::string body = t.substr(s->pos + 1, s->len - 2);
      const std::size_t at = rng.below(body.size() + 1);
      std::string nb = body;
      nb.insert(at, k == Kind::nul_in_name ? "\\u0000" : "/");
      return replace(*s, "\"" + nb + "\"");
    }
    case Kind::long_string: {
      const std::optional<Token> s = pick(of(Tok::string));
      if (!s) return std::nullopt;
      return replace(*s, "\"" + std::string(100000, 'x') + "\"");
    }
    default:
      return std::nullopt;
  }
}

// The same kinds on a CSV table: fields and rows stand for values and key lines, the header's
// column names for names.
std::optional<Mutation> csv_mutation(Kind k, const std::string& t, Rng& rng) {
  if (auto m = byte_mutation(k, t, rng)) return m;
  const auto ls = lines_of(t);
  std::vector<Span> rows, data;  // non-comment lines; data lines (after the header)
  for (const Span& l : ls) {
    const std::string s = trimmed(std::string_view(t).substr(l.begin, l.end - l.begin));
    if (s.empty() || s[0] == '#') continue;
    rows.push_back(l);
    if (rows.size() > 1) data.push_back(l);
  }
  if (rows.empty()) return std::nullopt;
  struct Field {
    std::size_t pos, len;
    int line;
  };
  auto fields = [&](const Span& l) {
    std::vector<Field> f;
    std::size_t b = l.begin;
    while (true) {
      std::size_t e = t.find(',', b);
      if (e == std::string::npos || e > l.end) e = l.end;
      f.push_back({b, e - b, l.line});
      if (e >= l.end) break;
      b = e + 1;
    }
    return f;
  };
  auto any_field = [&](const std::vector<Span>& from) -> std::optional<Field> {
    if (from.empty()) return std::nullopt;
    const auto f = fields(from[rng.below(from.size())]);
    return f[rng.below(f.size())];
  };
  auto replace = [&](const Field& f, const std::string& with) -> std::optional<Mutation> {
    Mutation m{k, t,
               std::string(kind_name(k)) + " at " + place(t, f.line) + " field `" +
                   excerpt(t.substr(f.pos, f.len), 20) + "`"};
    m.text.replace(f.pos, f.len, with);
    return m;
  };
  switch (k) {
    case Kind::delete_line:
    case Kind::duplicate_line: {
      const Span& l = rows[rng.below(rows.size())];
      Mutation m{k, t, std::string(kind_name(k)) + " " + place(t, l.line)};
      const std::size_t end = std::min(l.end + 1, t.size());
      if (k == Kind::delete_line)
        m.text.erase(l.begin, end - l.begin);
      else
        m.text.insert(end, t.substr(l.begin, end - l.begin) + (l.end == t.size() ? "\n" : ""));
      return m;
    }
    case Kind::number_to_string:
      if (auto f = any_field(data)) return replace(*f, "abc");
      return std::nullopt;
    case Kind::string_to_number:
      if (auto f = any_field({rows[0]})) return replace(*f, "42");
      return std::nullopt;
    case Kind::array_to_scalar: {  // a row cut to its first field
      if (data.empty()) return std::nullopt;
      const auto f = fields(data[rng.below(data.size())]);
      Mutation m{k, t,
                 std::string(kind_name(k)) + " (row cut to one field) " + place(t, f[0].line)};
      m.text.erase(f[0].pos + f[0].len, f.back().pos + f.back().len - f[0].pos - f[0].len);
      return m;
    }
    case Kind::nan:
    case Kind::inf:
    case Kind::neg_inf:
    case Kind::big:
    case Kind::neg_big:
    case Kind::zero: {
      static const std::map<Kind, std::string> v = {{Kind::nan, "nan"},        {Kind::inf, "inf"},
                                                    {Kind::neg_inf, "-inf"},   {Kind::big, "1e308"},
                                                    {Kind::neg_big, "-1e308"}, {Kind::zero, "0"}};
      if (auto f = any_field(data)) return replace(*f, v.at(k));
      return std::nullopt;
    }
    case Kind::negated:
      if (auto f = any_field(data)) {
        std::string s = t.substr(f->pos, f->len);
        s = !s.empty() && s[0] == '-' ? s.substr(1) : "-" + s;
        return replace(*f, s);
      }
      return std::nullopt;
    case Kind::nul_in_name:
    case Kind::slash_in_name:
      if (auto f = any_field({rows[0]})) {
        std::string s = t.substr(f->pos, f->len);
        s.insert(rng.below(s.size() + 1),
                 k == Kind::nul_in_name ? std::string(1, '\0') : std::string("/"));
        return replace(*f, s);
      }
      return std::nullopt;
    case Kind::long_string:  // a 100,000-digit number
      if (auto f = any_field(data)) return replace(*f, "1" + std::string(100000, '0'));
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

// ---- sources and commands --------------------------------------------------------------------

struct Command {
  std::string name;
  std::function<std::vector<std::string>(const std::string& out)> args;  // out: empty folder
};

struct Source {
  std::string label;  // e.g. aircraft/helo_10t.toml
  bool csv = false;
  std::string text;                    // unmutated
  std::string path;                    // where the mutated text is written
  std::vector<std::string> referrers;  // files in the set-up that refer to `path`
  std::vector<Command> commands;
};

std::string read_config(const std::string& rel) { return slurp(source_path(rel)); }

// Replaces the value of every `key = ...` line (at line start) of `t`.
std::string set_key(std::string t, const std::string& key, const std::string& value) {
  const std::regex re("(^|\n)" + key + " = [^\n]*");
  EXPECT_TRUE(std::regex_search(t, re)) << key;
  return std::regex_replace(t, re, "$1" + key + " = " + value);
}

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

// A case file of the configs, 2 s after a 1 s ramp, on the given aircraft and ship.
std::string short_case(const std::string& rel, const std::string& aircraft,
                       const std::string& ship) {
  std::string t = read_config(rel);
  t = set_key(t, "aircraft", in_quotes(aircraft));
  t = set_key(t, "ship", in_quotes(ship));
  t = set_key(t, "duration_s", "2.0");
  return set_key(t, "ramp_s", "1.0");
}

// configs/quickstart.toml on the given aircraft and ship.
std::string quickstart_on(const std::string& aircraft, const std::string& ship) {
  std::string t = read_config("configs/quickstart.toml");
  t = set_key(t, "aircraft", in_quotes(aircraft));
  return set_key(t, "ship", in_quotes(ship));
}

const std::string kHelo = source_path("configs/aircraft/helo_10t.toml");
const std::string kFrigate = source_path("configs/ships/frigate_3200t.toml");

Command plan_cmd(const std::string& campaign) {
  return {"plan", [campaign](const std::string& out) {
            return std::vector<std::string>{"plan", campaign, "--no-calibrate", "--list",
                                            out + "/cases.csv"};
          }};
}
Command simulate_cmd(const std::string& cas) {
  return {"simulate", [cas](const std::string& out) {
            return std::vector<std::string>{"simulate", cas, "--out", out + "/series.csv"};
          }};
}
Command quasistatic_cmd(const std::string& cas) {
  return {"quasistatic", [cas](const std::string& out) {
            return std::vector<std::string>{"quasistatic", cas, "--out", out + "/margins.csv"};
          }};
}

std::vector<Source> sources(const std::string& dir, const std::string& finished_campaign) {
  std::vector<Source> out;
  auto folder = [&](const std::string& label) {
    std::string f = label;
    std::replace(f.begin(), f.end(), '/', '_');
    fs::create_directories(dir + "/" + f);
    return dir + "/" + f;
  };
  auto sorted = [](const std::string& rel) {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(source_path(rel)))
      if (e.path().extension() == ".toml") v.push_back(rel + "/" + e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  };
  for (const std::string& rel : sorted("configs/aircraft")) {
    Source s;
    s.label = rel.substr(8);
    s.text = read_config(rel);
    const std::string d = folder(s.label);
    s.path = d + "/" + fs::path(rel).filename().string();
    // The case of the configs that flies this aircraft (the probe case for the helicopter).
    const std::string cas_rel = rel.find("uav") != std::string::npos
                                    ? "configs/cases/uav_grid_ss4.toml"
                                    : "configs/cases/ss5_probe.toml";
    write_text(d + "/case.toml", short_case(cas_rel, s.path, kFrigate));
    write_text(d + "/campaign.toml", quickstart_on(s.path, kFrigate));
    s.referrers = {d + "/case.toml", d + "/campaign.toml"};
    s.commands = {plan_cmd(d + "/campaign.toml"), simulate_cmd(d + "/case.toml"),
                  quasistatic_cmd(d + "/case.toml")};
    out.push_back(s);
  }
  for (const std::string& rel : sorted("configs/ships")) {
    Source s;
    s.label = rel.substr(8);
    s.text = read_config(rel);
    const std::string d = folder(s.label);
    s.path = d + "/" + fs::path(rel).filename().string();
    write_text(d + "/case.toml", short_case("configs/cases/ss5_probe.toml", kHelo, s.path));
    write_text(d + "/campaign.toml", quickstart_on(kHelo, s.path));
    s.referrers = {d + "/case.toml", d + "/campaign.toml"};
    s.commands = {plan_cmd(d + "/campaign.toml"), simulate_cmd(d + "/case.toml"),
                  quasistatic_cmd(d + "/case.toml")};
    out.push_back(s);
  }
  for (const std::string& rel : sorted("configs/cases")) {
    Source s;
    s.label = rel.substr(8);
    const std::string air = rel.find("uav") != std::string::npos
                                ? source_path("configs/aircraft/uav_vtol_500kg.toml")
                                : kHelo;
    s.text = short_case(rel, air, kFrigate);
    const std::string d = folder(s.label);
    s.path = d + "/" + fs::path(rel).filename().string();
    s.commands = {simulate_cmd(s.path), quasistatic_cmd(s.path)};
    out.push_back(s);
  }
  {
    Source s;
    s.label = "post_quickstart.toml";
    s.text = read_config("configs/post_quickstart.toml");
    const std::string d = folder(s.label);
    s.path = d + "/post_quickstart.toml";
    s.commands = {{"post", [finished_campaign, p = s.path](const std::string& o) {
                     return std::vector<std::string>{"post", finished_campaign, "--config",
                                                     p,      "--out",           o};
                   }}};
    out.push_back(s);
  }
  {
    Source s;
    s.label = "rao/frigate_3200t.csv";
    s.csv = true;
    s.text = slurp(source_path("tests/fuzz/seeds/rao_csv/frigate_3200t.csv"));
    const std::string d = folder(s.label);
    s.path = d + "/frigate_3200t.csv";
    std::string ship = slurp(kFrigate);
    const std::string at = "roll_damping_ratio = 0.08\n";
    EXPECT_NE(ship.find(at), std::string::npos);
    ship.replace(ship.find(at), at.size(), at + "rao_file = " + in_quotes(s.path) + "\n");
    write_text(d + "/ship.toml", ship);
    write_text(d + "/case.toml",
               short_case("configs/cases/ss5_probe.toml", kHelo, d + "/ship.toml"));
    write_text(d + "/campaign.toml", quickstart_on(kHelo, d + "/ship.toml"));
    s.referrers = {d + "/ship.toml", d + "/case.toml", d + "/campaign.toml"};
    s.commands = {plan_cmd(d + "/campaign.toml"), simulate_cmd(d + "/case.toml")};
    out.push_back(s);
  }
  if (const char* only = std::getenv("DICAMP_MUTATION_ONLY"))
    std::erase_if(out, [only](const Source& s) { return s.label.find(only) == std::string::npos; });
  return out;
}

// ---- classification --------------------------------------------------------------------------

// The error text after "dicamp <command>: error: " (first line).
std::string message(const std::string& err) {
  std::string m = err.substr(0, err.find('\n'));
  static const std::regex prefix("^dicamp [a-z]+: (error: )?");
  return std::regex_replace(m, prefix, "", std::regex_constants::format_first_only);
}

bool starts_with_line(const std::string& msg, const std::string& file) {
  if (msg.compare(0, file.size() + 1, file + ":") != 0) return false;
  std::size_t i = file.size() + 1, j = i;
  while (j < msg.size() && std::isdigit(static_cast<unsigned char>(msg[j]))) ++j;
  return j > i && j < msg.size() && msg[j] == ':';
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> v;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    v.push_back(fs::relative(e.path(), dir).string());
  return v;
}

// "" when clean, else why not.
std::string unclean_because(const CmdRun& r, const Source& s, const std::string& out) {
  if (WIFSIGNALED(r.status)) return "crash (signal " + std::to_string(WTERMSIG(r.status)) + ")";
  const int code = WEXITSTATUS(r.status);
  if (code == 124) return "hang (over " + std::to_string(kTimeoutS) + " s)";
  if (code >= 128)
    return "crash (exit " + std::to_string(code) + ", signal " + std::to_string(code - 128) + ")";
  if (code == 0) return "";
  if (code != 2) return "exit " + std::to_string(code);
  const std::string msg = message(r.err);
  bool located = starts_with_line(msg, s.path);
  for (const std::string& ref : s.referrers)
    if (starts_with_line(msg, ref) && msg.find(s.path) != std::string::npos) located = true;
  if (!located) return "exit 2 without " + fs::path(s.path).filename().string() + ":<line>:";
  if (const auto written = files_in(out); !written.empty())
    return "exit 2 but wrote " + written.front();
  return "";
}

struct Unclean {
  std::string mutation, command, why, msg;
};

struct Tally {
  int total = 0, clean = 0, exit0 = 0;
  std::vector<Unclean> bad;
  std::vector<std::string> accepted_extremes;  // 1e308 / -1e308 that ran (exit 0)
};

}  // namespace

TEST(MutationsLong, EveryMutationOfEveryInputIsCleanlyRejectedOrHarmless) {
  const std::string dir = scratch_dir("mutations_long");
  std::uint64_t seed = 20261216;
  if (const char* s = std::getenv("DICAMP_MUTATION_SEED")) seed = std::strtoull(s, nullptr, 10);
  int per_file = kSanitized ? 30 : 100;
  if (const char* n = std::getenv("DICAMP_MUTATIONS")) per_file = std::atoi(n);
  std::cout << "mutation seed " << seed << " (DICAMP_MUTATION_SEED=" << seed << " replays it), "
            << per_file << " mutations per file\n";
  RecordProperty("mutation_seed", std::to_string(seed));

  // The finished campaign post reads: configs/quickstart.toml run once, then copied.
  const auto t_qs = Clock::now();
  const CmdRun qs = run_cli(
      {"run", source_path("configs/quickstart.toml"), "--out", dir + "/quickstart_run", "-j", "1"},
      dir);
  ASSERT_TRUE(WIFEXITED(qs.status) && WEXITSTATUS(qs.status) == 0) << qs.out << qs.err;
  fs::copy(dir + "/quickstart_run", dir + "/quickstart", fs::copy_options::recursive);
  std::cout << "quick-start campaign for post: "
            << std::chrono::duration<double>(Clock::now() - t_qs).count() << " s\n";

  const std::vector<Source> all = sources(dir, dir + "/quickstart");
  ASSERT_FALSE(HasFailure());
  const std::string out = dir + "/out";
  auto fresh_out = [&] {
    fs::remove_all(out);
    fs::create_directories(out);
  };

  // Every command must accept the unmutated file: otherwise every mutation would "fail".
  for (const Source& s : all) {
    write_text(s.path, s.text);
    for (const Command& c : s.commands) {
      fresh_out();
      const CmdRun r = run_cli(c.args(out), dir);
      ASSERT_TRUE(WIFEXITED(r.status) && WEXITSTATUS(r.status) == 0)
          << s.label << " unmutated, " << c.name << ": " << r.err;
    }
  }

  const auto t0 = Clock::now();
  std::map<std::string, Tally> tallies;
  std::map<std::string, std::pair<int, int>> by_kind;  // kind -> (clean, total)
  double slowest = 0;
  std::string slowest_what;
  for (const Source& s : all) {
    Tally& tally = tallies[s.label];
    std::uint64_t h = 0xcbf29ce484222325ULL;  // per-file stream: adding a file changes no other
    for (unsigned char c : s.label) h = (h ^ c) * 0x100000001b3ULL;
    Rng rng{dicamp::core::SplitMix64(seed ^ h)};
    const int offset = static_cast<int>(rng.below(kKinds));
    for (int i = 0; i < per_file; ++i) {
      std::optional<Mutation> m;
      for (int k = 0; k < kKinds && !m; ++k) {  // the next kind that has a place in the file
        const Kind kind = static_cast<Kind>((i + offset + k) % kKinds);
        m = s.csv ? csv_mutation(kind, s.text, rng) : toml_mutation(kind, s.text, rng);
      }
      ASSERT_TRUE(m);
      {
        std::ofstream f(s.path, std::ios::binary | std::ios::trunc);
        f << m->text;
      }
      for (const Command& c : s.commands) {
        fresh_out();
        const CmdRun r = run_cli(c.args(out), dir);
        const std::string why = unclean_because(r, s, out);
        ++tally.total;
        auto& bk = by_kind[kind_name(m->kind)];
        ++bk.second;
        if (r.wall_s > slowest) {
          slowest = r.wall_s;
          slowest_what = s.label + " " + m->what + ", " + c.name;
        }
        if (why.empty()) {
          ++tally.clean;
          ++bk.first;
          if (WEXITSTATUS(r.status) == 0) {
            ++tally.exit0;
            if (m->kind == Kind::big || m->kind == Kind::neg_big)
              tally.accepted_extremes.push_back(m->what + " (" + c.name + ")");
          }
        } else {
          // The mutated file is kept beside the log, to replay the command on it.
          const std::string kept = dir + "/unclean_" + std::to_string(tally.bad.size()) + "_" +
                                   fs::path(s.path).filename().string();
          write_text(kept, m->text);
          tally.bad.push_back(
              {m->what + " (kept as " + kept + ")", c.name, why, excerpt(message(r.err), 240)});
        }
      }
    }
  }

  int total = 0, clean = 0;
  std::ostringstream table;
  table << "\nmutation study (seed " << seed << ", " << per_file << " mutations per file)\n";
  table << "source file                       runs  clean  exit 0  unclean\n";
  for (const Source& s : all) {
    const Tally& t = tallies[s.label];
    char row[160];
    std::snprintf(row, sizeof row, "%-32s %5d  %5d  %6d  %7zu\n", s.label.c_str(), t.total, t.clean,
                  t.exit0, t.bad.size());
    table << row;
    total += t.total;
    clean += t.clean;
  }
  table << "\nper mutation kind (clean / runs):\n";
  for (const auto& [k, v] : by_kind)
    table << "  " << k << ": " << v.first << " / " << v.second << "\n";
  for (const Source& s : all) {
    const Tally& t = tallies[s.label];
    for (const std::string& a : t.accepted_extremes)
      table << "accepted (exit 0): " << s.label << ": " << a << "\n";
    for (const Unclean& u : t.bad)
      table << "UNCLEAN " << s.label << ": " << u.mutation << ", " << u.command << ": " << u.why
            << "\n    " << u.msg << "\n";
  }
  table << "slowest run: " << slowest << " s (" << slowest_what << ")\n";
  table << "mutation study: " << clean << " / " << total << " clean ("
        << std::chrono::duration<double>(Clock::now() - t0).count() << " s)\n";
  std::cout << table.str();
  RecordProperty("clean", clean);
  RecordProperty("total", total);
  EXPECT_EQ(clean, total) << "unclean outcomes: see the table above";
}
