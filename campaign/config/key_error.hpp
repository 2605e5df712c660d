// The TOML reader's error at one key (toml_reader.hpp): an InputError whose text is
//   file:line: key[element] = value: rule      (or "file:line: key: rule" for an absent value)
// and whose parts stay fields, so that a caller that read generated text (the planner reads
// each combination's case from memory) moves the error to the line that produced the value by
// the file and key it names, without parsing the message.
#pragma once

#include <string>
#include <string_view>
#include <utility>

#include "core/error.hpp"

namespace dicamp::campaign {

// A TOML key as it appears in a dotted path of the reader's messages: bare where it can be
// ("heading_deg"), quoted otherwise ("\"a: b\"").
std::string toml_key_text(std::string_view key);

// "[2]" after a key that names an array, "" for -1 (no element).
inline std::string element_text(int element) {
  if (element < 0) return {};
  std::string s(1, '[');  // (built stepwise: GCC 12 warns falsely on "[" + std::to_string(i))
  s.append(std::to_string(element)).push_back(']');
  return s;
}

class KeyError : public InputError {
 public:
  // `detail` follows the key in the message: " = value: rule" or ": rule".
  KeyError(std::string file, int line, std::string key, int element, std::string detail)
      : InputError(file + ":" + std::to_string(line) + ": " + key + element_text(element) + detail),
        file_(std::move(file)),
        line_(line),
        key_(std::move(key)),
        element_(element),
        detail_(std::move(detail)) {}

  const std::string& file() const { return file_; }  // the path (or virtual path) read
  int line() const { return line_; }
  const std::string& key() const { return key_; }  // dotted, "gear.stations[1].x_m"
  int element() const { return element_; }         // index into the key's array, or -1
  const std::string& detail() const { return detail_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  int element_;
  std::string detail_;
};

}  // namespace dicamp::campaign
