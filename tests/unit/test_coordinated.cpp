// Coordinated planning (docs/model.md §6, "Coordinated"): the negotiation's guarantees on
// random problems, checked exactly: never below decentralised, never above the discrete
// optimum, deterministic, the round cap honoured, out-of-turn proposals refused; with a warm
// start (the previous step's plans) as without.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "vantage/model/sym2.hpp"
#include "vantage/planning/coordination.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/problems/random_problems.hpp"

using namespace vantage;
using vantage::testing::random_problem;

namespace {

vantage::testing::RandomProblemOptions up_to_four_robots() {
  vantage::testing::RandomProblemOptions o;
  o.max_robots = 4;
  o.max_targets = 3;
  o.max_plans = 1e6;  // the exact search, not the brute force, is the reference here
  return o;
}

/// (J, tie-break) of `a` at least that of `b`, lexicographically.
bool at_least(const PlanResult& a, const PlanResult& b) {
  return a.objective > b.objective || (a.objective == b.objective && a.tiebreak >= b.tiebreak);
}

/// The plan's sequences at the normal horizon (step multiplier 1): a discrete joint plan.
std::vector<TurnRatePlan> normal_horizon(const PlanResult& r) {
  std::vector<TurnRatePlan> out = r.sequences();
  for (auto& s : out) s.step_multiplier = 1;
  return out;
}

/// Plays a negotiation to its end, every turn here; returns the number of searches (the
/// alone plans, the greedy turns after robot 1's, the descent's turns).
int play(Negotiation& negotiation) {
  int turns = 0;
  for (std::size_t robot = 0; robot < negotiation.problem().robots.size(); ++robot) {
    const PlanResult alone = negotiation.plan_alone(robot, Deadline::none());
    EXPECT_TRUE(alone.ok()) << alone.message;
    EXPECT_TRUE(negotiation.set_alone(robot, alone.robots.at(0)).ok());
    ++turns;
  }
  while (!negotiation.finished()) {
    const std::size_t robot = *negotiation.turn();
    const bool searches = negotiation.state().warm || negotiation.round() > 1 || robot > 0;
    const PlanResult move = negotiation.propose(robot, Deadline::none());
    EXPECT_TRUE(move.ok()) << move.message;
    EXPECT_TRUE(negotiation.accept(robot, move.robots.at(0)).ok());
    if (searches) ++turns;
  }
  return turns;
}

/// Plays a negotiation as the agents do over DDS: one Negotiation per robot, each knowing
/// only its own alone plan, the state handed from robot to robot with every turn. Returns
/// the plans every robot ends with (the finisher's state handed to all).
std::vector<std::vector<RobotPlan>> play_handing_on(const PlanningProblem& p, int rounds,
                                                    int& handovers) {
  const std::size_t n = p.robots.size();
  std::vector<Negotiation> robots;
  for (std::size_t i = 0; i < n; ++i) {
    robots.emplace_back(p, PlanningMethod::eets, rounds);
    const PlanResult alone = robots[i].plan_alone(i, Deadline::none());
    EXPECT_TRUE(robots[i].set_alone(i, alone.robots.at(0)).ok());
  }
  std::size_t holder = 0;
  handovers = 0;
  while (!robots[holder].finished()) {
    while (robots[holder].awaits(holder)) {
      const PlanResult move = robots[holder].propose(holder, Deadline::none());
      EXPECT_TRUE(move.ok()) << move.message;
      EXPECT_TRUE(robots[holder].accept(holder, move.robots.at(0)).ok());
    }
    if (robots[holder].finished()) break;
    const std::size_t next = *robots[holder].turn();
    EXPECT_TRUE(robots[next].restore(robots[holder].state()).ok());
    holder = next;
    ++handovers;
  }
  std::vector<std::vector<RobotPlan>> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (i != holder) {
      EXPECT_TRUE(robots[i].restore(robots[holder].state()).ok());
    }
    EXPECT_TRUE(robots[i].finished());
    out.push_back(robots[i].plans());
  }
  return out;
}

