// `vantage compare` in process: the report's summary numbers recomputed from trials.csv, the
// exact properties on every trial, a CSV row rerun from its trial file, the figures written.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "vantage/analysis/statistics.hpp"
#include "vantage/analysis/trials.hpp"
#include "vantage/cli/compare_command.hpp"
#include "vantage/cli/plan_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"

namespace {

using namespace vantage;
using namespace vantage::cli;

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// trials.csv as rows of column name -> text.
std::vector<std::map<std::string, std::string>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream l(line);
    std::map<std::string, std::string> row;
    std::size_t i = 0;
    for (std::string cell; std::getline(l, cell, ','); ++i) row[header.at(i)] = cell;
    EXPECT_EQ(i, header.size()) << line;
    rows.push_back(row);
  }
  return rows;
}

class Compare : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    CompareOptions o;
    o.trials = 8;
    o.seed = 21;
    o.trial.steps = 8;
    o.jobs = 2;
    o.plot_trial = 2;
    o.extra_objectives = {ObjectiveKind::logdet};
    o.progress = false;
    // gtest_discover_tests runs every test in its own process, maybe in parallel: one
    // directory per process.
    o.out = std::filesystem::path(::testing::TempDir()) /
            ("vantage-test-compare-" + std::to_string(::getpid()));
    std::filesystem::remove_all(o.out);
    std::ostringstream progress;
    result_ = new CompareResult(run_compare(o, progress));
    (void)write_compare_outputs(*result_);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(result_->options.out);
    delete result_;
    result_ = nullptr;
  }
  static const CompareResult& result() { return *result_; }
  static std::filesystem::path out() { return result_->options.out; }

 private:
  static CompareResult* result_;
};
CompareResult* Compare::result_ = nullptr;

/// The percent values of "+1.23 % [+0.98 %, +1.48 %]".
std::vector<double> percents(const std::string& text) {
  std::vector<double> out;
  const std::regex number(R"(([+-]?[0-9]+\.[0-9]+) %)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number);
       it != std::sregex_iterator(); ++it)
    out.push_back(std::stod((*it)[1]));
  return out;
}

TEST_F(Compare, SummaryRowsOfTheReportFollowFromTheCsv) {
  const auto rows = read_csv(out() / "trials.csv");
  ASSERT_EQ(rows.size(), result().trials.size() * result().methods.size());
  // method -> per-trial columns, in trial order.
  std::map<std::string, std::map<std::string, std::vector<double>>> by_method;
  for (const auto& row : rows)
    for (const char* column :
         {"oneshot_J", "oneshot_seconds", "final_lambda_min", "planning_seconds"})
      by_method[row.at("method")][column].push_back(std::stod(row.at(column)));

  const std::string report = read_file(out() / "report.md");
  const std::string summary = report.substr(
      report.find("## Summary"), report.find("## Exact properties") - report.find("## Summary"));
  const auto& base = by_method.at("eets3");
  for (std::size_t m = 1; m < result().methods.size(); ++m) {
    const CompareMethod& method = result().methods[m];
    SCOPED_TRACE(method.key);
    const auto line_start = summary.find("| " + method.label + " |");
    ASSERT_NE(line_start, std::string::npos);
    const std::string line =
        summary.substr(line_start, summary.find('\n', line_start) - line_start);
    std::vector<std::string> cells;
    std::stringstream l(line);
    for (std::string cell; std::getline(l, cell, '|');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 8u) << line;

    const auto& own = by_method.at(method.key);
    for (const bool closed : {false, true}) {
      const auto& v = own.at(closed ? "final_lambda_min" : "oneshot_J");
      const auto& b = base.at(closed ? "final_lambda_min" : "oneshot_J");
      const auto& t = own.at(closed ? "planning_seconds" : "oneshot_seconds");
      const auto& bt = base.at(closed ? "planning_seconds" : "oneshot_seconds");
      // Recomputed here: mean and paired t-interval of v/b - 1, wins / ties / losses, median time
      // ratio.
      const std::size_t n = v.size();
      double sum = 0.0;
      int wins = 0, ties = 0, losses = 0;
      std::vector<double> rel, ratios;
      for (std::size_t i = 0; i < n; ++i) {
        rel.push_back(v[i] / b[i] - 1.0);
        sum += rel.back();
        if (std::fabs(v[i] - b[i]) <= 1e-9 * std::max(std::fabs(v[i]), std::fabs(b[i])))
          ++ties;
        else if (v[i] > b[i])
          ++wins;
        else
          ++losses;
        ratios.push_back(t[i] / bt[i]);
      }
      const double mean = sum / static_cast<double>(n);
      double squares = 0.0;
      for (const double r : rel) squares += (r - mean) * (r - mean);
      const double half = student_t_quantile(0.975, static_cast<double>(n - 1)) *
                          std::sqrt(squares / static_cast<double>(n - 1)) /
                          std::sqrt(static_cast<double>(n));
      std::sort(ratios.begin(), ratios.end());
      const double median_ratio = 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]);  // n is even

      const std::size_t c = closed ? 5 : 2;
      const auto shown = percents(cells[c]);
      ASSERT_EQ(shown.size(), 3u) << cells[c];
      EXPECT_NEAR(shown[0], 100.0 * mean, 0.0051);
      EXPECT_NEAR(shown[1], 100.0 * (mean - half), 0.0051);
      EXPECT_NEAR(shown[2], 100.0 * (mean + half), 0.0051);
      EXPECT_EQ(cells[c + 1], " " + std::to_string(wins) + " / " + std::to_string(ties) + " / " +
                                  std::to_string(losses) + " ");
      const double shown_ratio = std::stod(cells[c + 2]);
      EXPECT_NEAR(shown_ratio, median_ratio, median_ratio < 10 ? 0.0051 : 0.051);
    }
  }
}

