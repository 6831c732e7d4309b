// Mutation test of the scenario loader: thousands of broken variants of the shipped default
// scenario (YAML and JSON), from a fixed seed, each loaded in process. Whatever the input:
//   * no crash and no exception other than ScenarioError (std::bad_alloc, a yaml-cpp
//     exception, std::out_of_range, ... would each be a bug);
//   * no hang: a watchdog aborts with the offending input if one file takes longer than
//     kHangSeconds (a bound on a hang, not a performance threshold: a file takes
//     microseconds);
//   * an accepted file is a valid scenario (validate_scenario finds nothing);
//   * every refusal names the file and, per problem, either the line and the key
//     ("<file>:<line>: <key>: <what>"), or the line of a YAML syntax error, or is one of the
//     whole-file problems (empty, several documents, too large); and no message carries a
//     control character (they go to terminals and logs).
// The mutations: delete / duplicate / swap / move lines, re-indent, typo in a key, a value
// replaced by an extreme or ill-typed one (NaN and infinity spellings, huge and tiny
// numbers, out-of-range integers, quoted numbers, booleans, nulls, maps, sequences, anchors,
// aliases and tags, long ids, ids with control characters), deep nesting, truncation, and
// random byte flips; 1 to 3 of them per variant.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <typeinfo>
#include <utility>
#include <vector>

#include "vantage/io/scenario.hpp"

namespace vantage {
namespace {

constexpr int kYamlMutants = 1500;
constexpr int kJsonMutants = 500;
constexpr double kHangSeconds = 10.0;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

/// SplitMix64: the same sequence on every platform and standard library (unlike the
/// std:: distributions), so a failing mutant number names the same input everywhere.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, n), n > 0 (the modulo bias is irrelevant here).
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  template <typename T>
  const T& pick(const std::vector<T>& items) {
    return items[below(items.size())];
  }

 private:
  std::uint64_t state_;
};

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += line + "\n";
  return out;
}

/// Values that stress a scalar slot: every type confusion and extreme the loader must
/// refuse (or, for a few, accept) cleanly.
const std::vector<std::string>& nasty_values() {
  static const std::vector<std::string> values = {
      "",
      "~",
      "null",
      "true",
      "no",
      ".nan",
      ".NaN",
      "NaN",
      "nan",
      "-.inf",
      ".inf",
      "Infinity",
      "-Infinity",
      "inf",
      "1e999",
      "-1e999",
      "1e-999",
      "1e308",
      "-1e308",
      "1e-300",
      "4.9e-324",
      "1e-320",
      "0",
      "-0",
      "0.0",
      "-1",
      "1",
      "2",
      "3",
      "4",
      "64",
      "65",
      "100",
      "101",
      "102",
      "129",
      "130",
      "1000",
      "1001",
      "1000000",
      "1000001",
      "2147483647",
      "2147483648",
      "-2147483649",
      "9223372036854775808",
      "18446744073709551615",
      "18446744073709551616",
      "99999999999999999999999",
      "0x1A",
      "0o17",
      "1_000",
      "+.5",
      ".5e3",
      "1e3",
      "3.0",
      "1.",
      "\"1.0\"",
      "'2'",
      "\"\"",
      "[]",
      "[1, 2]",
      "[1, 2, 3]",
      "[1, 2, 3, 4]",
      "[[1, 2], [3, 4]]",
      "[[1e308, 0], [0, 1e308]]",
      "[[1, 0], [0, 1e-310]]",
      "[.nan, 1]",
      "{}",
      "{a: 1}",
      "abc",
      "centralised",
      "decentralised",
      "eets+sqp",
      "logdet",
      "trace_cov",
      "min_eig",
      "\"r1\\nx\"",
      "\"\\t\"",
      "\"\\x01\\x7f\"",
      "\"\\0\"",
      "&anchor 5",
      "*anchor",
      "*nowhere",
      "!!binary aGVsbG8=",
      "!!str 5",
      "!!int 5",
      "!!float .inf",
      "!custom 1",
      "|\n  block",
      ">\n  folded",
      "- item",
      "? complex",
      "@reserved",
      "`tick",
      "%percent",
      "'unterminated",
      "\"unterminated",
      "[unclosed",
      "{unclosed",
      "a: b: c",
      "#comment",
      "1 # trailing",
      std::string(100, 'x'),
      std::string(5000, 'y'),
      "\"" + std::string(65, 'r') + "\"",
  };
  return values;
}

