// Scenario files (docs/scenario.md): the shipped scenarios load, JSON equals YAML, and every kind
// of bad input is refused naming the file, the line and the exact key path.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_equality.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/io/scenario_writer.hpp"
#include "vantage/model/angles.hpp"

namespace vantage {
namespace {

const std::string kScenarioDir = std::string(VANTAGE_SOURCE_DIR) + "/scenarios";

// A valid scenario, one key per line so that tests can edit a line by number. The line
// numbers in the comments are the 1-based lines the messages must report.
const std::string kValid =
    "name: inline\n"                                                             //  1
    "seed: 7\n"                                                                  //  2
    "steps: 80\n"                                                                //  3
    "step_duration: 1.0\n"                                                       //  4
    "substeps: 10\n"                                                             //  5
    "no_go_radius: 2.0\n"                                                        //  6
    "planner:\n"                                                                 //  7
    "  mode: centralised\n"                                                      //  8
    "  method: eets\n"                                                           //  9
    "  lookahead: 3\n"                                                           // 10
    "  turn_rate_options: 3\n"                                                   // 11
    "  max_step_multiplier: 4\n"                                                 // 12
    "  objective: min_eig\n"                                                     // 13
    "robots:\n"                                                                  // 14
    "  - id: r1\n"                                                               // 15
    "    pose: [0.0, 0.0, 0.0]\n"                                                // 16
    "    speed: 1.0\n"                                                           // 17
    "    max_turn_rate: 0.6\n"                                                   // 18
    "    sensor:\n"                                                              // 19
    "      fov: 3.141592653589793\n"                                             // 20
    "      range: 20.0\n"                                                        // 21
    "      bearing_sigma: 0.05\n"                                                // 22
    "  - id: r2\n"                                                               // 23
    "    pose: [0.0, 15.0, 0.0]\n"                                               // 24
    "    speed: 1.0\n"                                                           // 25
    "    max_turn_rate: 0.6\n"                                                   // 26
    "    sensor:\n"                                                              // 27
    "      fov: 3.141592653589793\n"                                             // 28
    "      range: 20.0\n"                                                        // 29
    "      bearing_sigma: 0.05\n"                                                // 30
    "targets:\n"                                                                 // 31
    "  - id: t1\n"                                                               // 32
    "    position: [10.0, 5.0]\n"                                                // 33
    "    estimate: [9.0, 6.0]\n"                                                 // 34
    "    information: [[1.0, 1.4142135623730951], [1.4142135623730951, 4.0]]\n"  // 35
    "  - id: t2\n"                                                               // 36
    "    position: [18.0, 12.0]\n"                                               // 37
    "    estimate: [19.0, 11.0]\n"                                               // 38
    "    information: [[1.0, 1.0], [1.0, 4.0]]\n";                               // 39

const std::string kFile = "scenarios/bad.yaml";

/// `text` without 1-based line `line`.
std::string delete_line(const std::string& text, int line) {
  std::istringstream in(text);
  std::string out;
  std::string current;
  for (int n = 1; std::getline(in, current); ++n) {
    if (n != line) out += current + "\n";
  }
  return out;
}

/// `text` with 1-based line `line` replaced by `replacement` (which may hold several lines).
std::string replace_line(const std::string& text, int line, const std::string& replacement) {
  std::istringstream in(text);
  std::string out;
  std::string current;
  bool found = false;
  for (int n = 1; std::getline(in, current); ++n) {
    if (n == line) {
      found = true;
      out += replacement + "\n";
    } else {
      out += current + "\n";
    }
  }
  EXPECT_TRUE(found) << "no line " << line;
  return out;
}

/// `text` with 1-based lines `first` .. `last` replaced by `replacement`.
std::string replace_lines(const std::string& text, int first, int last,
                          const std::string& replacement) {
  std::string out = text;
  for (int line = last; line > first; --line) out = delete_line(out, line);
  return replace_line(out, first, replacement);
}

/// The ScenarioError parsing `text` throws (fails the test if it does not throw).
ScenarioError error_for(const std::string& text, const std::string& file = kFile) {
  try {
    (void)parse_scenario(text, file);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "parse_scenario accepted:\n" << text;
  return ScenarioError(file, std::vector<std::string>{});
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

/// The error for `text` has exactly one problem, and it starts with `prefix`
/// ("<file>:<line>: <key>: <message start>").
void expect_single_problem(const std::string& text, const std::string& prefix) {
  const ScenarioError e = error_for(text);
  EXPECT_EQ(e.file(), kFile);
  ASSERT_EQ(e.problems().size(), 1u) << e.what();
  EXPECT_EQ(e.problems()[0].rfind(prefix, 0), 0u)
      << "expected a problem starting with\n  " << prefix << "\ngot\n  " << e.problems()[0];
  EXPECT_TRUE(contains(e.what(), prefix)) << e.what();
}

/// The problems of validate_scenario, one a line of its Status (none when valid).
std::vector<std::string> problems_of(const Status& status) {
  std::vector<std::string> out;
  if (status.ok()) return out;
  EXPECT_EQ(status.code(), StatusCode::invalid_input) << status.message();
  std::istringstream lines(status.message());
  for (std::string line; std::getline(lines, line);) out.push_back(line);
  return out;
}

/// `problems` (of validate_scenario) are exactly as many as `prefixes`, each starting with its own.
void expect_problems_start_with(const std::vector<std::string>& problems,
                                const std::vector<std::string>& prefixes) {
  ASSERT_EQ(problems.size(), prefixes.size()) << testing::PrintToString(problems);
  for (std::size_t i = 0; i < prefixes.size(); ++i) {
    EXPECT_EQ(problems[i].rfind(prefixes[i], 0), 0u) << problems[i];
  }
}

void expect_same(const Scenario& a, const Scenario& b) {
  vantage::test::expect_same_scenario(a, b);
}

std::vector<std::filesystem::path> shipped_scenarios() {
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::directory_iterator(kScenarioDir)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".yaml" || ext == ".yml" || ext == ".json")) {
      out.push_back(entry.path());
    }
  }
  return out;
}

// ------------------------------------------------------------------------------------------
// Shipped scenario files

TEST(ScenarioFiles, LoadsEveryShippedScenario) {
  const auto files = shipped_scenarios();
  EXPECT_GE(files.size(), 6u);
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    Scenario s;
    ASSERT_NO_THROW(s = load_scenario(path.string()));
    EXPECT_EQ(s.source, path.string());
    EXPECT_FALSE(s.name.empty());
    EXPECT_TRUE(validate_scenario(s).ok()) << validate_scenario(s).message();
    EXPECT_FALSE(s.robots.empty());
    EXPECT_FALSE(s.targets.empty());
  }
}

