// Wall time of ONE plan at k = 0 (docs/model.md §6), for the reference layouts:
//   n = 2: scenarios/default.yaml, n = 3: scenarios/three-robots.yaml (both read from the
//   files), n = 4: the latter plus a fourth robot and target (two variants, see `Fourth`).
//   N = 3 everywhere.
// Counters: `evaluations` (leaf plans evaluated, PlanResult::evaluations) and `objective`
// (J of the plan), so a speed-up can be checked not to change the answer.
// Targets (one core): N_omega = 3 <= 10 us, N_omega = 9 <= 0.5 ms, n = 4 <= 1 ms,
// EETS + SQP <= 10 ms. The brute-force case is the naive baseline (every joint plan
// re-simulated with evaluate_plan), for the speed-up.

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "candidate_tree.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/problems/random_problems.hpp"
#include "vantage/problems/scenario_problems.hpp"

namespace {

using namespace vantage;

TargetBelief target(const std::string& id, double x, double y, double ixx, double ixy, double iyy) {
  TargetBelief t;
  t.id = id;
  t.estimate = {x, y};
  t.information << ixx, ixy, ixy, iyy;
  return t;
}

enum class Fourth {
  /// r4 enters from the east, heading west, and sees t2 (the target that binds J for
  /// n = 2, 3) and its own t4: all four robots matter and the joint search is hard.
  east,
  /// r4 stacked above r2 with its own t4 up-field; it cannot see t2, which keeps binding J
  /// at its n = 2 value, so the branch and bound prunes almost everything.
  stacked,
};

/// The k = 0 problem of the reference layouts with `robots` robots and as many targets
/// (n = 2: default.yaml, n = 3: three-robots.yaml, n = 4: plus a fourth robot and target).
PlanningProblem layout(int robots, int turn_rate_options, Fourth fourth = Fourth::east) {
  PlanningProblem p =
      vantage::testing::scenario_problem(robots == 2 ? "default.yaml" : "three-robots.yaml");
  p.turn_rate_options = turn_rate_options;
  if (robots == 4) {
    PlanningRobot r4 = p.robots[0];  // the same robot type as the others
    r4.spec.id = "r4";
    r4.pose = fourth == Fourth::east ? Pose{32.0, 18.0, kPi} : Pose{0.0, 27.0, -0.3};
    r4.spec.pose = r4.pose;
    p.robots.push_back(r4);
    p.targets.push_back(fourth == Fourth::east ? target("t4", 27.0, 3.0, 1.5, 0.3, 2.0)
                                               : target("t4", 15.0, 23.0, 1.5, 0.3, 2.0));
  }
  return p;
}

/// n robots of default.yaml's type on a circle of radius 20 about the origin, heading
/// anticlockwise along it, and n targets between them at radius 10 to 16 with unequal priors
/// (n = 8: the thread benchmark's large case).
PlanningProblem ring_layout(int robots, int turn_rate_options) {
  const PlanningProblem base = vantage::testing::scenario_problem("default.yaml");
  PlanningProblem p = base;
  p.turn_rate_options = turn_rate_options;
  p.robots.clear();
  p.targets.clear();
  for (int i = 0; i < robots; ++i) {
    const double a = 2.0 * kPi * i / robots;
    PlanningRobot r = base.robots[0];
    r.spec.id = "r" + std::to_string(i + 1);
    r.pose = Pose{20.0 * std::cos(a), 20.0 * std::sin(a), a + 0.5 * kPi};
    r.spec.pose = r.pose;
    p.robots.push_back(r);
    const double b = a + kPi / robots;
    const double d = 10.0 + 3.0 * (i % 3);  // uneven, so that one target binds J and bounds prune
    p.targets.push_back(target("t" + std::to_string(i + 1), d * std::cos(b), d * std::sin(b),
                               1.0 + 0.4 * i, 0.3, 2.0 + 0.25 * i));
  }
  return p;
}

void run_planner(benchmark::State& state, PlanningMode mode, PlanningMethod method,
                 const PlanningProblem& problem, const PlanningOptions& options = {}) {
  const auto planner = make_planner(mode, method, options);
  PlanResult result;
  for (auto _ : state) {
    result = planner->plan(problem, Deadline::none());
    benchmark::DoNotOptimize(result);
  }
  if (!result.ok()) state.SkipWithError(result.message.c_str());
  state.counters["evaluations"] = benchmark::Counter(static_cast<double>(result.evaluations));
  state.counters["objective"] = benchmark::Counter(result.objective);
  state.SetLabel(to_string(result.status));
}

void run_planner(benchmark::State& state, PlanningMode mode, PlanningMethod method, int robots,
                 int turn_rate_options, Fourth fourth = Fourth::east) {
  run_planner(state, mode, method, layout(robots, turn_rate_options, fourth));
}

void BM_Eets_n2_K3(benchmark::State& s) {
  run_planner(s, PlanningMode::centralised, PlanningMethod::eets, 2, 3);
}
/// n = 2 with r2 turned by 0.3 rad: the robots' trees share no heading runs (in the default
/// layout both start at heading 0 and the second tree reuses the first one's cos/sin).
void BM_Eets_n2_K3_other_heading(benchmark::State& state) {
  PlanningProblem problem = layout(2, 3);
  problem.robots[1].pose.phi = 0.3;
  run_planner(state, PlanningMode::centralised, PlanningMethod::eets, problem);
}
void BM_Eets_n2_K9(benchmark::State& s) {
  run_planner(s, PlanningMode::centralised, PlanningMethod::eets, 2, 9);
}
void BM_Eets_n3_K3(benchmark::State& s) {
  run_planner(s, PlanningMode::centralised, PlanningMethod::eets, 3, 3);
}
void BM_Eets_n4_K3(benchmark::State& s) {
  run_planner(s, PlanningMode::centralised, PlanningMethod::eets, 4, 3);
}
void BM_Eets_n4_K3_stacked(benchmark::State& s) {
  run_planner(s, PlanningMode::centralised, PlanningMethod::eets, 4, 3, Fourth::stacked);
}
/// The exact search on `threads` threads (the same plan as one thread): n = 4 of the
/// reference layout (range(0) = 4) or the n = 8 ring (range(0) = 8), range(1) threads.
void BM_Eets_threads(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  PlanningOptions options;
  options.threads = static_cast<int>(state.range(1));
  run_planner(state, PlanningMode::centralised, PlanningMethod::eets,
              robots == 4 ? layout(4, 3) : ring_layout(robots, 3), options);
}
void BM_EetsSqp_n2_K3(benchmark::State& s) {
  run_planner(s, PlanningMode::centralised, PlanningMethod::eets_sqp, 2, 3);
}
void BM_Decentralised_Eets_n2_K3(benchmark::State& s) {
  run_planner(s, PlanningMode::decentralised, PlanningMethod::eets, 2, 3);
}
void BM_Decentralised_EetsSqp_n2_K3(benchmark::State& s) {
  run_planner(s, PlanningMode::decentralised, PlanningMethod::eets_sqp, 2, 3);
}

/// One robot's candidate tree alone (detail::build_candidates, r1 of the default layout):
/// the part of a plan that is not the joint search.
void BM_BuildCandidates(benchmark::State& state) {
  const PlanningProblem problem = layout(2, static_cast<int>(state.range(0)));
  std::size_t count = 0;
  for (auto _ : state) {
    const detail::CandidateSet set = detail::build_candidates(problem, 0, 1);
    count = set.count;
    benchmark::DoNotOptimize(set.information.data());
  }
  state.counters["sequences"] = benchmark::Counter(static_cast<double>(count));
}

/// The naive baseline: every one of the 3^6 joint plans re-simulated from scratch.
void BM_BruteForce_n2_K3(benchmark::State& state) {
  const PlanningProblem problem = layout(2, 3);
  vantage::testing::BruteForceResult result;
  for (auto _ : state) {
    result = vantage::testing::brute_force(problem);
    benchmark::DoNotOptimize(result);
  }
  state.counters["evaluations"] = benchmark::Counter(static_cast<double>(result.plans));
  state.counters["objective"] = benchmark::Counter(result.objective);
}

}  // namespace

BENCHMARK(BM_Eets_n2_K3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Eets_n2_K3_other_heading)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Eets_n2_K9)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Eets_n3_K3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Eets_n4_K3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Eets_n4_K3_stacked)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Eets_threads)
    ->Args({4, 1})
    ->Args({4, 2})
    ->Args({8, 1})
    ->Args({8, 2})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EetsSqp_n2_K3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Decentralised_Eets_n2_K3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Decentralised_EetsSqp_n2_K3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuildCandidates)->Arg(3)->Arg(9)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BruteForce_n2_K3)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