/// Index of the first ": " of a "key: value" line, or npos.
std::size_t value_start(const std::string& line) {
  const std::size_t colon = line.find(": ");
  return colon == std::string::npos ? colon : colon + 2;
}

std::string mutate_once(const std::string& text, Random& rng) {
  std::vector<std::string> lines = split_lines(text);
  if (lines.empty()) lines.push_back("");
  const std::size_t at = rng.below(lines.size());
  switch (rng.below(12)) {
    case 0:  // delete a line (a missing key, a broken block)
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(at));
      break;
    case 1:  // duplicate a line (a duplicate key or list entry)
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), lines[at]);
      break;
    case 2: {  // swap two lines
      std::swap(lines[at], lines[rng.below(lines.size())]);
      break;
    }
    case 3: {  // move a line elsewhere
      const std::string moved = lines[at];
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(at));
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(rng.below(lines.size() + 1)), moved);
      break;
    }
    case 4: {  // re-indent
      const std::size_t indent = lines[at].find_first_not_of(' ');
      if (rng.below(2) == 0 || indent == 0 || indent == std::string::npos) {
        lines[at].insert(0, std::string(1 + rng.below(4), ' '));
      } else {
        lines[at].erase(0, std::min(indent, 1 + rng.below(4)));
      }
      break;
    }
    case 5: {  // typo in a key
      const std::size_t colon = lines[at].find(':');
      if (colon != std::string::npos && colon > 0) {
        lines[at][rng.below(colon)] = static_cast<char>('a' + rng.below(26));
      }
      break;
    }
    case 6:
    case 7:
    case 8: {  // replace a value (the most telling mutation: three weights)
      const std::size_t start = value_start(lines[at]);
      if (start != std::string::npos)
        lines[at] = lines[at].substr(0, start) + rng.pick(nasty_values());
      break;
    }
    case 9: {  // deep nesting in a value
      const std::size_t start = value_start(lines[at]);
      const std::size_t depth = 1 + rng.below(20000);
      if (start != std::string::npos) {
        lines[at] = lines[at].substr(0, start) + std::string(depth, '[') + "1" +
                    std::string(rng.below(2) == 0 ? depth : 0, ']');
      }
      break;
    }
    case 10: {  // truncate anywhere
      const std::string joined = join_lines(lines);
      return joined.substr(0, rng.below(joined.size() + 1));
    }
    default: {  // flip 1..8 random bytes to anything, NUL and 0xff included
      std::string joined = join_lines(lines);
      if (joined.empty()) return joined;
      const std::size_t flips = 1 + rng.below(8);
      for (std::size_t i = 0; i < flips; ++i) {
        joined[rng.below(joined.size())] = static_cast<char>(rng.below(256));
      }
      return joined;
    }
  }
  return join_lines(lines);
}

std::string mutate(const std::string& text, Random& rng) {
  std::string out = text;
  const std::size_t count = 1 + rng.below(3);
  for (std::size_t i = 0; i < count; ++i) out = mutate_once(out, rng);
  return out;
}

/// Escapes `text` for a failure message (the mutant itself may be binary).
std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text.substr(0, 4000)) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n\n";
    } else if (byte < 0x20 || byte >= 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", byte);
      out += hex;
    } else {
      out += c;
    }
  }
  if (text.size() > 4000) out += "...";
  return out;
}

bool has_control_character(const std::string& text) {
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) return true;
  }
  return false;
}

