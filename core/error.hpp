// Error types shared by all layers. Messages are complete sentences for the user:
// "file:line: key = value: rule" for input errors (STYLE.md 8).
#pragma once

#include <stdexcept>
#include <string>

namespace dicamp {

// Bad user input: the CLI maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure while running valid input (I/O, numerics): exit code 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dicamp
