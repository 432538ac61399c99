#pragma once
// The text of an enumeration's values, written once as a table that both
// directions read: to_string(value) and the parse of a name, whose error
// lists the known names (so a new value cannot be printable but not
// parsable, or the other way round).
#include <span>
#include <string>
#include <string_view>

#include "hybrid/errors.hpp"

namespace hybrid {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

template <class E>
constexpr std::string_view name_of(std::span<const EnumName<E>> table, E value) {
  for (const auto& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

// Throws InvalidArgument("unknown <what> '<name>' (known: a, b, ...)").
template <class E>
E value_of(std::span<const EnumName<E>> table, std::string_view name, std::string_view what) {
  std::string known;
  for (const auto& entry : table) {
    if (entry.name == name) return entry.value;
    known += (known.empty() ? "" : ", ") + std::string(entry.name);
  }
  throw InvalidArgument("unknown " + std::string(what) + " '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace hybrid