TEST(ScenarioFiles, RobotsStartOutsideNoGoZonesAndSomeTargetIsInRange) {
  for (const auto& path : shipped_scenarios()) {
    SCOPED_TRACE(path.string());
    const Scenario s = load_scenario(path.string());
    for (const TargetSpec& t : s.targets) {
      bool in_range_of_someone = false;
      for (const RobotSpec& r : s.robots) {
        const double d = std::hypot(t.estimate.x() - r.pose.x, t.estimate.y() - r.pose.y);
        EXPECT_GT(d, s.no_go_radius) << r.id << " starts in the no-go zone of " << t.id;
        in_range_of_someone = in_range_of_someone || d <= r.sensor.range;
      }
      EXPECT_TRUE(in_range_of_someone) << t.id;
    }
  }
}

TEST(ScenarioFiles, DefaultHasThePaperValues) {
  const Scenario s = load_scenario(kScenarioDir + "/default.yaml");
  EXPECT_EQ(s.name, "two-robots-two-targets");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.steps, 80);
  EXPECT_EQ(s.step_duration, 1.0);
  EXPECT_EQ(s.substeps, 10);
  EXPECT_EQ(s.no_go_radius, 2.0);
  EXPECT_EQ(s.planner.mode, PlanningMode::centralised);
  EXPECT_EQ(s.planner.method, PlanningMethod::eets);
  EXPECT_EQ(s.planner.lookahead, 3);
  EXPECT_EQ(s.planner.turn_rate_options, 3);
  EXPECT_EQ(s.planner.max_step_multiplier, 4);
  EXPECT_EQ(s.planner.objective, ObjectiveKind::min_eig);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].id, "r1");
  EXPECT_EQ(s.robots[0].pose, (Pose{0.0, 0.0, 0.0}));
  EXPECT_EQ(s.robots[1].id, "r2");
  EXPECT_EQ(s.robots[1].pose, (Pose{0.0, 15.0, 0.0}));
  for (const RobotSpec& r : s.robots) {
    EXPECT_EQ(r.speed, 1.0);
    EXPECT_EQ(r.max_turn_rate, 0.6);
    EXPECT_EQ(r.sensor.fov, std::numbers::pi);
    EXPECT_EQ(r.sensor.range, 20.0);
    EXPECT_EQ(r.sensor.bearing_sigma, 0.05);
  }
  ASSERT_EQ(s.targets.size(), 2u);
  EXPECT_EQ(s.targets[0].id, "t1");
  EXPECT_EQ(s.targets[0].position, Eigen::Vector2d(10.0, 5.0));
  EXPECT_EQ(s.targets[0].estimate, Eigen::Vector2d(9.0, 6.0));
  EXPECT_EQ(s.targets[0].information(0, 1), std::numbers::sqrt2);
  EXPECT_EQ(s.targets[1].id, "t2");
  EXPECT_EQ(s.targets[1].position, Eigen::Vector2d(18.0, 12.0));
  EXPECT_EQ(s.targets[1].estimate, Eigen::Vector2d(19.0, 11.0));
  // The paper's priors: eigenvalues 0.4384 / 4.5616 (det 2) and 0.6972 / 4.3028 (det 3).
  const double expected_det[] = {2.0, 3.0};
  const double expected_min_eig[] = {0.4384, 0.6972};
  for (std::size_t j = 0; j < 2; ++j) {
    const Eigen::Matrix2d& m = s.targets[j].information;
    EXPECT_EQ(m(0, 1), m(1, 0));
    const double det = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
    EXPECT_NEAR(det, expected_det[j], 1e-12);
    const double mean = 0.5 * (m(0, 0) + m(1, 1));
    const double min_eig = mean - std::sqrt(mean * mean - det);
    EXPECT_NEAR(min_eig, expected_min_eig[j], 5e-5);
  }
}

TEST(ScenarioFiles, JsonDefaultEqualsYaml) {
  const Scenario yaml = load_scenario(kScenarioDir + "/default.yaml");
  const Scenario json = load_scenario(kScenarioDir + "/default.json");
  expect_same(yaml, json);
  EXPECT_EQ(json.source, kScenarioDir + "/default.json");
}

TEST(ScenarioFiles, VariantsDifferFromDefaultOnlyWhereIntended) {
  const Scenario base = load_scenario(kScenarioDir + "/default.yaml");
  Scenario fine = load_scenario(kScenarioDir + "/fine-options.yaml");
  EXPECT_EQ(fine.planner.turn_rate_options, 9);
  fine.planner.turn_rate_options = base.planner.turn_rate_options;
  fine.name = base.name;
  expect_same(base, fine);

  Scenario dec = load_scenario(kScenarioDir + "/decentralised.yaml");
  EXPECT_EQ(dec.planner.mode, PlanningMode::decentralised);
  dec.planner.mode = base.planner.mode;
  dec.name = base.name;
  expect_same(base, dec);
}

TEST(ScenarioFiles, HeterogeneousRobotsReallyDiffer) {
  const Scenario s = load_scenario(kScenarioDir + "/heterogeneous.yaml");
  ASSERT_GE(s.robots.size(), 2u);
  const RobotSpec& a = s.robots[0];
  const RobotSpec& b = s.robots[1];
  EXPECT_NE(a.speed, b.speed);
  EXPECT_NE(a.max_turn_rate, b.max_turn_rate);
  EXPECT_NE(a.sensor.fov, b.sensor.fov);
  EXPECT_NE(a.sensor.range, b.sensor.range);
  EXPECT_NE(a.sensor.bearing_sigma, b.sensor.bearing_sigma);
}

// ------------------------------------------------------------------------------------------
// Valid inline input

TEST(ScenarioParse, InlineBaselineIsValid) {
  const Scenario s = parse_scenario(kValid, kFile);
  EXPECT_EQ(s.source, kFile);
  EXPECT_EQ(s.name, "inline");
  EXPECT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.targets.size(), 2u);
  // The inline text is the default scenario under another name.
  Scenario reference = load_scenario(kScenarioDir + "/default.yaml");
  reference.name = "inline";
  expect_same(s, reference);
}

TEST(ScenarioParse, OptionalKeysTakeTheirDefaults) {
  // Without name (line 1), max_step_multiplier (12) and objective (13).
  const std::string text = delete_line(delete_line(delete_line(kValid, 13), 12), 1);
  const Scenario s = parse_scenario(text, "some/dir/my-run.yaml");
  EXPECT_EQ(s.name, "my-run");
  EXPECT_EQ(s.source, "some/dir/my-run.yaml");
  EXPECT_EQ(s.planner.max_step_multiplier, 4);
  EXPECT_EQ(s.planner.objective, ObjectiveKind::min_eig);
}

