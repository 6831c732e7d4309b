#include "vantage/model/objective.hpp"

namespace vantage {

const char* to_string(ObjectiveKind kind) { return objective_traits(kind).name; }

bool parse_objective(const std::string& text, ObjectiveKind& out) {
  for (const ObjectiveTraits& row : kObjectives) {
    if (text == row.name) {
      out = row.kind;
      return true;
    }
  }
  return false;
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
