// One name table per enumeration a person types (scene `format`, `view`, `compression`,
// `material_override`, `timing`, ...): the JSON reader, the command line and the writers all parse and
// print through it, so a spelling exists in one place.
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gt {

template <class E>
struct NameEntry {
  std::string_view name;
  E value;
};

template <class E, std::size_t N>
using NameTable = std::array<NameEntry<E>, N>;

template <class E, std::size_t N>
constexpr std::optional<E> parse_name(const NameTable<E, N>& table, std::string_view name) {
  for (const auto& e : table)
    if (e.name == name) return e.value;
  return std::nullopt;
}

// The first name of `value` (a table may list aliases after it).
template <class E, std::size_t N>
constexpr std::string_view name_of(const NameTable<E, N>& table, E value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  return "?";
}

// "\"a\", \"b\" or \"c\"" for messages.
template <class E, std::size_t N>
std::string names_list(const NameTable<E, N>& table) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) s += i + 1 == N ? " or " : ", ";
    s += "\"" + std::string(table[i].name) + "\"";
  }
  return s;
}

// For CLI11 (CLI::IsMember / CLI::CheckedTransformer).
template <class E, std::size_t N>
std::vector<std::string> names(const NameTable<E, N>& table) {
  std::vector<std::string> v;
  for (const auto& e : table) v.emplace_back(e.name);
  return v;
}
template <class E, std::size_t N>
std::map<std::string, E> name_map(const NameTable<E, N>& table) {
  std::map<std::string, E> m;
  for (const auto& e : table) m.emplace(std::string(e.name), e.value);
  return m;
}

}  // namespace gt