TEST(ScenarioParse, OtherNamesAreAccepted) {
  std::string text = replace_line(kValid, 8, "  mode: decentralised");
  text = replace_line(text, 9, "  method: eets+sqp");
  text = replace_line(text, 13, "  objective: trace_cov");
  const Scenario s = parse_scenario(text, kFile);
  EXPECT_EQ(s.planner.mode, PlanningMode::decentralised);
  EXPECT_EQ(s.planner.method, PlanningMethod::eets_sqp);
  EXPECT_EQ(s.planner.objective, ObjectiveKind::trace_cov);
  EXPECT_EQ(
      parse_scenario(replace_line(kValid, 13, "  objective: logdet"), kFile).planner.objective,
      ObjectiveKind::logdet);
}

TEST(ScenarioParse, HeadingIsWrappedIntoMinusPiPi) {
  std::string text = replace_line(kValid, 16, "    pose: [0.0, 0.0, 4.0]");
  text = replace_line(text, 24, "    pose: [0.0, 15.0, -3.141592653589793]");
  const Scenario s = parse_scenario(text, kFile);
  EXPECT_EQ(s.robots[0].pose.phi, wrap_angle(4.0));
  EXPECT_NEAR(s.robots[0].pose.phi, 4.0 - 2.0 * std::numbers::pi, 1e-15);
  EXPECT_EQ(s.robots[1].pose.phi, std::numbers::pi);  // -pi is outside (-pi, pi]
}

TEST(ScenarioParse, NearlySymmetricInformationIsStoredExactlySymmetric) {
  const std::string text =
      replace_line(kValid, 39, "    information: [[1.0, 1.0], [1.0000000000005, 4.0]]");
  const Scenario s = parse_scenario(text, kFile);
  EXPECT_EQ(s.targets[1].information(0, 1), 1.0);
  EXPECT_EQ(s.targets[1].information(1, 0), 1.0);
}

TEST(ScenarioParse, NumberSpellings) {
  std::string text = replace_line(kValid, 22, "      bearing_sigma: 5e-2");
  text = replace_line(text, 17, "    speed: +1");  // integer literal for a real key
  text = replace_line(text, 21, "      range: 20.");
  text = replace_line(text, 2, "seed: 18446744073709551615");
  const Scenario s = parse_scenario(text, kFile);
  EXPECT_EQ(s.robots[0].sensor.bearing_sigma, 0.05);
  EXPECT_EQ(s.robots[0].speed, 1.0);
  EXPECT_EQ(s.robots[0].sensor.range, 20.0);
  EXPECT_EQ(s.seed, 18446744073709551615ull);
}

// ------------------------------------------------------------------------------------------
// One test per kind of bad input

TEST(ScenarioErrors, MissingKey) {
  expect_single_problem(delete_line(kValid, 30),
                        kFile + ":27: robots[1].sensor.bearing_sigma: missing required key");
  expect_single_problem(delete_line(kValid, 3), kFile + ":1: steps: missing required key");
  expect_single_problem(delete_line(kValid, 11),
                        kFile + ":7: planner.turn_rate_options: missing required key");
  expect_single_problem(delete_line(kValid, 35),
                        kFile + ":32: targets[0].information: missing required key");
}

TEST(ScenarioErrors, UnknownKey) {
  expect_single_problem(replace_line(kValid, 5, "substeps: 10\ncolour: red"),
                        kFile +
                            ":6: colour: unknown key; expected one of: name, seed, steps, "
                            "step_duration, substeps, no_go_radius, planner, robots, targets");
  // A typo: reported as unknown (with a suggestion) and the real key as missing.
  const ScenarioError e = error_for(replace_line(kValid, 22, "      bearing_sigmaa: 0.05"));
  ASSERT_EQ(e.problems().size(), 2u) << e.what();
  EXPECT_EQ(e.problems()[0], kFile + ":19: robots[0].sensor.bearing_sigma: missing required key");
  EXPECT_EQ(e.problems()[1], kFile +
                                 ":22: robots[0].sensor.bearing_sigmaa: unknown key; expected one "
                                 "of: fov, range, bearing_sigma (did you mean 'bearing_sigma'?)");
  expect_single_problem(replace_line(kValid, 36, "  - id: t2\n    size: 3"),
                        kFile +
                            ":37: targets[1].size: unknown key; expected one of: id, "
                            "position, estimate, information");
}

TEST(ScenarioErrors, WrongType) {
  expect_single_problem(replace_line(kValid, 25, "    speed: abc"),
                        kFile + ":25: robots[1].speed: expected a number, got 'abc'");
  expect_single_problem(replace_line(kValid, 16, "    pose: [0.0, 0.0]"),
                        kFile + ":16: robots[0].pose: expected a sequence of 3 numbers");
  expect_single_problem(replace_line(kValid, 16, "    pose: 0.0"),
                        kFile + ":16: robots[0].pose: expected a sequence of 3 numbers");
  expect_single_problem(replace_line(kValid, 16, "    pose: [0.0, x, 0.0]"),
                        kFile + ":16: robots[0].pose[1]: expected a number, got 'x'");
  expect_single_problem(replace_line(kValid, 34, "    estimate: {x: 9, y: 6}"),
                        kFile + ":34: targets[0].estimate: expected a sequence of 2 numbers");
  expect_single_problem(replace_line(kValid, 35, "    information: [1.0, 0.0, 4.0]"),
                        kFile + ":35: targets[0].information: expected a 2x2 matrix");
  expect_single_problem(replace_line(kValid, 39, "    information: [[1.0, 1.0], [1.0]]"),
                        kFile + ":39: targets[1].information[1]: expected a sequence of 2 numbers");
  expect_single_problem(replace_line(kValid, 15, "  - id: [r, 1]"),
                        kFile + ":15: robots[0].id: expected a string, got a sequence");
  expect_single_problem(replace_lines(kValid, 7, 13, "planner: eets"),
                        kFile + ":7: planner: expected the planner settings (a map with keys: ");
  expect_single_problem(replace_line(kValid, 2, "seed:"),
                        kFile + ":2: seed: expected an integer >= 0, got null");
}

TEST(ScenarioErrors, BooleanIsNotANumber) {
  expect_single_problem(replace_line(kValid, 6, "no_go_radius: true"),
                        kFile + ":6: no_go_radius: expected a number, got 'true'");
  expect_single_problem(replace_line(kValid, 10, "  lookahead: yes"),
                        kFile + ":10: planner.lookahead: expected an integer, got 'yes'");
}

TEST(ScenarioErrors, QuotedNumberIsAString) {
  expect_single_problem(replace_line(kValid, 17, "    speed: \"1.0\""),
                        kFile + ":17: robots[0].speed: expected a number, got the string '1.0'");
}

TEST(ScenarioErrors, NaN) {
  expect_single_problem(replace_line(kValid, 22, "      bearing_sigma: .nan"),
                        kFile + ":22: robots[0].sensor.bearing_sigma: must be finite");
  expect_single_problem(replace_line(kValid, 35, "    information: [[1.0, .NaN], [1.0, 4.0]]"),
                        kFile + ":35: targets[0].information[0][1]: must be finite");
  expect_single_problem(replace_line(kValid, 24, "    pose: [0.0, NaN, 0.0]"),
                        kFile + ":24: robots[1].pose[1]: must be finite");
}

