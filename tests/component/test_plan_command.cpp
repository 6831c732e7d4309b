// `vantage plan` (cli/src/plan_command.cpp) never writes a non-finite objective (JSON would
// say null next to status "optimal"), and the command-line overrides keep the scenario's
// bounds (docs/scenario.md).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/analysis/trials.hpp"
#include "vantage/cli/plan_command.hpp"
#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/io/scenario_writer.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/planning/reference_search.hpp"
#include "vantage/problems/scenario_problems.hpp"

namespace vantage::cli {
namespace {

const std::string kDefault = std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

/// The default scenario with `pattern` replaced by `replacement`, written to a temporary file.
std::string variant(const std::string& name, const std::string& pattern,
                    const std::string& replacement) {
  const std::string original = read_text(kDefault);
  const std::string text = std::regex_replace(original, std::regex(pattern), replacement);
  EXPECT_NE(text, original) << "no '" << pattern << "' in " << kDefault;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("vantage-plan-" + name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(PlanCommand, NonFiniteObjectiveIsNeverWritten) {
  const Scenario scenario = load_scenario(kDefault);
  const PlanningProblem problem = vantage::testing::default_problem();
  PlanResult result =
      make_planner(scenario.planner.mode, scenario.planner.method)->plan(problem, Deadline::none());
  ASSERT_TRUE(result.ok());
  EXPECT_NO_THROW((void)plan_json(scenario, problem, result));
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    PlanResult objective = result;
    objective.objective = bad;
    EXPECT_THROW((void)plan_json(scenario, problem, objective), std::runtime_error) << bad;
    PlanResult tiebreak = result;
    tiebreak.tiebreak = bad;
    EXPECT_THROW((void)plan_json(scenario, problem, tiebreak), std::runtime_error) << bad;
  }
}

TEST(PlanCommand, ScenariosAtTheInformationBoundsPlanFiniteOrFail) {
  // Accepted scenarios at the edges of the information bounds (the smallest sigma, the
  // largest and the smallest prior entries), for every objective: either a plan with
  // finite numbers, or a failure saying why; never JSON null next to status "optimal".
  const std::string cases[][2] = {
      {"bearing_sigma: 0.05 ", "bearing_sigma: 1.97e-6 "},
      {R"(\[\[1\.0, 1\.0\], \[1\.0, 4\.0\]\])", "[[5e149, 1.0], [1.0, 5e149]]"},
      {R"(\[\[1\.0, 1\.0\], \[1\.0, 4\.0\]\])", "[[6.71e-10, 0.0], [0.0, 6.71e-10]]"},
  };
  for (const char* objective : {"min_eig", "logdet", "trace_cov"}) {
    for (const auto& [pattern, replacement] : cases) {
      SCOPED_TRACE(std::string(objective) + " with " + replacement);
      const std::string path = variant(objective, pattern, replacement);
      PlannerOverrides overrides;
      overrides.objective = objective;
      try {
        const auto json = nlohmann::json::parse(run_plan(path, overrides, std::nullopt));
        ASSERT_TRUE(json["objective"].is_number()) << json.dump();
        ASSERT_TRUE(json["tiebreak"].is_number()) << json.dump();
        EXPECT_EQ(json["status"], "optimal");
      } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
      }
      std::filesystem::remove(path);
    }
  }
}

TEST(PlanCommand, BoundAndGapSayHowFarFromTheOptimum) {
  const auto exact = nlohmann::json::parse(run_plan(kDefault, {}, std::nullopt));
  EXPECT_EQ(exact["status"], "optimal");
  EXPECT_EQ(exact["bound"], exact["objective"]) << exact.dump();
  EXPECT_EQ(exact["gap"], 0.0) << exact.dump();
  vantage::PlanningOptions budget;
  budget.node_budget = 20;
  for (const int threads : {1, 2}) {
    budget.threads = threads;
    const auto stopped = nlohmann::json::parse(run_plan(kDefault, {}, std::nullopt, budget));
    EXPECT_EQ(stopped["status"], "stopped") << stopped.dump();
    EXPECT_GE(stopped["bound"].get<double>(), exact["objective"].get<double>()) << stopped.dump();
    EXPECT_EQ(stopped["gap"].get<double>(),
              stopped["bound"].get<double>() - stopped["objective"].get<double>());
  }
  vantage::PlanningOptions threads;
  threads.threads = 2;
  auto parallel = nlohmann::json::parse(run_plan(kDefault, {}, std::nullopt, threads));
  auto one = exact;
  for (auto* j : {&parallel, &one}) {
    j->erase("seconds");
    j->erase("evaluations");
  }
  EXPECT_EQ(parallel.dump(), one.dump()) << "threads must not change the plan";
  PlannerOverrides decentralised;
  decentralised.mode = "decentralised";
  const auto alone = nlohmann::json::parse(run_plan(kDefault, decentralised, std::nullopt));
  EXPECT_TRUE(alone["bound"].is_null()) << "no joint search, no joint bound: " << alone.dump();
  EXPECT_TRUE(alone["gap"].is_null()) << alone.dump();
}

/// The message of the std::invalid_argument `vantage plan` refuses `overrides` with, or "".
std::string refusal(const PlannerOverrides& overrides) {
  try {
    (void)run_plan(kDefault, overrides, std::nullopt);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST(PlanCommand, OverridesKeepTheScenarioBounds) {
  PlannerOverrides options;
  options.turn_rate_options = 130;
  EXPECT_NE(refusal(options).find("planner.turn_rate_options: must be <= 129"), std::string::npos)
      << refusal(options);
  PlannerOverrides lookahead;
  lookahead.lookahead = 20;  // 3^20 sequences per robot
  EXPECT_NE(refusal(lookahead).find("planner.lookahead: turn_rate_options^lookahead"),
            std::string::npos)
      << refusal(lookahead);
  PlannerOverrides fine;
  fine.turn_rate_options = 129;
  fine.lookahead = 1;
  EXPECT_EQ(refusal(fine), "");
}

// Issue 21: the paper's Table II, N_omega = 129, through `vantage plan --options 129`: on
// one robot with N = 2 (the paper's setting, 129^2 sequences) the plan is the brute force's,
// bit for bit, on Table II trials of `vantage compare`.
TEST(PlanCommand, Options129OnOneRobotEqualsTheBruteForce) {
  TrialOptions table2;
  table2.robots = 1;
  table2.targets = 1;
  table2.lookahead = 2;
  const auto path = std::filesystem::temp_directory_path() / "vantage-plan-options-129.yaml";
  PlannerOverrides overrides;
  overrides.turn_rate_options = 129;
  int turned = 0;
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE("Table II trial " + std::to_string(trial));
    Scenario scenario = generate_trial(table2, 1, trial).value();
    write_scenario(scenario, path.string(), "Table II trial (test_plan_command)");
    const auto json = nlohmann::json::parse(run_plan(path.string(), overrides, std::nullopt));
    EXPECT_EQ(json["status"], "optimal") << json.dump();

    scenario.planner.turn_rate_options = 129;
    const PlanningProblem problem =
        make_problem(scenario, {scenario.robots.front().pose}, initial_state(scenario));
    const ReferenceResult brute = reference_search(problem);
    EXPECT_EQ(brute.plans, 129u * 129u);
    EXPECT_EQ(json["objective"].get<double>(), brute.objective) << json.dump();
    EXPECT_EQ(json["tiebreak"].get<double>(), brute.tiebreak) << json.dump();
    const auto controls = json["controls"]["r1"].get<std::vector<double>>();
    ASSERT_EQ(controls.size(), 2u);
    const double max_rate = scenario.robots.front().max_turn_rate;
    for (std::size_t s = 0; s < 2; ++s) {
      EXPECT_EQ(controls[s], turn_rate_option(brute.options[0][s], 129, max_rate)) << s;
      if (brute.options[0][s] % 64 != 0) ++turned;  // not one of the N_omega = 3 options
    }
  }
  EXPECT_GT(turned, 0) << "some plan must use a turn rate N_omega = 3 does not have";
  std::filesystem::remove(path);
}

// The guard on search size holds at N_omega = 129 as at 3: two robots at N = 3 (129^6 joint
// plans) are refused without a time limit, naming the ways out; N = 4 (129^4 sequences per
// robot) is refused by the scenario's bound.
TEST(PlanCommand, Options129KeepTheSearchSizeGuard) {
  PlannerOverrides overrides;
  overrides.turn_rate_options = 129;
  const std::string why = refusal(overrides);
  EXPECT_NE(why.find("129^(3*2)"), std::string::npos) << why;
  EXPECT_NE(why.find("--deadline"), std::string::npos) << why;
  overrides.lookahead = 4;
  EXPECT_NE(refusal(overrides).find("turn_rate_options^lookahead"), std::string::npos)
      << refusal(overrides);
}

}  // namespace
}  // namespace vantage::cli
