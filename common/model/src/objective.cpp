#include "vantage/model/objective.hpp"

#include "vantage/model/name_lookup.hpp"

namespace vantage {

const char* to_string(ObjectiveKind kind) { return objective_traits(kind).name; }

Expected<ObjectiveKind> parse_objective(std::string_view text) {
  for (const ObjectiveTraits& row : kObjectives)
    if (text == row.name) return row.kind;
  return unknown_name(objective_names(", ", " or "), text);
}

std::string objective_names(std::string_view separator) {
  return objective_names(separator, separator);
}

std::string objective_names(std::string_view separator, std::string_view last_separator) {
  std::string out;
  for (std::size_t i = 0; i < kObjectives.size(); ++i) {
    if (i > 0) out += i + 1 == kObjectives.size() ? last_separator : separator;
    out += kObjectives[i].name;
  }
  return out;
}

}  // namespace vantage