TEST(ScenarioErrors, Infinite) {
  expect_single_problem(replace_line(kValid, 29, "      range: .inf"),
                        kFile + ":29: robots[1].sensor.range: must be finite, got inf");
  expect_single_problem(replace_line(kValid, 37, "    position: [-.inf, 12.0]"),
                        kFile + ":37: targets[1].position[0]: must be finite, got -inf");
  expect_single_problem(replace_line(kValid, 4, "step_duration: 1e999"),
                        kFile + ":4: step_duration: number out of the range of a double");
}

TEST(ScenarioErrors, NonPositiveSigma) {
  expect_single_problem(replace_line(kValid, 30, "      bearing_sigma: -0.05"),
                        kFile + ":30: robots[1].sensor.bearing_sigma: must be > 0, got -0.05");
  expect_single_problem(replace_line(kValid, 22, "      bearing_sigma: 0"),
                        kFile + ":22: robots[0].sensor.bearing_sigma: must be > 0, got 0");
}

TEST(ScenarioErrors, NonPositiveSpeed) {
  expect_single_problem(replace_line(kValid, 17, "    speed: 0.0"),
                        kFile + ":17: robots[0].speed: must be > 0, got 0");
  expect_single_problem(replace_line(kValid, 25, "    speed: -1"),
                        kFile + ":25: robots[1].speed: must be > 0, got -1");
}

TEST(ScenarioErrors, NonPositiveRange) {
  expect_single_problem(replace_line(kValid, 21, "      range: -20.0"),
                        kFile + ":21: robots[0].sensor.range: must be > 0, got -20");
  expect_single_problem(replace_line(kValid, 29, "      range: 0"),
                        kFile + ":29: robots[1].sensor.range: must be > 0, got 0");
}

TEST(ScenarioErrors, NegativeTurnRateStepDurationAndNoGoRadius) {
  expect_single_problem(replace_line(kValid, 18, "    max_turn_rate: -0.6"),
                        kFile + ":18: robots[0].max_turn_rate: must be >= 0, got -0.6");
  expect_single_problem(replace_line(kValid, 6, "no_go_radius: -1"),
                        kFile + ":6: no_go_radius: must be >= 0, got -1");
  expect_single_problem(replace_line(kValid, 4, "step_duration: 0"),
                        kFile + ":4: step_duration: must be > 0, got 0");
  // Zero is allowed for both.
  std::string text = replace_line(kValid, 18, "    max_turn_rate: 0");
  text = replace_line(text, 6, "no_go_radius: 0");
  EXPECT_NO_THROW((void)parse_scenario(text, kFile));
}

TEST(ScenarioErrors, NonSymmetricInformation) {
  expect_single_problem(replace_line(kValid, 39, "    information: [[1.0, 1.0], [1.5, 4.0]]"),
                        kFile + ":39: targets[1].information: must be symmetric");
  // Just outside the tolerance 1e-9 * max(1, |b|, |c|).
  expect_single_problem(
      replace_line(kValid, 39, "    information: [[1000.0, 100.0], [100.0000002, 4000.0]]"),
      kFile + ":39: targets[1].information: must be symmetric");
}

TEST(ScenarioErrors, NonPositiveDefiniteInformation) {
  expect_single_problem(replace_line(kValid, 35, "    information: [[1.0, 2.0], [2.0, 4.0]]"),
                        kFile + ":35: targets[0].information: must be positive definite");
  expect_single_problem(replace_line(kValid, 35, "    information: [[-1.0, 0.0], [0.0, -4.0]]"),
                        kFile + ":35: targets[0].information: must be positive definite");
  expect_single_problem(replace_line(kValid, 39, "    information: [[0.0, 0.0], [0.0, 0.0]]"),
                        kFile + ":39: targets[1].information: must be positive definite");
}

TEST(ScenarioErrors, DuplicateRobotId) {
  expect_single_problem(replace_line(kValid, 23, "  - id: r1"),
                        kFile +
                            ":23: robots[1].id: duplicate robot id 'r1' (already used by "
                            "robots[0])");
}

TEST(ScenarioErrors, DuplicateTargetId) {
  expect_single_problem(replace_line(kValid, 36, "  - id: t1"),
                        kFile +
                            ":36: targets[1].id: duplicate target id 't1' (already used by "
                            "targets[0])");
}

TEST(ScenarioErrors, EmptyId) {
  expect_single_problem(replace_line(kValid, 32, "  - id: ''"),
                        kFile + ":32: targets[0].id: must not be empty");
}

TEST(ScenarioErrors, TurnRateOptionsBelowOne) {
  expect_single_problem(replace_line(kValid, 11, "  turn_rate_options: 0"),
                        kFile + ":11: planner.turn_rate_options: must be >= 1, got 0");
  expect_single_problem(replace_line(kValid, 11, "  turn_rate_options: -3"),
                        kFile + ":11: planner.turn_rate_options: must be >= 1, got -3");
}

TEST(ScenarioErrors, OtherCountsBelowOne) {
  expect_single_problem(replace_line(kValid, 3, "steps: 0"), kFile + ":3: steps: must be >= 1");
  expect_single_problem(replace_line(kValid, 5, "substeps: 0"),
                        kFile + ":5: substeps: must be >= 1");
  expect_single_problem(replace_line(kValid, 10, "  lookahead: 0"),
                        kFile + ":10: planner.lookahead: must be >= 1");
  expect_single_problem(replace_line(kValid, 12, "  max_step_multiplier: 0"),
                        kFile + ":12: planner.max_step_multiplier: must be >= 1");
  expect_single_problem(replace_line(kValid, 12, "  coordination_rounds: -1"),
                        kFile + ":12: planner.coordination_rounds: must be >= 0");
  expect_single_problem(replace_line(kValid, 12, "  coordination_rounds: 101"),
                        kFile + ":12: planner.coordination_rounds: must be <= 100 (");
}

TEST(ScenarioErrors, BadModeName) {
  expect_single_problem(
      replace_line(kValid, 8, "  mode: centralized"),
      kFile +
          ":8: planner.mode: must be one of: centralised, decentralised, coordinated; "
          "got 'centralized'");
  expect_single_problem(replace_line(kValid, 9, "  method: sqp"),
                        kFile + ":9: planner.method: must be one of: eets, eets+sqp; got 'sqp'");
}

TEST(ScenarioErrors, BadObjective) {
  expect_single_problem(replace_line(kValid, 13, "  objective: max_eig"),
                        kFile +
                            ":13: planner.objective: must be one of: min_eig, logdet, "
                            "trace_cov; got 'max_eig'");
}

