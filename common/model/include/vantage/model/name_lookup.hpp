#pragma once
// Lookups of names in closed sets (modes, methods, objectives, layouts): an unknown name is
// refused as a value saying which names there are; the caller puts the key or flag it came
// from before it (docs/architecture.md, "The error rule").

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "vantage/model/status.hpp"

namespace vantage {

/// invalid_input "expected <names>, got '<text>'" (`names`: "a, b or c").
[[nodiscard]] inline Status unknown_name(std::string_view names, std::string_view text) {
  return Status::invalid_input("expected " + std::string(names) + ", got '" + std::string(text) +
                               "'");
}

template <class T>
struct NamedValue {
  std::string_view name;
  T value;
};

/// The value named `text` (exactly, case and all), else unknown_name with every name.
template <class T, std::size_t N>
[[nodiscard]] Expected<T> lookup_name(std::string_view text,
                                      const std::array<NamedValue<T>, N>& names) {
  for (const NamedValue<T>& entry : names)
    if (text == entry.name) return entry.value;
  std::string all;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) all += i + 1 == N ? " or " : ", ";
    all += names[i].name;
  }
  return unknown_name(all, text);
}

}  // namespace vantage