TEST_F(Compare, ExactPropertiesHoldOnEveryTrialOfTheCsv) {
  EXPECT_TRUE(result().violations.empty()) << result().violations.front();
  std::map<int, std::map<std::string, double>> j;
  for (const auto& row : read_csv(out() / "trials.csv"))
    j[std::stoi(row.at("trial"))][row.at("method")] = std::stod(row.at("oneshot_J"));
  ASSERT_EQ(j.size(), 8u);
  for (auto& [trial, by_method] : j) {
    EXPECT_GE(by_method.at("eets3+sqp"), by_method.at("eets3")) << "trial " << trial;
    EXPECT_GE(by_method.at("eets3"), by_method.at("dec-eets3")) << "trial " << trial;
  }
  EXPECT_NE(read_file(out() / "report.md").find("Held in every one of the 8 trials"),
            std::string::npos);
}

TEST_F(Compare, ARowRerunsFromItsTrialFileWithTheReportedFlags) {
  const auto rows = read_csv(out() / "trials.csv");
  for (const auto& row : rows) {
    if (row.at("trial") != "3") continue;
    const CompareMethod* method = nullptr;
    for (const auto& m : result().methods)
      if (m.key == row.at("method")) method = &m;
    ASSERT_NE(method, nullptr);
    SCOPED_TRACE(method->key);
    // What `vantage plan --scenario trials/003.yaml <flags>` and `vantage sim ...` do.
    Scenario s = load_scenario((out() / "trials" / "003.yaml").string());
    PlannerOverrides overrides;
    overrides.mode = to_string(method->mode);
    overrides.method = to_string(method->method);
    overrides.turn_rate_options = method->turn_rate_options;
    overrides.objective = to_string(method->objective);
    apply_overrides(s, overrides);
    std::vector<Pose> poses;
    for (const auto& r : s.robots) poses.push_back(r.pose);
    const PlanResult plan = make_planner(s.planner.mode, s.planner.method)
                                ->plan(make_problem(s, poses, initial_state(s)), Deadline::none());
    EXPECT_EQ(plan.objective, std::stod(row.at("oneshot_objective")));
    const auto record = simulate(s);
    double final_lambda = 1e300;
    for (const auto& t : record.back().targets)
      final_lambda = std::min(final_lambda, min_eigenvalue(t));
    EXPECT_EQ(final_lambda, std::stod(row.at("final_lambda_min")));
  }
}