TEST(ScenarioErrors, IntegerGivenAsFloat) {
  expect_single_problem(replace_line(kValid, 3, "steps: 3.5"),
                        kFile + ":3: steps: expected an integer, got '3.5'");
  expect_single_problem(replace_line(kValid, 10, "  lookahead: 3.0"),
                        kFile + ":10: planner.lookahead: expected an integer, got '3.0'");
  expect_single_problem(replace_line(kValid, 2, "seed: 7e0"),
                        kFile + ":2: seed: expected an integer >= 0, got '7e0'");
}

TEST(ScenarioErrors, SeedOutOfRange) {
  expect_single_problem(replace_line(kValid, 2, "seed: -1"), kFile + ":2: seed: must be >= 0");
  expect_single_problem(replace_line(kValid, 2, "seed: 18446744073709551616"),
                        kFile + ":2: seed: must fit in an unsigned 64-bit integer");
  expect_single_problem(replace_line(kValid, 3, "steps: 99999999999"),
                        kFile + ":3: steps: integer out of range");
}

TEST(ScenarioErrors, EmptyRobotsList) {
  expect_single_problem(replace_lines(kValid, 14, 30, "robots: []"),
                        kFile + ":14: robots: must not be empty");
  expect_single_problem(replace_lines(kValid, 31, 39, "targets: []"),
                        kFile + ":31: targets: must not be empty");
}

TEST(ScenarioErrors, FovOutOfRange) {
  expect_single_problem(replace_line(kValid, 20, "      fov: 0"),
                        kFile + ":20: robots[0].sensor.fov: must be in (0, 2*pi]");
  expect_single_problem(replace_line(kValid, 28, "      fov: 7.0"),
                        kFile + ":28: robots[1].sensor.fov: must be in (0, 2*pi]");
  EXPECT_NO_THROW(
      (void)parse_scenario(replace_line(kValid, 28, "      fov: 6.283185307179586"), kFile));
}

TEST(ScenarioErrors, DuplicateYamlKey) {
  expect_single_problem(replace_line(kValid, 17, "    speed: 1.0\n    speed: 2.0"),
                        kFile + ":18: robots[0].speed: duplicate key (first given on line 17)");
}

TEST(ScenarioErrors, NotAScenarioAtAll) {
  expect_single_problem("- just\n- a list\n", kFile + ":1: expected a scenario (a map with keys: ");
  expect_single_problem("", kFile + ": empty document");
  expect_single_problem("# only a comment\n", kFile + ": empty document");
  expect_single_problem(kValid + "---\nseed: 8\n", kFile + ":41: more than one YAML document");
}

TEST(ScenarioErrors, YamlSyntaxError) {
  const ScenarioError e = error_for(replace_line(kValid, 17, "    speed: [1.0"));
  ASSERT_EQ(e.problems().size(), 1u) << e.what();
  EXPECT_EQ(e.problems()[0].rfind(kFile + ":18: YAML syntax error: ", 0), 0u) << e.what();
  const ScenarioError tab = error_for(replace_line(kValid, 17, "\tspeed: 1.0"));
  EXPECT_TRUE(contains(tab.what(), kFile + ":17: YAML syntax error")) << tab.what();
}

TEST(ScenarioErrors, MessagesCarryNoControlCharacters) {
  // yaml-cpp names the bad escape character itself; the message shows '?' instead.
  expect_single_problem(replace_line(kValid, 17, std::string("    speed: \"\\") + '\x01' + "\""),
                        kFile + ":17: YAML syntax error: unknown escape character: ?");
  // An unknown key that is not a plain name is quoted, its control characters as '?'.
  expect_single_problem(replace_line(kValid, 5, "substeps: 10\n\"sub steps:\\x01\": 3"),
                        kFile + ":6: 'sub steps:?': unknown key; expected one of: ");
}

TEST(ScenarioErrors, MissingFile) {
  const std::string path = kScenarioDir + "/no-such-scenario.yaml";
  try {
    (void)load_scenario(path);
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path);
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0], path + ": cannot read scenario file: No such file or directory");
  }
  try {
    (void)load_scenario(kScenarioDir);
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_TRUE(contains(e.what(), kScenarioDir + ": cannot read scenario file")) << e.what();
  }
}

TEST(ScenarioErrors, SeveralProblemsAllReportedInLineOrder) {
  std::string text = replace_line(kValid, 30, "      bearing_sigma: -0.05");  // semantic
  text = replace_line(text, 25, "    speed: fast");                           // type
  text = replace_line(text, 11, "  turn_rate_options: 0");                    // semantic
  text = replace_line(text, 36, "  - id: t1");                                // duplicate
  text = replace_line(text, 8, "  mode: sideways");                           // name
  text = replace_line(text, 3, "steps: 2.5\nwind: 3");                        // type + unknown
  // (line numbers below are shifted by one from line 4 on)
  const ScenarioError e = error_for(text);
  const std::vector<std::string> expected = {
      kFile + ":3: steps: expected an integer, got '2.5'",
      kFile + ":4: wind: unknown key; expected one of: ",
      kFile +
          ":9: planner.mode: must be one of: centralised, decentralised, coordinated; got "
          "'sideways'",
      kFile + ":12: planner.turn_rate_options: must be >= 1, got 0",
      kFile + ":26: robots[1].speed: expected a number, got 'fast'",
      kFile + ":31: robots[1].sensor.bearing_sigma: must be > 0, got -0.05",
      kFile + ":37: targets[1].id: duplicate target id 't1'",
  };
  ASSERT_EQ(e.problems().size(), expected.size()) << e.what();
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(e.problems()[i].rfind(expected[i], 0), 0u) << e.problems()[i];
    EXPECT_TRUE(contains(e.what(), expected[i])) << e.what();
  }
}

TEST(ScenarioErrors, WrongTypeIsNotAlsoReportedAsAConstraint) {
  // `speed: abc` leaves speed unset; it must not also say "must be > 0, got 0".
  expect_single_problem(replace_line(kValid, 17, "    speed: abc"),
                        kFile + ":17: robots[0].speed: expected a number");
  // A robot that is not a map: one problem, none for its missing keys.
  expect_single_problem(replace_lines(kValid, 23, 30, "  - r2"),
                        kFile + ":23: robots[1]: expected a robot (a map with keys: ");
}

