// Runs the dicamp executable for system tests and captures exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace dicamp::test {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// `args` is appended to the executable path as-is (shell syntax, quote as needed).
// `prefix` goes before the executable (e.g. "env VAR=value").
inline CliResult run_dicamp(const std::string& args, const std::string& workdir = DICAMP_TEST_TMP,
                            const std::string& prefix = "") {
  static int counter = 0;
  const std::string base = std::string(DICAMP_TEST_TMP) + "/cli_" + std::to_string(::getpid()) +
                           "_" + std::to_string(counter++);
  const std::string cmd = "cd '" + workdir + "' && " + prefix + (prefix.empty() ? "" : " ") + "'" +
                          std::string(DICAMP_EXE) + "' " + args + " >'" + base + ".out' 2>'" +
                          base + ".err'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::filesystem::remove(base + ".out");
  std::filesystem::remove(base + ".err");
  return r;
}

inline std::string scratch_dir(const std::string& name) {
  const std::string d = std::string(DICAMP_TEST_TMP) + "/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace dicamp::test