TEST_F(Compare, WritesTheFiguresAndTheRunsOfThePlotTrial) {
  for (const char* name : {"relative_oneshot.svg", "relative_closed_loop.svg",
                           "lambda_trial_002.svg", "fig1.svg", "table2.csv", "report.md"}) {
    const std::string text = read_file(out() / name);
    EXPECT_FALSE(text.empty()) << name;
    if (std::string(name).ends_with(".svg")) {
      EXPECT_NE(text.find("</svg>"), std::string::npos) << name;
    }
  }
  // One strip panel per method against the baseline; one line per target and mode.
  const std::string strips = read_file(out() / "relative_oneshot.svg");
  std::size_t panels = 0;
  for (std::size_t at = strips.find("class=\"strip-panel\""); at != std::string::npos;
       at = strips.find("class=\"strip-panel\"", at + 1))
    ++panels;
  EXPECT_EQ(panels, result().methods.size() - 1);
  const std::string lambda = read_file(out() / "lambda_trial_002.svg");
  EXPECT_NE(lambda.find("data-label=\"t1 centralised\""), std::string::npos);
  EXPECT_NE(lambda.find("data-label=\"t2 decentralised\""), std::string::npos);
  for (const auto& m : result().methods) {
    EXPECT_TRUE(std::filesystem::exists(out() / "runs" / "002" / m.key / "run.jsonl")) << m.key;
  }
  // The Fig. 1 figure nests the three run plots with ids made unique.
  const std::string fig1 = read_file(out() / "fig1.svg");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NE(fig1.find("id=\"plot-clip-fig1-" + std::to_string(i) + "\""), std::string::npos);
  }
  EXPECT_EQ(fig1.find("<?xml", 10), std::string::npos)
      << "a nested document kept its XML declaration";
}

TEST_F(Compare, Fig1RotationsKeepEigenvaluesAndChangeTheTrajectories) {
  ASSERT_EQ(result().fig1.size(), 3u);
  for (std::size_t a = 0; a < 3; ++a) {
    const auto& run = result().fig1[a];
    EXPECT_EQ(run.record.size(), 11u);  // T = 10
    for (std::size_t b = 0; b < a; ++b) {
      const auto& other = result().fig1[b];
      bool differ = false;
      for (std::size_t r = 0; r < run.record.back().robots.size(); ++r)
        differ =
            differ || !(run.record.back().robots[r].pose == other.record.back().robots[r].pose);
      EXPECT_TRUE(differ) << "rotations " << a << " and " << b << " end in the same poses";
    }
  }
}

TEST(CompareOptionsTest, ValidateNamesTheFlag) {
  CompareOptions o;
  o.trials = 0;
  EXPECT_NE(o.validate().message().find("--trials"), std::string::npos);
  o = CompareOptions{};
  o.distributed = 3;
  o.trials = 2;
  EXPECT_NE(o.validate().message().find("--distributed"), std::string::npos);
  o = CompareOptions{};
  o.distributed = 60;  // 240 runs from domain 100
  o.vantage_executable = "/proc/self/exe";
  EXPECT_NE(o.validate().message().find("--domain-base"), std::string::npos);
  CompareFlags flags;
  flags.layout = "sideways";
  EXPECT_THROW((void)run_compare_command(flags), std::invalid_argument);
}

}  // namespace