TEST(ScenarioErrors, JsonInputReportsKeyPaths) {
  const std::string json =
      "{\"seed\": 7, \"steps\": 80, \"step_duration\": 1.0, \"substeps\": 10,\n"
      " \"no_go_radius\": 2.0,\n"
      " \"planner\": {\"mode\": \"centralised\", \"method\": \"eets\", \"lookahead\": 3,\n"
      "             \"turn_rate_options\": 3},\n"
      " \"robots\": [{\"id\": \"r1\", \"pose\": [0, 0, 0], \"speed\": 1, \"max_turn_rate\": 0.6,\n"
      "             \"sensor\": {\"fov\": 3.14, \"range\": 20, \"bearing_sigma\": \"0.05\"}}],\n"
      " \"targets\": [{\"id\": \"t1\", \"position\": [10, 5], \"estimate\": [9, 6],\n"
      "              \"information\": [[1, 0], [0, 1]]}]}\n";
  expect_single_problem(json, kFile +
                                  ":6: robots[0].sensor.bearing_sigma: expected a number, "
                                  "got the string '0.05'");
  const std::string fixed = replace_line(
      json, 6,
      "             \"sensor\": {\"fov\": 3.14, \"range\": 20, \"bearing_sigma\": 0.05}}],");
  const Scenario s = parse_scenario(fixed, "inline.json");
  EXPECT_EQ(s.name, "inline");
  EXPECT_EQ(s.robots[0].sensor.bearing_sigma, 0.05);
}

TEST(ScenarioErrors, WhatListsEveryProblemUnderTheFile) {
  const ScenarioError e("f.yaml", {"f.yaml:1: a: x", "f.yaml:2: b: y"});
  EXPECT_STREQ(e.what(), "invalid scenario f.yaml:\n  f.yaml:1: a: x\n  f.yaml:2: b: y");
  EXPECT_EQ(e.file(), "f.yaml");
  EXPECT_EQ(e.problems().size(), 2u);
}

// ------------------------------------------------------------------------------------------
// Bounds (scenario_bounds, docs/scenario.md): refused before anything runs, naming the key,
// the value and the bound; the bound itself is accepted.

TEST(ScenarioBounds, StepsAndSubsteps) {
  expect_single_problem(replace_line(kValid, 3, "steps: 1000001"),
                        kFile +
                            ":3: steps: must be <= 1000000 (one record line per step; "
                            "docs/scenario.md), got 1000001");
  // What used to end in std::bad_alloc.
  expect_single_problem(replace_line(kValid, 5, "substeps: 1000000000"),
                        kFile +
                            ":5: substeps: must be <= 1000 (Euler substeps per step; "
                            "docs/scenario.md), got 1000000000");
  std::string at_bounds = replace_line(kValid, 3, "steps: 1000000");
  at_bounds = replace_line(at_bounds, 5, "substeps: 1000");
  const Scenario s = parse_scenario(at_bounds, kFile);
  EXPECT_EQ(s.steps, scenario_bounds::kMaxSteps);
  EXPECT_EQ(s.substeps, scenario_bounds::kMaxSubsteps);
}

TEST(ScenarioBounds, LookaheadOptionsAndMultiplier) {
  expect_single_problem(replace_line(kValid, 10, "  lookahead: 65"),
                        kFile + ":10: planner.lookahead: must be <= 64 (prediction steps; ");
  expect_single_problem(replace_line(kValid, 11, "  turn_rate_options: 130"),
                        kFile +
                            ":11: planner.turn_rate_options: must be <= 129 (turn rates per "
                            "step; docs/scenario.md), got 130");
  expect_single_problem(replace_line(kValid, 12, "  max_step_multiplier: 101"),
                        kFile + ":12: planner.max_step_multiplier: must be <= 100 (");
  // Each within its own bound, but 3^14 = 4782969 sequences per robot > 4e6.
  expect_single_problem(replace_line(kValid, 10, "  lookahead: 14"),
                        kFile +
                            ":10: planner.lookahead: turn_rate_options^lookahead = 3^14 = "
                            "4782969 control sequences per robot, more than the 4e+06");
  // 3^13 = 1594323 is fine, and so is a long horizon with a single option (1^64 = 1).
  EXPECT_NO_THROW((void)parse_scenario(replace_line(kValid, 10, "  lookahead: 13"), kFile));
  std::string single = replace_line(kValid, 10, "  lookahead: 64");
  single = replace_line(single, 11, "  turn_rate_options: 1");
  single = replace_line(single, 12, "  max_step_multiplier: 100");
  EXPECT_NO_THROW((void)parse_scenario(single, kFile));
  EXPECT_NO_THROW(
      (void)parse_scenario(replace_line(kValid, 11, "  turn_rate_options: 129"), kFile));
}

TEST(ScenarioBounds, IdsAsTheBusAcceptsThem) {
  const std::string longest(scenario_bounds::kMaxIdLength, 'r');
  EXPECT_EQ(parse_scenario(replace_line(kValid, 15, "  - id: " + longest), kFile).robots[0].id,
            longest);
  expect_single_problem(replace_line(kValid, 15, "  - id: " + longest + "x"),
                        kFile +
                            ":15: robots[0].id: must be at most 64 bytes (the longest id the "
                            "DDS bus accepts), got 65 bytes: '" +
                            longest + "...'");
  // Control characters, written as YAML escapes; the message shows them as '?'.
  expect_single_problem(replace_line(kValid, 32, "  - id: \"t\\n1\""),
                        kFile +
                            ":32: targets[0].id: must not contain control characters, got "
                            "byte 0x0a at offset 1 in 't?1'");
  expect_single_problem(replace_line(kValid, 23, "  - id: \"r\\x7f\""),
                        kFile +
                            ":23: robots[1].id: must not contain control characters, got "
                            "byte 0x7f at offset 1");
  expect_single_problem(replace_line(kValid, 36, "  - id: \"\\tt2\""),
                        kFile +
                            ":36: targets[1].id: must not contain control characters, got "
                            "byte 0x09 at offset 0");
  expect_single_problem(replace_line(kValid, 1, "name: \"two\\rlines\""),
                        kFile + ":1: name: must not contain control characters");
  // Other bytes (UTF-8, spaces, punctuation) are fine.
  EXPECT_EQ(parse_scenario(replace_line(kValid, 15, "  - id: \"rover Ω/1\""), kFile).robots[0].id,
            "rover Ω/1");
}

