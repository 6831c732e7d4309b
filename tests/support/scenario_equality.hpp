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
  EXPECT_TRUE(a.planner == b.planner)
      << "planner settings (defaulted ==: every one, coordination_rounds too)";
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i)
    EXPECT_EQ(a.robots[i], b.robots[i]) << "robot " << i;
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i)
    EXPECT_TRUE(a.targets[i] == b.targets[i]) << "target " << i;
}

}  // namespace vantage::test
