// Trials per second of `vantage compare` (docs/results.md): one generated trial, every
// method of Table I (EETS N_omega = 3, EETS + SQP, EETS N_omega = 9, decentralised EETS),
// the k = 0 plan and the whole in-process mission to T = 80, on one core. Not a test:
//   build/bin/vantage_bench_compare --benchmark_min_time=2
// The "trials/s" counter is what `vantage compare --jobs 1` achieves per core.

#include <benchmark/benchmark.h>

#include "vantage/analysis/trials.hpp"
#include "vantage/cli/compare_command.hpp"

namespace {

void trials_per_second(benchmark::State& state, vantage::StartLayout layout, bool only_baseline) {
  vantage::TrialOptions options;
  options.layout = layout;
  auto methods = vantage::cli::table1_methods();
  if (only_baseline) methods.resize(1);
  int index = 0;
  for (auto _ : state) {
    // A different trial every iteration (cycling over 50), as in a real comparison.
    const vantage::Scenario trial = vantage::generate_trial(options, 1, index).value();
    benchmark::DoNotOptimize(vantage::cli::evaluate_trial(trial, index, methods));
    index = (index + 1) % 50;
  }
  state.counters["trials/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_CompareTrial_Spread(benchmark::State& state) {
  trials_per_second(state, vantage::StartLayout::spread, false);
}
void BM_CompareTrial_Together(benchmark::State& state) {
  trials_per_second(state, vantage::StartLayout::together, false);
}
void BM_CompareTrial_EetsOnly(benchmark::State& state) {
  trials_per_second(state, vantage::StartLayout::spread, true);
}

BENCHMARK(BM_CompareTrial_Spread)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CompareTrial_Together)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CompareTrial_EetsOnly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
