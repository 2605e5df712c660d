// The libFuzzer side of fuzz_support.hpp: one input -> one file in this process's workspace ->
// the real loader. InputError and RunError are the loaders' documented answers to bad input;
// any other exception is reported with its type and message and aborts, so that libFuzzer
// records it as a crash (as it does for sanitizer reports and signals).
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <typeinfo>

#include "tests/fuzz/fuzz_support.hpp"

namespace dicamp::fuzz {

inline void fuzz_init() {
  // `dicamp rainflow` prints its cycle table: keep stdout quiet (libFuzzer reports on stderr).
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) {
    std::fflush(stdout);
    ::dup2(null, STDOUT_FILENO);
    ::close(null);
  }
}

inline void fuzz_one(Target t, const std::uint8_t* data, std::size_t size) {
  static const Workspace ws(DICAMP_SOURCE_DIR);
  const std::string path = ws.write(t, data, size);
  try {
    load(t, ws, path);
  } catch (const dicamp::InputError&) {
  } catch (const dicamp::RunError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nfuzz_%s: uncaught %s: %s\n", info(t).name, typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "\nfuzz_%s: uncaught exception of a non-std type\n", info(t).name);
    std::abort();
  }
}

}  // namespace dicamp::fuzz

// One target per file: DICAMP_FUZZ_TARGET(campaign) defines libFuzzer's entry points.
#define DICAMP_FUZZ_TARGET(target)                                                    \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {                                \
    dicamp::fuzz::fuzz_init();                                                        \
    return 0;                                                                         \
  }                                                                                   \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    dicamp::fuzz::fuzz_one(dicamp::fuzz::Target::target, data, size);                 \
    return 0;                                                                         \
  }