TEST(ScenarioBounds, CoordinatesAndHowFarARobotCanGo) {
  expect_single_problem(replace_line(kValid, 34, "    estimate: [9.0e12, 6.0]"),
                        kFile +
                            ":34: targets[0].estimate[0]: must be within [-1e+09, 1e+09] m, "
                            "got 9e+12");
  expect_single_problem(replace_line(kValid, 24, "    pose: [0.0, -2e9, 0.0]"),
                        kFile + ":24: robots[1].pose[1]: must be within [-1e+09, 1e+09] m");
  expect_single_problem(replace_line(kValid, 37, "    position: [1e300, 12.0]"),
                        kFile + ":37: targets[1].position[0]: must be within");
  // 80 steps + lookahead 3 * multiplier 4 = 92 s at 1 s per step: at most 1e9 / 92 m/s.
  expect_single_problem(replace_line(kValid, 17, "    speed: 1e300"),
                        kFile +
                            ":17: robots[0].speed: must be <= 1.08e+07 so that the farthest "
                            "the robot can travel, speed * step_duration * (steps + lookahead "
                            "* max_step_multiplier) = speed * 92 s, stays within 1e+09 m; got "
                            "1e+300");
  // The same through a long step instead of a fast robot: both robots.
  const ScenarioError slow = error_for(replace_line(kValid, 4, "step_duration: 1e12"));
  ASSERT_EQ(slow.problems().size(), 2u) << slow.what();
  EXPECT_EQ(slow.problems()[0].rfind(kFile + ":17: robots[0].speed: must be <= 1.08e-05", 0), 0u)
      << slow.what();
  EXPECT_EQ(slow.problems()[1].rfind(kFile + ":25: robots[1].speed: must be <= 1.08e-05", 0), 0u)
      << slow.what();
  EXPECT_NO_THROW((void)parse_scenario(replace_line(kValid, 17, "    speed: 1.08e7"), kFile));
}

TEST(ScenarioBounds, BearingSigmaSoSmallTheFilterLosesItsPrecision) {
  // What every process of `vantage run` used to die of at step 1, "invalid targets message:
  // non-finite estimate": 1/sigma^2 = 1e24 against a prior eigenvalue of 0.438.
  const std::string bound =
      "must be >= 1.97e-06: with 2 robots, each adding steps + lookahead = 83 bearings to a "
      "target, each bearing 1/(sigma^2 r^2) at r >= 1 m, the information of target 't1' could "
      "grow to 1e+14 times the smallest eigenvalue of its prior (0.438), and the filter's 2x2 "
      "inversion then loses its precision (its estimate goes wrong or non-finite)";
  expect_single_problem(replace_line(kValid, 30, "      bearing_sigma: 1e-12"),
                        kFile + ":30: robots[1].sensor.bearing_sigma: " + bound + "; got 1e-12");
  // The bound as printed is accepted: sqrt(2 * 83 / (1e14 * 0.43845)) = 1.946e-6.
  EXPECT_NO_THROW(
      (void)parse_scenario(replace_line(kValid, 30, "      bearing_sigma: 1.97e-6"), kFile));
  // It follows the weakest prior: t2's, made ten times weaker than t1's (0.0438 < 0.438).
  const std::string weak = replace_line(kValid, 39, "    information: [[0.0438, 0.0], [0.0, 4.0]]");
  EXPECT_NO_THROW((void)parse_scenario(weak, kFile));  // sigma 0.05 is far above the bound
  expect_single_problem(
      replace_line(weak, 22, "      bearing_sigma: 1e-6"),
      kFile +
          ":22: robots[0].sensor.bearing_sigma: must be >= 6.22e-06: with 2 robots, each "
          "adding steps + lookahead = 83 bearings to a target, each bearing 1/(sigma^2 r^2) at "
          "r >= 1 m, the information of target 't2' could grow to 1e+14 times the smallest "
          "eigenvalue of its prior (0.0438)");
}

TEST(ScenarioBounds, BearingSigmaSoSmallTheInformationWouldOverflow) {
  // What `vantage plan` used to answer with objective null and status "optimal". Priors
  // this sharp keep the filter precise at any sigma the overflow bound allows.
  const std::string sharp =
      replace_line(replace_line(kValid, 35, "    information: [[1e140, 0.0], [0.0, 1e140]]"), 39,
                   "    information: [[1e140, 0.0], [0.0, 1e140]]");
  const ScenarioError e = error_for(replace_line(sharp, 22, "      bearing_sigma: 1e-300"));
  ASSERT_EQ(e.problems().size(), 1u) << e.what();
  EXPECT_EQ(e.problems()[0],
            kFile +
                ":22: robots[0].sensor.bearing_sigma: must be >= 1.84e-71: with 2 robots, "
                "each adding steps + lookahead = 83 bearings to a target, each bearing up to "
                "1/(sigma^2 r^2) with r >= 0.001 m, the information could pass 1e+150 and "
                "the objective overflow; got 1e-300");
  // The bound as printed is accepted: sqrt(2 * 2 * 83 / 1e150) / 1e-3 = 1.822e-71.
  EXPECT_NO_THROW(
      (void)parse_scenario(replace_line(sharp, 22, "      bearing_sigma: 1.84e-71"), kFile));
  // It grows with the mission: 10^6 steps, sqrt(2 * 2 * 1000003 / 1e150) / 1e-3 = 2.0e-69.
  const std::string long_mission = replace_line(sharp, 3, "steps: 1000000");
  expect_single_problem(
      replace_line(long_mission, 30, "      bearing_sigma: 1e-69"),
      kFile +
          ":30: robots[1].sensor.bearing_sigma: must be >= 2.02e-69: with 2 robots, each "
          "adding steps + lookahead = 1000003 bearings");
  EXPECT_NO_THROW(
      (void)parse_scenario(replace_line(long_mission, 30, "      bearing_sigma: 1e-68"), kFile));
}

TEST(ScenarioBounds, PriorInformationEntriesAndCovariance) {
  // What `vantage plan` used to answer with objective null and status "optimal".
  expect_single_problem(replace_line(kValid, 39, "    information: [[1e308, 1.0], [1.0, 4.0]]"),
                        kFile +
                            ":39: targets[1].information[0][0]: must be within [-5e+149, "
                            "5e+149] (half the 1e+150 bound on the information a mission "
                            "can reach, so that the objective stays finite), got 1e+308");
  // Both off-diagonal entries.
  const ScenarioError off =
      error_for(replace_line(kValid, 35, "    information: [[1.0, -1e200], [-1e200, 4.0]]"));
  ASSERT_EQ(off.problems().size(), 2u) << off.what();
  EXPECT_TRUE(contains(off.problems()[0], "targets[0].information[0][1]: must be within"))
      << off.what();
  EXPECT_TRUE(contains(off.problems()[1], "targets[0].information[1][0]: must be within"))
      << off.what();
  EXPECT_NO_THROW((void)parse_scenario(
      replace_line(kValid, 39, "    information: [[5e149, 1.0], [1.0, 5e149]]"), kFile));
  // Positive definite, but so uncertain that trace(I^-1) = (1 + 1e-310) / 1e-310 overflows.
  expect_single_problem(replace_line(kValid, 39, "    information: [[1.0, 0.0], [0.0, 1e-310]]"),
                        kFile +
                            ":39: targets[1].information: prior covariance trace (a + d) / "
                            "(a d - b^2) = inf must be <= 1e+150");
  // trace(I^-1) = 2 / 1e-151 = 2e151 > 1e150; 2 / 1e-149 is fine.
  expect_single_problem(replace_line(kValid, 39, "    information: [[1e-151, 0.0], [0.0, 1e-151]]"),
                        kFile +
                            ":39: targets[1].information: prior covariance trace (a + d) / "
                            "(a d - b^2) = 2e+151 must be <= 1e+150");
  // 2 / 1e-149 is within that bound, but a prior so flat cannot take the mission's bearings
  // without the filter losing its precision (below).
  expect_single_problem(
      replace_line(kValid, 39, "    information: [[1e-149, 0.0], [0.0, 1e-149]]"),
      kFile + ":39: targets[1].information: its smallest eigenvalue must be >= 6.71e-10");
}