namespace {

/// A small run of one layout in its own directory (one per process, as above).
CompareResult small_run(StartLayout layout, const std::string& name) {
  CompareOptions o;
  o.trials = 6;
  o.seed = 4;
  o.trial = with_layout(o.trial, layout);
  o.trial.steps = 4;
  o.jobs = 2;
  o.progress = false;
  o.out = std::filesystem::path(::testing::TempDir()) /
          ("vantage-test-compare-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(o.out);
  std::ostringstream progress;
  CompareResult r = run_compare(o, progress);
  (void)write_compare_outputs(r);
  return r;
}

}  // namespace

// Issue 21: the report's share of turn rates at +-omega_max (the paper's "70 percent"),
// recomputed from the trial files: every method's plan of every trial file through
// `vantage plan` (run_plan), its controls counted against each robot's bound.
TEST(CompareTurnRates, TheReportsShareAtTheBoundFollowsFromTheTrialFiles) {
  const CompareResult r = small_run(StartLayout::paper, "bound");
  const std::string report = read_file(r.options.out / "report.md");
  int total_at_bound = 0;
  for (const auto& method : r.methods) {
    SCOPED_TRACE(method.key);
    int controls = 0, at_bound = 0, first = 0, first_at_bound = 0;
    for (int i = 0; i < r.options.trials; ++i) {
      const std::string file = (r.options.out / "trials" / (trial_number(i) + ".yaml")).string();
      PlannerOverrides overrides;
      overrides.mode = to_string(method.mode);
      overrides.method = to_string(method.method);
      overrides.turn_rate_options = method.turn_rate_options;
      overrides.objective = to_string(method.objective);
      const auto json = nlohmann::json::parse(run_plan(file, overrides, std::nullopt));
      const Scenario s = load_scenario(file);
      for (const auto& robot : s.robots) {
        const auto robot_controls = json["controls"][robot.id].get<std::vector<double>>();
        for (std::size_t k = 0; k < robot_controls.size(); ++k) {
          const bool at = std::fabs(robot_controls[k]) >= robot.max_turn_rate * (1.0 - 1e-9);
          ++controls;
          at_bound += at ? 1 : 0;
          if (k == 0) {
            ++first;
            first_at_bound += at ? 1 : 0;
          }
        }
      }
    }
    total_at_bound += at_bound;
    // The report's row: "| label | 73.1 % (a of c) | 89.2 % (f of n) | 70 % |".
    std::ostringstream row;
    row << "| " << method.label << " | " << std::fixed << std::setprecision(1)
        << 100.0 * at_bound / controls << " % (" << at_bound << " of " << controls << ") | "
        << 100.0 * first_at_bound / first << " % (" << first_at_bound << " of " << first
        << ") | 70 % |";
    EXPECT_NE(report.find(row.str()), std::string::npos) << row.str() << "\n" << report;
  }
  EXPECT_GT(total_at_bound, 0);
  std::filesystem::remove_all(r.options.out);
}

// `--layout spread,paper`: both layouts beside the paper, and which matches it: the one with
// more of its means inside the paper's intervals (as each report says).
TEST(CompareLayouts, TheLayoutsReportSaysWhichMatchesThePaper) {
  std::vector<CompareResult> results{small_run(StartLayout::spread, "spread"),
                                     small_run(StartLayout::paper, "paper")};
  const std::string md = layouts_report(results);
  std::vector<int> inside;
  for (const auto& r : results) {
    const std::string report = read_file(r.options.out / "report.md");
    const std::regex count(R"(\n([0-3]) of 3 means inside the paper's intervals)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(report, m, count)) << report;
    inside.push_back(std::stoi(m[1]));
    EXPECT_NE(md.find("`" + std::string(to_string(r.options.trial.layout)) + "`"),
              std::string::npos);
    EXPECT_NE(md.find("+1.34 % [+0.10 %, +2.58 %]"), std::string::npos) << md;
    EXPECT_NE(md.find("+1.17 % [+0.11 %, +2.23 %]"), std::string::npos) << md;
    EXPECT_NE(md.find("-35.54 % [-49.45 %, -21.62 %]"), std::string::npos) << md;
  }
  const std::string best = inside[1] > inside[0] ? "paper" : inside[0] > inside[1] ? "spread" : "";
  if (!best.empty()) {
    EXPECT_NE(md.find("**`" + best + "` matches the paper best**"), std::string::npos) << md;
  } else {
    EXPECT_NE(md.find("` matches the paper best**"), std::string::npos) << md;
  }
  for (const auto& r : results) std::filesystem::remove_all(r.options.out);
}
