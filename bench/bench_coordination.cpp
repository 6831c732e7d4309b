// How much of the centralised-vs-decentralised gap in J coordinated planning closes
// (docs/model.md §6, "Coordinated"): the fraction
// (J_coordinated - J_decentralised) / (J_centralised - J_decentralised) where centralised is
// tractable (2 to 4 robots), per robot count and descent-round cap, over two sets of states:
//   - random problems (vantage/problems/random_problems.hpp: small random layouts, horizons and
//     option counts, no-go zones);
//   - mission states: every 4th step of coordinated in-process missions (`vantage sim`) of
//     heterogeneous `vantage compare` trials (N = 3, N_omega = 3, 3 targets), each with the
//     warm start its agents negotiated from (the step before's plans, shifted by one).
// With --scenario FILE instead: that scenario's coordinated mission (in process), and per step
// the turns its negotiation took (each is a message from robot to robot over DDS) with the
// warm start, as the agents play it, and cold, from the greedy pass alone; and the mission's
// final J (min over the targets of lambda_min).
// A plain program printing tables; not a test (it measures, it asserts nothing). Run by hand:
//   ./build/bin/vantage_bench_coordination [--states N] [--missions M] [--seed S]
//   ./build/bin/vantage_bench_coordination --scenario scenarios/sixteen-robots.yaml
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/analysis/trials.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/io/record.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/problems/random_problems.hpp"
#include "vantage/problems/record_problem.hpp"

using namespace vantage;

namespace {

struct Closure {
  int states = 0;  ///< states with a gap
  int fully = 0;   ///< of which the gap is closed completely
  double sum = 0.0;
  double worst = 1.0;
  void add(double f) {
    ++states;
    sum += f;
    worst = std::min(worst, f);
    if (f >= 1.0) ++fully;
  }
};

int usage() {
  std::fprintf(
      stderr,
      "usage: vantage_bench_coordination [--states N (random, per robot count, default 200)] "
      "[--missions M (per robot count, default 6)] [--seed S]\n       vantage_bench_coordination "
      "--scenario FILE\n");
  return 2;
}

const std::vector<int> kRoundCaps = {0, 1, kDefaultCoordinationRounds, 10};

/// Adds the state's gap closure per round cap to `per_cap`; false if it has no gap.
bool measure(const PlanningProblem& p, std::vector<Closure>& per_cap) {
  const double optimum = make_planner(PlanningMode::centralised, PlanningMethod::eets)
                             ->plan(p, Deadline::none())
                             .objective;
  const double alone = make_planner(PlanningMode::decentralised, PlanningMethod::eets)
                           ->plan(p, Deadline::none())
                           .objective;
  const double gap = optimum - alone;
  if (!(gap > 1e-12 * std::max(1.0, std::fabs(optimum)))) return false;  // nothing to close
  for (std::size_t c = 0; c < kRoundCaps.size(); ++c) {
    const double j = make_planner(PlanningMode::coordinated, PlanningMethod::eets, kRoundCaps[c])
                         ->plan(p, Deadline::none())
                         .objective;
    per_cap[c].add((j - alone) / gap);
  }
  return true;
}

void print_table(const char* title, std::map<int, std::vector<Closure>>& by_n,
                 std::map<int, int>& drawn) {
  std::printf(
      "\n%s\n\n| robots | states with a gap (of) | rounds | mean | worst | gap fully closed |\n"
      "|---|---|---|---|---|---|\n",
      title);
  std::vector<Closure> all(kRoundCaps.size());
  for (const auto& [n, per_cap] : by_n) {
    for (std::size_t c = 0; c < kRoundCaps.size(); ++c) {
      const Closure& x = per_cap[c];
      std::printf("| %d | %d (%d) | %d | %.1f %% | %.1f %% | %d |\n", n, x.states, drawn[n],
                  kRoundCaps[c], 100.0 * x.sum / std::max(1, x.states), 100.0 * x.worst, x.fully);
      all[c].states += x.states;
      all[c].sum += x.sum;
      all[c].worst = std::min(all[c].worst, x.worst);
      all[c].fully += x.fully;
    }
  }
  for (std::size_t c = 0; c < kRoundCaps.size(); ++c)
    std::printf("| 2-4 | %d | %d | %.1f %% | %.1f %% | %d |\n", all[c].states, kRoundCaps[c],
                100.0 * all[c].sum / std::max(1, all[c].states), 100.0 * all[c].worst,
                all[c].fully);
}

}  // namespace