TEST(ScenarioBounds, ListLengthsAsTheBusCarriesThem) {
  std::string robots = "robots:\n";
  for (std::size_t i = 0; i <= scenario_bounds::kMaxListLength; ++i) {
    robots += "  - {id: r" + std::to_string(i) +
              ", pose: [0, 0, 0], speed: 1, max_turn_rate: 0.6, "
              "sensor: {fov: 3, range: 20, bearing_sigma: 0.05}}\n";
  }
  robots.pop_back();  // replace_lines adds the newline
  expect_single_problem(replace_lines(kValid, 14, 30, robots),
                        kFile +
                            ":14: robots: must have at most 4096 entries (the longest "
                            "sequence a DDS sample carries), got 4097");
}

TEST(ScenarioBounds, InMemoryScenariosGetTheSameBounds) {
  Scenario s = parse_scenario(kValid, kFile);
  s.substeps = 1'000'000'000;
  s.robots[0].id = std::string(100, 'x');
  s.robots[1].sensor.bearing_sigma = 1e-300;
  s.targets[1].information(0, 0) = 1e308;
  expect_problems_start_with(problems_of(validate_scenario(s)),
                             {
                                 "substeps: must be <= 1000",
                                 "robots[0].id: must be at most 64 bytes",
                                 "robots[1].sensor.bearing_sigma: must be >= ",
                                 "targets[1].information[0][0]: must be within",
                             });
}

// ------------------------------------------------------------------------------------------
// In-memory validation and look-ups

TEST(ValidateScenario, InMemoryProblemsHaveKeyPathsAndNoFile) {
  Scenario s = parse_scenario(kValid, kFile);
  EXPECT_TRUE(validate_scenario(s).ok()) << validate_scenario(s).message();

  s.robots[1].sensor.bearing_sigma = 0.0;
  s.robots[0].id = "r2";
  s.targets[0].information(1, 0) = 3.0;
  s.robots[0].pose.phi = 4.0;
  s.planner.turn_rate_options = 0;
  s.step_duration = std::nan("");
  const std::vector<std::string> problems = problems_of(validate_scenario(s));
  expect_problems_start_with(
      problems, {
                    "step_duration: must be finite, got nan",
                    "planner.turn_rate_options: must be >= 1, got 0",
                    "robots[0].pose[2]: heading must be in (-pi, pi], got 4",
                    "robots[1].id: duplicate robot id 'r2' (already used by robots[0])",
                    "robots[1].sensor.bearing_sigma: must be > 0, got 0",
                    "targets[0].information: must be symmetric",
                });
  for (const std::string& problem : problems) EXPECT_FALSE(contains(problem, kFile)) << problem;
}

TEST(ValidateScenario, DefaultConstructedScenarioIsInvalid) {
  const std::vector<std::string> problems = problems_of(validate_scenario(Scenario{}));
  EXPECT_FALSE(problems.empty());
  bool robots = false;
  bool targets = false;
  for (const std::string& p : problems) {
    robots = robots || p.rfind("robots: must not be empty", 0) == 0;
    targets = targets || p.rfind("targets: must not be empty", 0) == 0;
  }
  EXPECT_TRUE(robots);
  EXPECT_TRUE(targets);
}

TEST(ScenarioIndex, RobotAndTargetIndexById) {
  const Scenario s = load_scenario(kScenarioDir + "/three-robots.yaml");
  EXPECT_EQ(robot_index(s, "r1"), 0);
  EXPECT_EQ(robot_index(s, "r3"), 2);
  EXPECT_EQ(robot_index(s, "t1"), -1);
  EXPECT_EQ(robot_index(s, ""), -1);
  EXPECT_EQ(target_index(s, "t1"), 0);
  EXPECT_EQ(target_index(s, "t3"), 2);
  EXPECT_EQ(target_index(s, "r1"), -1);
}

}  // namespace
}  // namespace vantage

// ------------------------------------------------------------------------------------------
// ROS 2 robots (docs/ros2.md)

namespace vantage {
namespace {

TEST(ScenarioRobotIo, SimulatedByDefaultRos2WithItsNamespace) {
  const Scenario plain = parse_scenario(kValid, kFile);
  EXPECT_EQ(plain.robots[0].io, RobotIoKind::simulated);
  EXPECT_EQ(ros_namespace_of(plain.robots[0]), "/r1");
  EXPECT_TRUE(ros2_lockstep_refusal(plain).ok());
  const Scenario s = parse_scenario(
      replace_line(kValid, 15, "  - id: r1\n    io: ros2\n    ros_namespace: /fleet/r_1"), kFile);
  EXPECT_EQ(s.robots[0].io, RobotIoKind::ros2);
  EXPECT_EQ(ros_namespace_of(s.robots[0]), "/fleet/r_1");
  EXPECT_EQ(s.robots[1].io, RobotIoKind::simulated);
  const std::string why = ros2_lockstep_refusal(s).message();
  EXPECT_TRUE(
      contains(why, "robots[0] ('r1') is a ROS 2 robot (io: ros2), which runs in real time only"))
      << why;
  // Written back only where not the default, and read back the same.
  const std::string yaml = format_scenario_yaml(s), plain_yaml = format_scenario_yaml(plain);
  EXPECT_EQ(std::count(yaml.begin(), yaml.end(), '\n') -
                std::count(plain_yaml.begin(), plain_yaml.end(), '\n'),
            2);
  const Scenario back = parse_scenario(yaml, kFile);
  EXPECT_EQ(back.robots[0].io, RobotIoKind::ros2);
  EXPECT_EQ(back.robots[0].ros_namespace, "/fleet/r_1");
}

TEST(ScenarioRobotIo, BadIoAndNamespacesAreRefusedNamingTheKey) {
  const ScenarioError io = error_for(replace_line(kValid, 15, "  - id: r1\n    io: ros1"));
  EXPECT_TRUE(contains(io.what(), "robots[0].io: must be one of: simulated, ros2; got 'ros1'"))
      << io.what();
  for (const std::string bad : {"r1", "/", "/r1/", "//r1", "/1r", "/r-1"}) {
    const ScenarioError e =
        error_for(replace_line(kValid, 15, "  - id: r1\n    ros_namespace: \"" + bad + "\""));
    EXPECT_TRUE(contains(e.what(), "robots[0].ros_namespace: ")) << bad << ": " << e.what();
  }
}

}  // namespace
}  // namespace vantage
