// Names of enum values, from one table per enum: value -> name (for logs and messages), name ->
// value (for parsing), and the list of names (for command-line choices and errors).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mbot {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

template <class E, size_t N>
const char* name_of(E v, const EnumName<E> (&table)[N]) {
  for (const auto& e : table)
    if (e.value == v) return e.name;
  return "?";
}

template <class E, size_t N>
std::optional<E> value_of(std::string_view name, const EnumName<E> (&table)[N]) {
  for (const auto& e : table)
    if (name == e.name) return e.value;
  return std::nullopt;
}

template <class E, size_t N>
std::vector<std::string> names_of(const EnumName<E> (&table)[N]) {
  std::vector<std::string> out;
  for (const auto& e : table) out.push_back(e.name);
  return out;
}

}  // namespace mbot
