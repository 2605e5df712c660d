// Lookups on the {name, enum} tables that give each enum its one spelling (STYLE.md 3): parsing,
// printing and the "valid values are ..." list all read the same table.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace dicamp::core {

template <class Enum, std::size_t N>
using NameTable = std::array<std::pair<std::string_view, Enum>, N>;

template <class Enum, std::size_t N>
constexpr std::optional<Enum> find_by_name(const NameTable<Enum, N>& table, std::string_view name) {
  for (const auto& [text, value] : table) {
    if (text == name) return value;
  }
  return std::nullopt;
}

template <class Enum, std::size_t N>
constexpr std::string_view name_of(const NameTable<Enum, N>& table, Enum value) {
  for (const auto& [text, v] : table) {
    if (v == value) return text;
  }
  return "unknown";
}

// "a, b, c"
template <class Enum, std::size_t N>
std::string joined_names(const NameTable<Enum, N>& table) {
  std::string out;
  for (const auto& entry : table) {
    if (!out.empty()) out += ", ";
    out += entry.first;
  }
  return out;
}

}  // namespace dicamp::core