TEST(Coordinated, NeverBelowDecentralisedOnRandomProblems) {
  std::mt19937_64 rng(20261215);
  for (PlanningMethod method : {PlanningMethod::eets, PlanningMethod::eets_sqp}) {
    const auto coordinated = make_planner(PlanningMode::coordinated, method);
    const auto decentralised = make_planner(PlanningMode::decentralised, method);
    for (int trial = 0; trial < 150; ++trial) {
      PlanningProblem p = random_problem(rng, up_to_four_robots());
      if (trial % 2 == 1) p.warm_start = vantage::testing::random_plan(p, rng);
      const PlanResult c = coordinated->plan(p, Deadline::none());
      const PlanResult d = decentralised->plan(p, Deadline::none());
      ASSERT_TRUE(c.ok() && d.ok()) << c.message << d.message;
      EXPECT_TRUE(at_least(c, d)) << "trial " << trial << " (" << to_string(method)
                                  << "): coordinated J " << c.objective << ", decentralised "
                                  << d.objective;
    }
  }
}

TEST(Coordinated, NeverAboveTheDiscreteOptimum) {
  std::mt19937_64 rng(7);
  const auto coordinated = make_planner(PlanningMode::coordinated, PlanningMethod::eets);
  const auto centralised = make_planner(PlanningMode::centralised, PlanningMethod::eets);
  int below = 0;
  for (int trial = 0; trial < 150; ++trial) {
    PlanningProblem p = random_problem(rng, up_to_four_robots());
    if (trial % 2 == 1) p.warm_start = vantage::testing::random_plan(p, rng);
    const PlanResult c = coordinated->plan(p, Deadline::none());
    const PlanResult optimum = centralised->plan(p, Deadline::none());
    ASSERT_TRUE(c.ok() && optimum.ok());
    const double achieved = evaluate_plan(p, normal_horizon(c)).objective;
    EXPECT_LE(achieved, optimum.objective) << "trial " << trial;
    below += achieved < optimum.objective ? 1 : 0;
  }
  // Not a quality threshold: the comparison must be able to fail in both directions.
  RecordProperty("trials_below_optimum", below);
}

TEST(Coordinated, IsDeterministic) {
  std::mt19937_64 rng(99);
  const auto planner = make_planner(PlanningMode::coordinated, PlanningMethod::eets);
  for (int trial = 0; trial < 40; ++trial) {
    const PlanningProblem p = random_problem(rng, up_to_four_robots());
    const PlanResult a = planner->plan(p, Deadline::none());
    const PlanResult b = planner->plan(p, Deadline::none());
    ASSERT_EQ(a.robots.size(), b.robots.size());
    for (std::size_t i = 0; i < a.robots.size(); ++i) {
      EXPECT_EQ(a.robots[i].controls, b.robots[i].controls) << "trial " << trial;
      EXPECT_EQ(a.robots[i].step_multiplier, b.robots[i].step_multiplier);
    }
    EXPECT_EQ(a.objective, b.objective);
    EXPECT_EQ(a.tiebreak, b.tiebreak);
  }
}

TEST(Coordinated, OneRobotPlansExactlyAsDecentralised) {
  std::mt19937_64 rng(3);
  auto o = up_to_four_robots();
  o.max_robots = 1;
  const auto coordinated = make_planner(PlanningMode::coordinated, PlanningMethod::eets);
  const auto decentralised = make_planner(PlanningMode::decentralised, PlanningMethod::eets);
  for (int trial = 0; trial < 30; ++trial) {
    const PlanningProblem p = random_problem(rng, o);
    Negotiation negotiation(p, PlanningMethod::eets, 4);
    EXPECT_EQ(play(negotiation), 1) << "one robot: its alone plan is the answer";
    const PlanResult c = coordinated->plan(p, Deadline::none());
    const PlanResult d = decentralised->plan(p, Deadline::none());
    EXPECT_EQ(c.robots.at(0).controls, d.robots.at(0).controls);
    EXPECT_EQ(c.objective, d.objective);
  }
}

