#pragma once
// Test helper: two scenarios equal in every field, bit for bit (the loader's `source` aside).

#include <gtest/gtest.h>

#include "vantage/model/types.hpp"

namespace vantage::test {

inline void expect_same_scenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.step_duration, b.step_duration);
  EXPECT_EQ(a.substeps, b.substeps);
  EXPECT_EQ(a.no_go_radius, b.no_go_radius);
  EXPECT_EQ(a.planner.mode, b.planner.mode);
  EXPECT_EQ(a.planner.method, b.planner.method);
  EXPECT_EQ(a.planner.lookahead, b.planner.lookahead);
  EXPECT_EQ(a.planner.turn_rate_options, b.planner.turn_rate_options);
  EXPECT_EQ(a.planner.max_step_multiplier, b.planner.max_step_multiplier);
  EXPECT_EQ(a.planner.objective, b.planner.objective);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i)
    EXPECT_EQ(a.robots[i], b.robots[i]) << "robot " << i;
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    EXPECT_EQ(a.targets[i].id, b.targets[i].id);
    EXPECT_EQ(a.targets[i].position, b.targets[i].position) << "target " << i;
    EXPECT_EQ(a.targets[i].estimate, b.targets[i].estimate) << "target " << i;
    EXPECT_EQ(a.targets[i].information, b.targets[i].information) << "target " << i;
  }
}

}  // namespace vantage::test