/// The turns (searches after the alone plans) of the coordinated planner's negotiation.
int negotiation_turns(const Scenario& s, const PlanningProblem& p) {
  const PlanResult r =
      make_planner(PlanningMode::coordinated, s.planner.method, s.planner.coordination_rounds)
          ->plan(p, Deadline::none());
  // "the robots planned in turn: T turns, ...": T counts the alone plans too.
  const std::string prefix = "the robots planned in turn: ";
  if (r.message.rfind(prefix, 0) != 0)
    throw std::runtime_error("unexpected planner message: " + r.message);
  return std::stoi(r.message.substr(prefix.size())) - static_cast<int>(p.robots.size());
}

int mission_turns(const std::string& file) {
  Scenario s = load_scenario(file);
  s.planner.mode = PlanningMode::coordinated;
  const std::vector<RecordLine> record = vantage::cli::simulate(s);
  double warm = 0.0, cold = 0.0;
  int steps = 0;
  for (std::size_t k = 0; k < record.size(); ++k) {
    if (!record[k].plan) continue;
    const PlanningProblem p = vantage::testing::problem_of(s, record[k]);
    cold += negotiation_turns(s, p);
    warm += negotiation_turns(s, k == 0 ? p : vantage::testing::with_warm_start(p, record[k - 1]));
    ++steps;
  }
  double final_j = std::numeric_limits<double>::infinity();
  for (const auto& t : record.back().targets) final_j = std::min(final_j, min_eigenvalue(t));
  std::printf(
      "%s (%zu robots, %d planned steps, rounds cap %d): turns per step %.1f warm (as the agents "
      "play it), "
      "%.1f cold; final J %.4f\n",
      file.c_str(), s.robots.size(), steps, s.planner.coordination_rounds,
      warm / std::max(1, steps), cold / std::max(1, steps), final_j);
  return 0;
}

int main(int argc, char** argv) {
  int states_per_n = 200;
  int missions_per_n = 6;
  unsigned long long seed = 42;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scenario" && i + 1 < argc) return mission_turns(argv[i + 1]);
    if (arg == "--states" && i + 1 < argc) {
      states_per_n = std::atoi(argv[++i]);
    } else if (arg == "--missions" && i + 1 < argc) {
      missions_per_n = std::atoi(argv[++i]);
    } else if (arg == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      return usage();
    }
  }
  if (states_per_n < 1 || missions_per_n < 0) return usage();
  std::printf(
      "Gap closed by coordinated planning: (J_coord - J_dec) / (J_central - J_dec), seed %llu\n",
      seed);

  std::map<int, std::vector<Closure>> random_by_n;
  std::map<int, int> random_drawn;
  std::mt19937_64 rng(seed);
  vantage::testing::RandomProblemOptions o;
  o.max_robots = 4;
  o.max_targets = 3;
  o.max_plans = 2e7;  // the exact search is the reference, not the brute force
  for (int n = 2; n <= 4; ++n) {
    random_by_n[n].resize(kRoundCaps.size());
    while (random_by_n[n][0].states < states_per_n) {
      const PlanningProblem p = vantage::testing::random_problem(rng, o);
      if (static_cast<int>(p.robots.size()) != n) continue;
      ++random_drawn[n];
      measure(p, random_by_n[n]);
    }
  }
  print_table("Random problems (vantage/problems/random_problems.hpp)", random_by_n, random_drawn);

  std::map<int, std::vector<Closure>> mission_by_n;
  std::map<int, int> mission_states;
  for (int n = 2; n <= 4; ++n) {
    mission_by_n[n].resize(kRoundCaps.size());
    TrialOptions trial;
    trial.robots = n;
    trial.targets = 3;
    trial = heterogeneous(trial);
    for (int m = 0, index = 0; m < missions_per_n; ++index) {
      Expected<Scenario> generated = generate_trial(trial, seed, index);
      if (!generated.ok()) continue;  // a layout that cannot be placed: the next trial
      Scenario s = std::move(generated).value();
      ++m;
      s.planner.mode = PlanningMode::coordinated;
      const std::vector<RecordLine> record = vantage::cli::simulate(s);
      for (std::size_t k = 0; k < record.size(); ++k) {
        const RecordLine& line = record[k];
        if (!line.plan || line.k % 4 != 0) continue;
        ++mission_states[n];
        const PlanningProblem p = vantage::testing::problem_of(s, line);
        measure(k == 0 ? p : vantage::testing::with_warm_start(p, record[k - 1]), mission_by_n[n]);
      }
    }
  }
  print_table(
      "Mission states (every 4th step of coordinated missions of heterogeneous trials, 3 targets)",
      mission_by_n, mission_states);
  return 0;
}