TEST(Coordinated, HonoursTheRoundCap) {
  std::mt19937_64 rng(11);
  auto o = up_to_four_robots();
  for (int trial = 0; trial < 60; ++trial) {
    const PlanningProblem p = random_problem(rng, o);
    const int n = static_cast<int>(p.robots.size());
    for (int rounds : {0, 1, 3}) {
      Negotiation negotiation(p, PlanningMethod::eets, rounds);
      const int turns = play(negotiation);
      // Alone: n searches; greedy: n - 1; then at most `rounds` descent rounds of n turns,
      // and with one round at least the n - 1 robots that never searched against everyone.
      if (n > 1) {
        const int at_least = rounds == 0 ? n + n - 1 : n + n - 1 + n - 1;
        EXPECT_GE(turns, at_least) << "trial " << trial << ", rounds " << rounds;
        if (rounds == 0) {
          EXPECT_EQ(turns, n + n - 1) << "trial " << trial;
        }
        EXPECT_LE(turns, n + n - 1 + rounds * n) << "trial " << trial << ", rounds " << rounds;
        EXPECT_LE(negotiation.round(), rounds + 2);
      }
      if (rounds == 0) {
        EXPECT_EQ(negotiation.improvements(), 0);
      }
    }
  }
}

/// J and tie-break of `plans` with robot `robot`'s plan replaced by its best response to the
/// others' (an independent reimplementation: the others' information added to the prior).
PlanEvaluation with_best_response(const PlanningProblem& p, std::vector<TurnRatePlan> plans,
                                  std::size_t robot) {
  PlanningProblem own = p;
  own.robots = {p.robots[robot]};
  for (std::size_t j = 0; j < p.targets.size(); ++j) {
    Sym2 prior = Sym2::from(p.targets[j].information);
    for (std::size_t l = 0; l < plans.size(); ++l)
      if (l != robot) prior += simulate_sequence(p, l, plans[l]).information[j];
    own.targets[j].information = prior.matrix();
  }
  const PlanResult best =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(own, Deadline::none());
  plans[robot] = {best.robots.at(0).controls, 1};
  return evaluate_plan(p, plans);
}

TEST(Coordinated, EndsWhereNoRobotAloneCanImprove) {
  std::mt19937_64 rng(13);
  const auto planner =
      make_planner(PlanningMode::coordinated, PlanningMethod::eets, kMaxCoordinationRounds);
  for (int trial = 0; trial < 80; ++trial) {
    const PlanningProblem p = random_problem(rng, up_to_four_robots());
    const PlanResult c = planner->plan(p, Deadline::none());
    const PlanEvaluation here = evaluate_plan(p, c.sequences());
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      const PlanEvaluation moved = with_best_response(p, c.sequences(), i);
      const bool better = moved.objective > here.objective ||
                          (moved.objective == here.objective && moved.tiebreak > here.tiebreak);
      EXPECT_FALSE(better) << "trial " << trial << ": robot " << i << " alone would raise J from "
                           << here.objective << " to " << moved.objective;
    }
  }
}

TEST(Coordinated, MoreRoundsNeverLowerJ) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 60; ++trial) {
    const PlanningProblem p = random_problem(rng, up_to_four_robots());
    const PlanResult few =
        make_planner(PlanningMode::coordinated, PlanningMethod::eets, 0)->plan(p, Deadline::none());
    const PlanResult many = make_planner(PlanningMode::coordinated, PlanningMethod::eets, 10)
                                ->plan(p, Deadline::none());
    EXPECT_TRUE(at_least(many, few)) << "trial " << trial;
  }
}

TEST(Coordinated, RefusesProposalsOutOfTurn) {
  std::mt19937_64 rng(5);
  auto o = up_to_four_robots();
  PlanningProblem p;
  do {
    p = random_problem(rng, o);
  } while (p.robots.size() < 3);
  Negotiation negotiation(p, PlanningMethod::eets, 4);
  const RobotPlan first = negotiation.plan_alone(0, Deadline::none()).robots.at(0);
  // A greedy turn needs the robot's alone plan.
  EXPECT_FALSE(negotiation.propose(0, Deadline::none()).ok());
  EXPECT_FALSE(negotiation.accept(0, first).ok());
  RobotPlan short_plan = first;
  short_plan.controls.pop_back();
  EXPECT_FALSE(negotiation.set_alone(1, short_plan).ok()) << "a wrong number of turn rates";
  ASSERT_TRUE(negotiation.set_alone(0, first).ok());
  EXPECT_TRUE(negotiation.accept(0, negotiation.propose(0, Deadline::none()).robots.at(0)).ok());
  EXPECT_FALSE(negotiation.set_alone(0, first).ok()) << "robot 1 has played its greedy turn";
  // Greedy: robot 2 (index 1) plays next, not robot 1 or 3.
  ASSERT_EQ(negotiation.round(), 1);
  EXPECT_EQ(negotiation.turn(), std::optional<std::size_t>{1});
  EXPECT_FALSE(negotiation.accept(2, first).ok());
  EXPECT_FALSE(negotiation.propose(0, Deadline::none()).ok());
  EXPECT_FALSE(negotiation.accept(1, short_plan).ok()) << "a wrong number of turn rates";
}

