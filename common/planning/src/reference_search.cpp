#include "vantage/planning/reference_search.hpp"

#include <algorithm>
#include <limits>

#include "vantage/model/motion.hpp"

namespace vantage {

std::vector<std::vector<int>> all_option_sequences(int turn_rate_options, int depth) {
  std::vector<std::vector<int>> out{{}};
  for (int l = 0; l < depth; ++l) {
    std::vector<std::vector<int>> next;
    for (const auto& s : out)
      for (int o = 0; o < turn_rate_options; ++o) {
        auto t = s;
        t.push_back(o);
        next.push_back(std::move(t));
      }
    out = std::move(next);
  }
  return out;
}

namespace {

TurnRatePlan to_sequence(const PlanningProblem& p, std::size_t robot,
                         const std::vector<int>& options) {
  TurnRatePlan rs;
  for (int o : options)
    rs.controls.push_back(
        turn_rate_option(o, p.turn_rate_options, p.robots[robot].spec.max_turn_rate));
  return rs;
}

}  // namespace

ReferenceResult reference_search(const PlanningProblem& p) {
  const auto seqs = all_option_sequences(p.turn_rate_options, p.lookahead);
  const std::size_t n = p.robots.size();
  std::vector<std::vector<std::size_t>> allowed(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> clearance;
    for (const auto& s : seqs)
      clearance.push_back(simulate_sequence(p, i, to_sequence(p, i, s)).clearance);
    for (std::size_t a = 0; a < seqs.size(); ++a)
      if (clearance[a] >= 0.0) allowed[i].push_back(a);
    if (allowed[i].empty()) {
      const double best = *std::max_element(clearance.begin(), clearance.end());
      for (std::size_t a = 0; a < seqs.size(); ++a)
        if (clearance[a] == best) allowed[i].push_back(a);
    }
  }
  ReferenceResult best;
  bool found = false;
  std::vector<std::size_t> idx(n, 0);  // odometer over the allowed sets: lexicographic order
  for (;;) {
    std::vector<TurnRatePlan> plan(n);
    for (std::size_t i = 0; i < n; ++i) plan[i] = to_sequence(p, i, seqs[allowed[i][idx[i]]]);
    const PlanEvaluation ev = evaluate_plan(p, plan);
    ++best.plans;
    if (!found || ev.objective > best.objective ||
        (ev.objective == best.objective && ev.tiebreak > best.tiebreak)) {
      found = true;
      best.objective = ev.objective;
      best.tiebreak = ev.tiebreak;
      best.options.clear();
      for (std::size_t i = 0; i < n; ++i) best.options.push_back(seqs[allowed[i][idx[i]]]);
      best.ties = 1;
    } else if (ev.objective == best.objective && ev.tiebreak == best.tiebreak) {
      ++best.ties;
    }
    std::size_t r = n;
    bool carry = true;
    while (carry && r > 0) {
      --r;
      if (++idx[r] < allowed[r].size())
        carry = false;
      else
        idx[r] = 0;
    }
    if (carry) return best;
  }
}

}  // namespace vantage
