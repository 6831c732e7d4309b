#pragma once
// What the scenario reader (scenario_reader.cpp) and the semantic checker
// (scenario_checker.cpp) report: a problem at a key path and a line (docs/scenario.md).

#include <string>
#include <vector>

#include "vantage/model/types.hpp"
#include "vantage/protocol/validate.hpp"  // printable_id

namespace vantage::scenario_detail {

struct Problem {
  std::string key;      ///< key path, "" for whole-file problems
  int line = 0;         ///< 1-based; 0 = unknown
  std::string message;  ///< what is wrong
};

inline bool is_control(char c) {
  const auto byte = static_cast<unsigned char>(c);
  return byte < 0x20 || byte == 0x7f;
}

/// `text` fit for a message: control characters as '?', cut after kMaxIdLength bytes
/// (the one printable form of ids, vantage/protocol/validate.hpp).
inline std::string shown(const std::string& text) {
  return text.empty() ? text : printable_id(text);
}

inline std::string element_key(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

/// What a refused scenario says: "invalid scenario <file>:", then one problem a line, each
/// indented by two spaces (ScenarioError reads them back from it).
inline std::string invalid_scenario_message(const std::string& file,
                                            const std::vector<std::string>& problems) {
  std::string out = "invalid scenario " + file + ":";
  for (const std::string& p : problems) out += "\n  " + p;
  return out;
}

/// The value constraints of a filled scenario (finite, > 0, unique ids, positive-definite
/// information, the bounds of scenario_bounds), appended to `out`: the one check of
/// load_scenario and validate_scenario, so the two never disagree.
void check_semantics(const Scenario& s, std::vector<Problem>& out);

}  // namespace vantage::scenario_detail