TEST(Coordinated, HandingTheStateOnGivesThePlannersPlan) {
  // The agents' way (docs/protocol.md, "Coordinated") and the core planner's are one
  // negotiation: same plans bit for bit, every robot ending with the same joint plan.
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 80; ++trial) {
    PlanningProblem p = random_problem(rng, up_to_four_robots());
    if (trial % 2 == 1) p.warm_start = vantage::testing::random_plan(p, rng);
    for (int rounds : {0, 4}) {
      const PlanResult planned =
          make_planner(PlanningMode::coordinated, PlanningMethod::eets, rounds)
              ->plan(p, Deadline::none());
      ASSERT_TRUE(planned.ok()) << planned.message;
      int handovers = 0;
      const auto ends = play_handing_on(p, rounds, handovers);
      for (const auto& plans : ends) {
        ASSERT_EQ(plans.size(), planned.robots.size());
        for (std::size_t i = 0; i < plans.size(); ++i) {
          EXPECT_EQ(plans[i].controls, planned.robots[i].controls)
              << "trial " << trial << ", robot " << i;
          EXPECT_EQ(plans[i].step_multiplier, planned.robots[i].step_multiplier);
        }
      }
      // One handover per turn that moves to another robot: the greedy pass alone n - 1.
      if (p.robots.size() > 1) {
        EXPECT_GE(handovers, static_cast<int>(p.robots.size()) - 1);
      }
    }
  }
}

TEST(Coordinated, WarmFromItsOwnResultEndsAfterOnePass) {
  // A negotiation that ended by itself is a local optimum: started warm from it, every
  // robot's greedy search finds nothing better, so one pass ends it with the same plans.
  std::mt19937_64 rng(31);
  const auto planner =
      make_planner(PlanningMode::coordinated, PlanningMethod::eets, kMaxCoordinationRounds);
  int tried = 0;
  for (int trial = 0; trial < 80; ++trial) {
    PlanningProblem p = random_problem(rng, up_to_four_robots());
    const PlanResult cold = planner->plan(p, Deadline::none());
    ASSERT_TRUE(cold.ok()) << cold.message;
    // The zero-information rule's plans are not kept by a warm turn (they steer a robot that
    // sees nothing): left out.
    if (std::any_of(cold.robots.begin(), cold.robots.end(), [](const RobotPlan& r) {
          return r.step_multiplier > 1 || r.turned_to_nearest;
        }))
      continue;
    ++tried;
    for (const RobotPlan& r : cold.robots) p.warm_start.push_back({r.controls, 1});
    Negotiation warm(p, PlanningMethod::eets, kMaxCoordinationRounds);
    ASSERT_TRUE(warm.state().warm);
    const int searches = play(warm);
    EXPECT_EQ(searches, 2 * static_cast<int>(p.robots.size()))
        << "trial " << trial << ": the alone plans and one pass";
    for (std::size_t i = 0; i < p.robots.size(); ++i)
      EXPECT_EQ(warm.plans()[i].controls, cold.robots[i].controls)
          << "trial " << trial << ", robot " << i;
  }
  EXPECT_GT(tried, 40);
}

TEST(Coordinated, WarmStoppedAtOnceGivesTheAlonePlans) {
  // A warm plan is no plan of this state (it may enter a no-go zone): a robot whose greedy
  // turn did not come has its alone plan, as when cold.
  std::mt19937_64 rng(32);
  for (int trial = 0; trial < 40; ++trial) {
    PlanningProblem p = random_problem(rng, up_to_four_robots());
    p.warm_start = vantage::testing::random_plan(p, rng);
    const PlanResult stopped = make_planner(PlanningMode::coordinated, PlanningMethod::eets)
                                   ->plan(p, Deadline::in(std::chrono::nanoseconds(0)));
    const PlanResult alone =
        make_planner(PlanningMode::decentralised, PlanningMethod::eets)->plan(p, Deadline::none());
    ASSERT_TRUE(stopped.ok() && alone.ok()) << stopped.message;
    EXPECT_EQ(stopped.status, PlanStatus::stopped);
    for (std::size_t i = 0; i < p.robots.size(); ++i)
      EXPECT_EQ(stopped.robots[i].controls, alone.robots[i].controls)
          << "trial " << trial << ", robot " << i;
  }
}