/// Empty when `problem` (one line of a ScenarioError from file `file`) names what it must;
/// else why not.
std::string check_problem(const std::string& problem, const std::string& file, std::size_t lines) {
  if (has_control_character(problem)) return "a control character in the message";
  if (problem.rfind(file + ":", 0) != 0) return "does not start with the file name";
  const std::string rest = problem.substr(file.size() + 1);
  // Whole-file problems, without a line or key.
  for (const char* whole :
       {" empty document", " more than one YAML document", " more than 16777216 bytes"}) {
    if (rest.rfind(whole, 0) == 0) return {};
  }
  static const std::regex with_line(R"(^(\d+): (.+)$)");
  std::smatch m;
  if (!std::regex_match(rest, m, with_line)) return "no line number";
  const unsigned long line = std::stoul(m[1].str());
  if (line == 0 || line > lines + 1) return "line " + m[1].str() + " outside the file";
  const std::string what = m[2].str();
  if (what.rfind("YAML syntax error: ", 0) == 0) return {};
  if (what.rfind("more than one YAML document", 0) == 0) return {};
  // Structural problems of the top level itself, at their line: not a map, or a key that
  // is not a plain name ("? [a, b]: 1").
  if (what.rfind("expected a scenario (a map", 0) == 0) return {};
  if (what.rfind("keys must be plain names", 0) == 0) return {};
  // "<key path>: <message>". An unknown key is shown as written (control characters
  // replaced), so the path may hold any text, ':' included ("robots[1].sens:r").
  static const std::regex keyed(R"(^(\S.*?): \S.*$)");
  if (!std::regex_match(what, keyed)) return "no key path";
  return {};
}

/// Aborts the process with the current input if one load takes longer than kHangSeconds.
class Watchdog {
 public:
  Watchdog() : thread_([this] { watch(); }) {}
  ~Watchdog() {
    stop_ = true;
    thread_.join();
  }
  void begin(const std::string* input) {
    std::lock_guard lock(mutex_);
    input_ = input;
    started_ = std::chrono::steady_clock::now();
  }
  void end() {
    std::lock_guard lock(mutex_);
    input_ = nullptr;
  }

 private:
  void watch() {
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      std::lock_guard lock(mutex_);
      if (input_ != nullptr &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count() >
              kHangSeconds) {
        std::fprintf(stderr, "scenario loader hangs (> %.0f s) on:\n%s\n", kHangSeconds,
                     escaped(*input_).c_str());
        std::abort();
      }
    }
  }

  std::mutex mutex_;
  const std::string* input_ = nullptr;
  std::chrono::steady_clock::time_point started_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct Tally {
  int accepted = 0;
  int refused = 0;
  std::map<std::string, int> first_words;  ///< what refusals were about, for the log
};

void load_mutants(const std::string& original, const std::string& extension, int count,
                  std::uint64_t seed, Tally& tally) {
  Random rng(seed);
  Watchdog watchdog;
  for (int n = 0; n < count; ++n) {
    const std::string text = mutate(original, rng);
    const std::string file = "mutant-" + std::to_string(n) + extension;
    const std::size_t lines = split_lines(text).size();
    watchdog.begin(&text);
    try {
      const Scenario s = parse_scenario(text, file);
      watchdog.end();
      ++tally.accepted;
      const Status problems = validate_scenario(s);
      EXPECT_TRUE(problems.ok()) << file << " was accepted but is invalid: " << problems.message()
                                 << "\n"
                                 << escaped(text);
    } catch (const ScenarioError& e) {
      watchdog.end();
      ++tally.refused;
      EXPECT_EQ(e.file(), file);
      ASSERT_FALSE(e.problems().empty()) << file << ": refused without a problem\n"
                                         << escaped(text);
      for (const std::string& problem : e.problems()) {
        const std::string why = check_problem(problem, file, lines);
        EXPECT_TRUE(why.empty()) << file << ": " << why << ": " << escaped(problem) << "\ninput:\n"
                                 << escaped(text);
      }
      // The first problem without "<file>:<line>: ", for the log.
      static const std::regex located(R"(^[^:]*:(\d+:)? (.*)$)");
      std::smatch m;
      const std::string& first = e.problems().front();
      ++tally.first_words[std::regex_match(first, m, located) ? m[2].str().substr(0, 24) : first];
    } catch (const std::exception& e) {
      watchdog.end();
      ADD_FAILURE() << file << ": " << typeid(e).name() << ": " << e.what() << "\ninput:\n"
                    << escaped(text);
    }
  }
}

