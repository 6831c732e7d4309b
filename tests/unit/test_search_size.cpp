// The exact-search size and its budget (common/planning/include/vantage/planning/search_size.hpp,
// docs/model.md §6 "Search size"): what is refused, what is not, and what the refusal says.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "vantage/io/scenario.hpp"
#include "vantage/planning/search_size.hpp"

namespace vantage {
namespace {

const std::string kScenarioDir = std::string(VANTAGE_SOURCE_DIR) + "/scenarios";

/// The default scenario with `robots` copies of its first robot, `mode`.
Scenario with_robots(std::size_t robots, PlanningMode mode) {
  Scenario s = load_scenario(kScenarioDir + "/default.yaml");
  const RobotSpec first = s.robots.front();
  s.robots.clear();
  for (std::size_t i = 0; i < robots; ++i) {
    RobotSpec r = first;
    r.id = "r" + std::to_string(i + 1);
    s.robots.push_back(r);
  }
  s.planner.mode = mode;
  return s;
}

TEST(SearchSize, JointPlansAreTheProductOfEveryRobotsSequences) {
  EXPECT_EQ(exact_joint_plans(3, 3, 2), 729.0);
  EXPECT_EQ(exact_joint_plans(9, 3, 2), 531441.0);
  EXPECT_EQ(exact_joint_plans(3, 3, 1), 27.0);
  EXPECT_DOUBLE_EQ(exact_joint_plans(3, 3, 16), std::pow(27.0, 16));  // beyond every integer type
}

TEST(SearchSize, BudgetAdmitsSixRobotsAndRefusesSevenAtTheDefaultGrid) {
  EXPECT_TRUE(within_exact_search_budget(exact_joint_plans(3, 3, 6)));
  EXPECT_FALSE(within_exact_search_budget(exact_joint_plans(3, 3, 7)));
  EXPECT_TRUE(within_exact_search_budget(kExactSearchBudget));
  EXPECT_FALSE(
      within_exact_search_budget(std::nextafter(kExactSearchBudget, 2 * kExactSearchBudget)));
}

TEST(SearchSize, CentralisedBeyondTheBudgetIsRefusedWithTheWaysOut) {
  EXPECT_TRUE(exact_search_refusal(with_robots(6, PlanningMode::centralised)).ok());
  const std::string why =
      exact_search_refusal(with_robots(16, PlanningMode::centralised)).message();
  ASSERT_FALSE(why.empty());
  for (const char* named : {"3^(3*16)", "8e+22", "1e+09", "--deadline", "--plan-budget",
                            "mode: coordinated", "--mode decentralised", "docs/model.md"})
    EXPECT_NE(why.find(named), std::string::npos) << named << " not in: " << why;
}

TEST(SearchSize, ModesThatPlanPerRobotAreNeverRefused) {
  EXPECT_TRUE(exact_search_refusal(with_robots(16, PlanningMode::decentralised)).ok());
}

TEST(SearchSize, NoShippedScenarioIsRefusedInItsOwnMode) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kScenarioDir)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".yaml" && ext != ".json") continue;
    ++files;
    EXPECT_TRUE(exact_search_refusal(load_scenario(entry.path().string())).ok()) << entry.path();
  }
  EXPECT_GE(files, 9);
}

}  // namespace
}  // namespace vantage