TEST(Coordinated, RestoreRefusesInconsistentStates) {
  std::mt19937_64 rng(8);
  PlanningProblem p;
  do {
    p = random_problem(rng, up_to_four_robots());
  } while (p.robots.size() < 3);
  Negotiation source(p, PlanningMethod::eets, 4);
  const RobotPlan alone = source.plan_alone(0, Deadline::none()).robots.at(0);
  ASSERT_TRUE(source.set_alone(0, alone).ok());
  ASSERT_TRUE(source.accept(0, source.propose(0, Deadline::none()).robots.at(0)).ok());
  const NegotiationState good = source.state();
  Negotiation target(p, PlanningMethod::eets, 4);
  auto refused = [&](NegotiationState s) {
    const Status why = target.restore(std::move(s));
    return why.code() == StatusCode::invalid_input && !why.message().empty();
  };
  NegotiationState s = good;
  s.current.pop_back();
  EXPECT_TRUE(refused(s)) << "a plan too few";
  s = good;
  s.current[0].controls.clear();
  EXPECT_TRUE(refused(s)) << "robot 1 played and has no plan";
  s = good;
  s.current[2] = alone;
  EXPECT_TRUE(refused(s)) << "robot 3 has a plan before its greedy turn";
  s = good;
  s.current[0].controls.push_back(0.0);
  EXPECT_TRUE(refused(s)) << "a wrong number of turn rates";
  s = good;
  s.round = 7;
  EXPECT_TRUE(refused(s)) << "beyond the round cap";
  s = good;
  s.turn = 3;
  EXPECT_TRUE(refused(s)) << "no robot 4";
  s = good;
  s.improvements = 1;
  EXPECT_TRUE(refused(s)) << "more improvements than moves";
  s = good;
  s.searched_at[1] = 5;
  EXPECT_TRUE(refused(s)) << "a search after the last move";
  s = good;
  s.moves = 1;
  EXPECT_TRUE(refused(s)) << "a cold greedy turn is no move";
  s = good;
  s.warm = true;
  EXPECT_TRUE(refused(s)) << "warm, and robots 2 and 3 have no plan";
  EXPECT_EQ(target.turn(), std::optional<std::size_t>{0})
      << "a refused state leaves the negotiation as it was";
  EXPECT_TRUE(target.restore(good).ok());
  EXPECT_EQ(target.turn(), std::optional<std::size_t>{1});
  EXPECT_EQ(target.plans()[0].controls, alone.controls);

  // Warm: every robot has its warm plan from the start, and each greedy turn is a move.
  p.warm_start = vantage::testing::random_plan(p, rng);
  Negotiation warm_source(p, PlanningMethod::eets, 4);
  ASSERT_TRUE(warm_source.set_alone(0, alone).ok());
  ASSERT_TRUE(warm_source.accept(0, warm_source.propose(0, Deadline::none()).robots.at(0)).ok());
  const NegotiationState warm_good = warm_source.state();
  ASSERT_TRUE(warm_good.warm);
  ASSERT_EQ(warm_good.moves, 1);
  s = warm_good;
  s.current[2].controls.clear();
  EXPECT_TRUE(refused(s)) << "warm, and robot 3 has no plan";
  s = warm_good;
  s.moves = 0;
  EXPECT_TRUE(refused(s)) << "a warm greedy turn is a move";
  s = warm_good;
  s.warm = false;
  EXPECT_TRUE(refused(s)) << "cold, and robot 3 has a plan before its greedy turn";
  EXPECT_TRUE(target.restore(warm_good).ok())
      << "a cold negotiation takes the warm state robot 1 handed on";
  EXPECT_TRUE(target.state().warm);
}

}  // namespace