void print_tally(const char* what, const Tally& tally) {
  std::printf("%s mutants: %d accepted, %d refused; first problems by kind:\n", what,
              tally.accepted, tally.refused);
  std::vector<std::pair<int, std::string>> kinds;
  for (const auto& [kind, n] : tally.first_words) kinds.emplace_back(n, kind);
  std::sort(kinds.rbegin(), kinds.rend());
  for (std::size_t i = 0; i < kinds.size() && i < 12; ++i) {
    std::printf("  %5d  %s...\n", kinds[i].first, escaped(kinds[i].second).c_str());
  }
}

// The checker of refusals itself refuses what it must (else the mutation tests prove nothing).
TEST(ScenarioMutation, ProblemCheckRefusesMessagesWithoutFileLineOrKey) {
  EXPECT_EQ(check_problem("m.yaml:3: steps: must be >= 1, got 0", "m.yaml", 10), "");
  EXPECT_EQ(check_problem("m.yaml:4: robots[1].sensor.fov: must be in (0, 2*pi]", "m.yaml", 10),
            "");
  EXPECT_EQ(check_problem("m.yaml:11: YAML syntax error: end of map not found", "m.yaml", 10), "");
  EXPECT_EQ(check_problem("m.yaml: empty document; expected a map", "m.yaml", 10), "");
  EXPECT_NE(check_problem("n.yaml:3: steps: must be >= 1", "m.yaml", 10), "");   // other file
  EXPECT_NE(check_problem("m.yaml: steps: must be >= 1", "m.yaml", 10), "");     // no line
  EXPECT_NE(check_problem("m.yaml:0: steps: must be >= 1", "m.yaml", 10), "");   // line 0
  EXPECT_NE(check_problem("m.yaml:12: steps: must be >= 1", "m.yaml", 10), "");  // past the end
  EXPECT_NE(check_problem("m.yaml:3: something is wrong", "m.yaml", 10), "");    // no key
  EXPECT_NE(check_problem("m.yaml:3: robots[0].id: bad \x01 id", "m.yaml", 10), "");  // control
}

/// Loads `count` mutants of the shipped scenario `file` (with the checks of load_mutants).
void mutate_shipped(const std::string& file, int count, std::uint64_t seed) {
  const std::string original = read_text(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/" + file);
  ASSERT_FALSE(original.empty());
  ASSERT_NO_THROW((void)parse_scenario(original, file));
  Tally tally;
  load_mutants(original, std::filesystem::path(file).extension().string(), count, seed, tally);
  EXPECT_EQ(tally.accepted + tally.refused, count);
  // Most mutants break something; some (a comment edited, a value replaced by an equal
  // one) are still valid. Both kinds occur, or the mutations test nothing.
  EXPECT_GT(tally.refused, count / 2);
  EXPECT_GT(tally.accepted, 0);
  print_tally(file.c_str(), tally);
}

TEST(ScenarioMutation, DefaultYamlMutantsAreLoadedOrRefusedNamingTheKey) {
  mutate_shipped("default.yaml", kYamlMutants, 20261207);
}

TEST(ScenarioMutation, DefaultJsonMutantsAreLoadedOrRefusedNamingTheKey) {
  mutate_shipped("default.json", kJsonMutants, 7);
}

}  // namespace
}  // namespace vantage
