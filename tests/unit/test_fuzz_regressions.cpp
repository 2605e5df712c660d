// Every input the fuzz targets (tests/fuzz, README "Fuzzing") crashed on, and every seed, run
// through the same loader in the normal build: each must load or be rejected with an InputError
// (a result file: or a RunError naming it, as post reports a damaged result with exit 1).
//
//   tests/fuzz/regressions/<target>/<name>          a minimised crashing input
//   tests/fuzz/regressions/<target>/<name>.expect   optional: a substring the error must
//                                                   contain (file:line: key), for bugs whose
//                                                   unfixed form does not crash without a
//                                                   sanitizer (garbage loaded, UB)
//   tests/fuzz/seeds/<target>/ and the configs/test data listed in fuzz_support.hpp
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <ostream>
#include <typeinfo>

#include "tests/fuzz/fuzz_support.hpp"

namespace fs = std::filesystem;
using namespace dicamp::fuzz;

namespace dicamp::fuzz {
void PrintTo(const TargetInfo& t, std::ostream* os) { *os << t.name; }  // gtest's messages
}  // namespace dicamp::fuzz

namespace {

const fs::path kSource(DICAMP_SOURCE_DIR);

std::string read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Inputs of one kind for a target, sorted: regular files, without the .expect sidecars.
std::vector<fs::path> files_in(const fs::path& dir, const std::string& extension = "") {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().extension() == ".expect") continue;
    if (!extension.empty() && e.path().extension() != extension) continue;
    out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The seeds, and whether each is valid input (the reference configs and tests/fuzz/seeds are,
// tests/system/data/bad_* are not): a valid seed must load, which also checks the workspace.
std::vector<std::pair<fs::path, bool>> seeds(Target t) {
  std::vector<std::pair<fs::path, bool>> out;
  for (auto& f : files_in(kSource / "tests/fuzz/seeds" / info(t).name)) out.emplace_back(f, true);
  for (const std::string& s : extra_seeds(t)) {
    const fs::path p = kSource / s;
    const bool valid = s.find("/bad_") == std::string::npos;
    if (fs::is_directory(p)) {
      for (auto& f : files_in(p, ".toml")) out.emplace_back(f, valid);
    } else {
      out.emplace_back(p, valid);
    }
  }
  return out;
}

// Loads `input` as target `t` would; returns "" on success or InputError (checking `expect`;
// with must_load, an InputError fails too), else a description of the failure.
std::string check(Target t, const Workspace& ws, const fs::path& input, const std::string& expect,
                  bool must_load = false) {
  const std::string bytes = read_bytes(input);
  const std::string path =
      ws.write(t, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  try {
    load(t, ws, path);
  } catch (const dicamp::InputError& e) {
    if (must_load) return std::string("a valid input, rejected: ") + e.what();
    if (expect.empty() || std::string(e.what()).find(expect) != std::string::npos) return {};
    return std::string("InputError without '") + expect + "': " + e.what();
  } catch (const dicamp::RunError& e) {
    // A damaged result file is a run-time failure (exit 1), not bad input: it must name the file.
    const std::string what = e.what(), name = fs::path(info(t).file_name).stem().string();
    if (must_load) return std::string("a valid input, failed: ") + what;
    if (what.find(name) == std::string::npos) return "RunError not naming " + name + ": " + what;
    if (expect.empty() || what.find(expect) != std::string::npos) return {};
    return std::string("RunError without '") + expect + "': " + what;
  } catch (const std::exception& e) {
    return std::string("uncaught ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "uncaught exception of a non-std type";
  }
  if (!expect.empty()) return "loaded, but an InputError containing '" + expect + "' was expected";
  return {};
}

std::string expectation(const fs::path& input) {
  fs::path e = input;
  e += ".expect";
  if (!fs::exists(e)) return {};
  std::string s = read_bytes(e);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

class FuzzRegressions : public ::testing::TestWithParam<TargetInfo> {};

TEST_P(FuzzRegressions, CrashInputsLoadOrThrowInputError) {
  const Target t = GetParam().target;
  const Workspace ws(DICAMP_SOURCE_DIR);
  for (const fs::path& f : files_in(kSource / "tests/fuzz/regressions" / info(t).name)) {
    SCOPED_TRACE(f.string());
    EXPECT_EQ(check(t, ws, f, expectation(f)), "");
  }
}

TEST_P(FuzzRegressions, SeedsLoadOrThrowInputError) {
  const Target t = GetParam().target;
  const Workspace ws(DICAMP_SOURCE_DIR);
  const auto inputs = seeds(t);
  EXPECT_FALSE(inputs.empty());
  for (const auto& [f, valid] : inputs) {
    SCOPED_TRACE(f.string());
    EXPECT_EQ(check(t, ws, f, "", valid), "");
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegressions, ::testing::ValuesIn(kTargets),
                         [](const ::testing::TestParamInfo<TargetInfo>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
