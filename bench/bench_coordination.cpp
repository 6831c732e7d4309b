// How much of the centralised-vs-decentralised gap in J coordinated planning closes
// (docs/model.md §6, "Coordinated"): the fraction
// (J_coordinated - J_decentralised) / (J_centralised - J_decentralised) where centralised is
// tractable (2 to 4 robots), per robot count and descent-round cap, over two sets of states:
//   - random problems (tests/support/random_problems.hpp: small random layouts, horizons and
//     option counts, no-go zones);
//   - mission states: every 4th step of coordinated in-process missions (`vantage sim`) of
//     heterogeneous `vantage compare` trials (N = 3, N_omega = 3, 3 targets).
// A plain program printing tables; not a test (it measures, it asserts nothing). Run by hand:
//   ./build/bin/vantage_bench_coordination [--states N] [--missions M] [--seed S]
// GCC 12 reports a false -Wrestrict in std::string operator+ once inlined into
// random_problems.hpp ("r" + std::to_string(i)): GCC bug 105651, fixed in GCC 13.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "random_problems.hpp"
#include "record_problem.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/core/planner.hpp"
#include "vantage/core/trials.hpp"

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
  std::fprintf(stderr,
               "usage: vantage_bench_coordination [--states N (random, per robot count, default 200)] "
               "[--missions M (per robot count, default 6)] [--seed S]\n");
  return 2;
}

const std::vector<int> kRoundCaps = {0, 1, kDefaultCoordinationRounds, 10};

/// Adds the state's gap closure per round cap to `per_cap`; false if it has no gap.
bool measure(const PlanningProblem& p, std::vector<Closure>& per_cap) {
  const double optimum = make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none()).objective;
  const double alone = make_planner(PlanningMode::decentralised, PlanningMethod::eets)->plan(p, Deadline::none()).objective;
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

void print_table(const char* title, std::map<int, std::vector<Closure>>& by_n, std::map<int, int>& drawn) {
  std::printf("\n%s\n\n| robots | states with a gap (of) | rounds | mean | worst | gap fully closed |\n"
              "|---|---|---|---|---|---|\n", title);
  std::vector<Closure> all(kRoundCaps.size());
  for (const auto& [n, per_cap] : by_n) {
    for (std::size_t c = 0; c < kRoundCaps.size(); ++c) {
      const Closure& x = per_cap[c];
      std::printf("| %d | %d (%d) | %d | %.1f %% | %.1f %% | %d |\n", n, x.states, drawn[n], kRoundCaps[c],
                  100.0 * x.sum / std::max(1, x.states), 100.0 * x.worst, x.fully);
      all[c].states += x.states;
      all[c].sum += x.sum;
      all[c].worst = std::min(all[c].worst, x.worst);
      all[c].fully += x.fully;
    }
  }
  for (std::size_t c = 0; c < kRoundCaps.size(); ++c)
    std::printf("| 2-4 | %d | %d | %.1f %% | %.1f %% | %d |\n", all[c].states, kRoundCaps[c],
                100.0 * all[c].sum / std::max(1, all[c].states), 100.0 * all[c].worst, all[c].fully);
}

}  // namespace

int main(int argc, char** argv) {
  int states_per_n = 200;
  int missions_per_n = 6;
  unsigned long long seed = 42;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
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
  std::printf("Gap closed by coordinated planning: (J_coord - J_dec) / (J_central - J_dec), seed %llu\n", seed);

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
  print_table("Random problems (tests/support/random_problems.hpp)", random_by_n, random_drawn);

  std::map<int, std::vector<Closure>> mission_by_n;
  std::map<int, int> mission_states;
  for (int n = 2; n <= 4; ++n) {
    mission_by_n[n].resize(kRoundCaps.size());
    TrialOptions trial;
    trial.robots = n;
    trial.targets = 3;
    trial = heterogeneous(trial);
    for (int m = 0, index = 0; m < missions_per_n; ++index) {
      Scenario s;
      try {
        s = generate_trial(trial, seed, index);
      } catch (const std::invalid_argument&) {
        continue;  // a layout that cannot be placed: the next trial
      }
      ++m;
      s.planner.mode = PlanningMode::coordinated;
      const std::vector<RecordLine> record = vantage::cli::simulate(s);
      for (const RecordLine& line : record) {
        if (!line.plan || line.k % 4 != 0) continue;
        ++mission_states[n];
        measure(vantage::testing::problem_of(s, line), mission_by_n[n]);
      }
    }
  }
  print_table("Mission states (every 4th step of coordinated missions of heterogeneous trials, 3 targets)",
              mission_by_n, mission_states);
  return 0;
}
