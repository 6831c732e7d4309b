// `vantage compare`: the outputs (docs/results.md): trials.csv, table2.csv, report.md and
// the SVG figures, and the summary printed on stdout.

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "vantage/analysis/statistics.hpp"
#include "vantage/cli/compare_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/plot/plot.hpp"
#include "vantage/plot/svg_chart.hpp"
#include "vantage/world/run_output.hpp"

namespace vantage::cli {

namespace {

// ------------------------------------------------------------------------------ the paper

/// Table I of the paper: information gain (computation time [s]) of 10 trials for EETS
/// N_ω = 3, EETS (3) + SQP, EETS N_ω = 9, decentralised EETS (3).
struct PaperCell {
  double gain, seconds;
};
constexpr std::array<std::array<PaperCell, 4>, 10> kPaperTable1{{
    {{{3.5947, 0.12}, {3.5947, 0.26}, {3.5947, 39.72}, {2.0748, 0.07}}},
    {{{2.2478, 0.13}, {2.2478, 0.27}, {2.2478, 39.76}, {1.4044, 0.08}}},
    {{{7.1881, 0.07}, {7.1881, 0.22}, {7.1881, 8.95}, {6.8754, 0.05}}},
    {{{5.2361, 0.09}, {5.2361, 0.24}, {5.2361, 25.16}, {4.2059, 0.06}}},
    {{{0.3866, 0.12}, {0.3869, 3.06}, {0.3868, 36.96}, {0.2681, 0.07}}},
    {{{1.3465, 0.12}, {1.3696, 5.53}, {1.3680, 36.88}, {0.2652, 0.07}}},
    {{{1.4133, 0.11}, {1.4569, 4.50}, {1.4530, 29.42}, {0.9449, 0.07}}},
    {{{0.9559, 0.08}, {1.0025, 4.63}, {0.9929, 11.89}, {0.5803, 0.05}}},
    {{{1.3003, 0.20}, {1.3109, 4.95}, {1.3082, 74.59}, {0.7745, 0.08}}},
    {{{2.0831, 0.08}, {2.1418, 0.37}, {2.1405, 21.10}, {1.5059, 0.06}}},
}};
/// Table II of the paper: information gain of 7 of its 34 trials, N_ω = 3 and 129.
constexpr std::array<double, 7> kPaperTable2Coarse{0.2346, 1.3621, 0.8192, 1.5429,
                                                   1.1056, 1.7024, 1.7184};
constexpr std::array<double, 7> kPaperTable2Fine{0.2596, 1.3621, 0.8192, 1.5435,
                                                 1.1056, 1.7178, 1.7425};
/// Which of our methods each paper column is (the first four of table1_methods).
constexpr std::array<const char*, 4> kPaperColumns{"eets3", "eets3+sqp", "eets9", "dec-eets3"};
/// Paper tables give 4 decimals: equal to that precision is a tie there.
constexpr double kPaperTieTolerance = 0.0;

// ------------------------------------------------------------------------------ formatting

/// Shortest text that reads back as the same double (CSV: the test recomputes from it).
std::string exact(double value) {
  std::array<char, 64> buffer{};
  const auto r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), r.ptr);
}

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << value;
  return os.str();
}

/// A fraction as a signed percentage: +1.23 %.
std::string percent(double fraction, int decimals = 2) {
  if (!std::isfinite(fraction)) return "n/a";
  std::ostringstream os;
  os << std::showpos << std::fixed << std::setprecision(decimals) << 100.0 * fraction;
  return os.str() + " %";
}

std::string interval(const MeanInterval& m) {
  if (!std::isfinite(m.lo)) return percent(m.mean) + " (n < 2: no interval)";
  return percent(m.mean) + " [" + percent(m.lo) + ", " + percent(m.hi) + "]";
}

std::string milliseconds(double seconds) {
  if (!std::isfinite(seconds)) return "n/a";
  const double ms = seconds * 1e3;
  return fixed(ms, ms < 0.1 ? 4 : ms < 10 ? 3 : 1) + " ms";
}

std::string ratio(double value) {
  return std::isfinite(value) ? fixed(value, value < 10 ? 2 : 1) + "×" : "n/a";
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

// ------------------------------------------------------------------------------ statistics

std::size_t method_index(const CompareResult& r, const std::string& key) {
  for (std::size_t m = 0; m < r.methods.size(); ++m)
    if (r.methods[m].key == key) return m;
  throw std::logic_error("no method " + key);
}

/// One method against the baseline (EETS N_ω = 3, method 0), one shot and closed loop.
struct MethodSummary {
  std::size_t method = 0;
  PairedSummary one_shot, closed;
};

std::vector<MethodSummary> method_summaries(const CompareResult& r) {
  std::vector<MethodSummary> out;
  auto column = [&](std::size_t m, auto field) {
    std::vector<double> v;
    for (const auto& t : r.trials) v.push_back(field(t, m));
    return v;
  };
  auto j = [](const TrialResult& t, std::size_t m) { return t.one_shot[m].information; };
  auto js = [](const TrialResult& t, std::size_t m) { return t.one_shot[m].seconds; };
  auto lambda = [](const TrialResult& t, std::size_t m) { return t.closed[m].final_lambda_min; };
  auto ls = [](const TrialResult& t, std::size_t m) { return t.closed[m].planning_seconds; };
  for (std::size_t m = 1; m < r.methods.size(); ++m) {
    MethodSummary s;
    s.method = m;
    s.one_shot = compare_paired(column(m, j), column(0, j), column(m, js), column(0, js));
    s.closed = compare_paired(column(m, lambda), column(0, lambda), column(m, ls), column(0, ls));
    out.push_back(s);
  }
  return out;
}

/// The paper's own Table I summarised the same way (its 10 rows, against its EETS N_ω = 3).
PairedSummary paper_summary(std::size_t column) {
  std::vector<double> v, b, t, bt;
  for (const auto& row : kPaperTable1) {
    v.push_back(row[column].gain);
    b.push_back(row[0].gain);
    t.push_back(row[column].seconds);
    bt.push_back(row[0].seconds);
  }
  return compare_paired(v, b, t, bt, kPaperTieTolerance);
}

PairedSummary table2_summary(const CompareResult& r) {
  std::vector<double> v, b, t, bt;
  for (const auto& row : r.table2) {
    v.push_back(row.fine.information);
    b.push_back(row.coarse.information);
    t.push_back(row.fine.seconds);
    bt.push_back(row.coarse.seconds);
  }
  return compare_paired(v, b, t, bt);
}

PairedSummary paper_table2_summary() {
  std::vector<double> v(kPaperTable2Fine.begin(), kPaperTable2Fine.end());
  std::vector<double> b(kPaperTable2Coarse.begin(), kPaperTable2Coarse.end());
  std::vector<double> none(v.size(), 0.0);
  return compare_paired(v, b, none, none, kPaperTieTolerance);
}

double mean_of(const std::vector<double>& v) { return mean_interval(v).mean; }

/// The paper's "70 percent" (Section VI A): of its controls, those at the turn-rate bound.
constexpr double kPaperShareAtBound = 0.70;
/// The median of the paper's EETS N_ω = 3 column (Table I).
double paper_median_j() {
  std::vector<double> v;
  for (const auto& row : kPaperTable1) v.push_back(row[0].gain);
  return median(v);
}

/// One of the paper's Table I columns against ours (docs/results.md, "Beside the paper").
struct PaperMatch {
  std::size_t column = 0;  ///< 1 .. 3 of kPaperColumns
  PairedSummary paper, ours;
  /// Our mean inside the paper's 95 % interval.
  [[nodiscard]] bool within() const {
    return ours.relative.mean >= paper.relative.lo && ours.relative.mean <= paper.relative.hi;
  }
  /// (our mean - the paper's) in half-widths of the paper's interval.
  [[nodiscard]] double offset() const {
    return (ours.relative.mean - paper.relative.mean) /
           (0.5 * (paper.relative.hi - paper.relative.lo));
  }
};

std::vector<PaperMatch> paper_matches(const CompareResult& r,
                                      const std::vector<MethodSummary>& summaries) {
  std::vector<PaperMatch> out;
  for (std::size_t c = 1; c < kPaperColumns.size(); ++c) {
    PaperMatch match;
    match.column = c;
    match.paper = paper_summary(c);
    const std::size_t m = method_index(r, kPaperColumns[c]);
    for (const auto& s : summaries)
      if (s.method == m) match.ours = s.one_shot;
    out.push_back(match);
  }
  return out;
}

/// Of every method's k = 0 plans: the share of all turn rates at the bound, of first ones.
struct BoundShare {
  double all = 0.0, first = 0.0;
  int controls = 0, at_bound = 0, first_controls = 0, first_at_bound = 0;
};
BoundShare bound_share(const CompareResult& r, std::size_t m) {
  BoundShare b;
  for (const auto& t : r.trials) {
    b.controls += t.one_shot[m].controls;
    b.at_bound += t.one_shot[m].controls_at_bound;
    b.first_at_bound += t.one_shot[m].first_at_bound;
    b.first_controls += r.options.trial.robots;
  }
  b.all = b.controls > 0 ? static_cast<double>(b.at_bound) / b.controls : std::nan("");
  b.first = b.first_controls > 0 ? static_cast<double>(b.first_at_bound) / b.first_controls
                                 : std::nan("");
  return b;
}

/// Exact ties of decentralised with centralised EETS (the paper has none in its 10 rows).
int decentralised_ties(const CompareResult& r, const std::vector<MethodSummary>& summaries) {
  const std::size_t dec = method_index(r, "dec-eets3");
  for (const auto& s : summaries)
    if (s.method == dec) return s.one_shot.ties;
  return 0;
}

std::string pass_mark(bool within) { return within ? "inside" : "**outside**"; }

// ------------------------------------------------------------------------------ CSV

std::string trials_csv(const CompareResult& r) {
  std::ostringstream csv;
  csv << "trial,layout,method,oneshot_J,oneshot_objective,oneshot_seconds,oneshot_status,oneshot_"
         "feasible,"
         "oneshot_rel,final_lambda_min,rmse,nees,nees_over_95,planning_seconds,closed_rel,"
         "oneshot_controls,oneshot_at_max,oneshot_first_at_max\n";
  for (const auto& t : r.trials) {
    for (std::size_t m = 0; m < r.methods.size(); ++m) {
      const auto& o = t.one_shot[m];
      const auto& c = t.closed[m];
      csv << t.trial << ',' << to_string(r.options.trial.layout) << ',' << r.methods[m].key << ','
          << exact(o.information) << ',' << exact(o.objective) << ',' << exact(o.seconds) << ','
          << to_string(o.status) << ',' << (o.feasible ? 1 : 0) << ','
          << exact(o.information / t.one_shot[0].information - 1.0) << ','
          << exact(c.final_lambda_min) << ',' << exact(c.rmse) << ',' << exact(c.nees) << ','
          << c.nees_over_95 << ',' << exact(c.planning_seconds) << ','
          << exact(c.final_lambda_min / t.closed[0].final_lambda_min - 1.0) << ',' << o.controls
          << ',' << o.controls_at_bound << ',' << o.first_at_bound << '\n';
    }
  }
  return csv.str();
}

std::string table2_csv(const CompareResult& r) {
  std::ostringstream csv;
  csv << "trial,coarse_J,fine_J,coarse_seconds,fine_seconds,coarse_feasible,rel\n";
  for (const auto& t : r.table2)
    csv << t.trial << ',' << exact(t.coarse.information) << ',' << exact(t.fine.information) << ','
        << exact(t.coarse.seconds) << ',' << exact(t.fine.seconds) << ','
        << (t.coarse.feasible ? 1 : 0) << ','
        << exact(t.fine.information / t.coarse.information - 1.0) << '\n';
  return csv.str();
}

// ------------------------------------------------------------------------------ figures

const char* method_colour(std::size_t m) {
  static const char* const palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                        "#9467bd", "#8c564b", "#17becf"};
  return palette[m % 6];
}

std::string relative_figure(const CompareResult& r, const std::vector<MethodSummary>& summaries,
                            bool closed) {
  svg::StripChart chart;
  chart.title =
      closed ? "Closed loop: final λ_min relative to EETS N_ω = 3, per trial (T = " +
                   std::to_string(r.options.trial.steps) + ")"
             : "One shot (paper Table I): J of the k = 0 plan relative to EETS N_ω = 3, per trial";
  chart.x_label = "relative information [%]  (diamond: mean, bars: 95 % CI, box: quartiles)";
  for (const auto& s : summaries) {
    const PairedSummary& p = closed ? s.closed : s.one_shot;
    svg::StripPanel panel;
    panel.colour = method_colour(s.method);
    for (const auto& t : r.trials) {
      const double v = closed ? t.closed[s.method].final_lambda_min / t.closed[0].final_lambda_min
                              : t.one_shot[s.method].information / t.one_shot[0].information;
      panel.values.push_back(100.0 * (v - 1.0));
    }
    panel.mean = 100.0 * p.relative.mean;
    panel.lo = 100.0 * p.relative.lo;
    panel.hi = 100.0 * p.relative.hi;
    panel.title = r.methods[s.method].label + ":  mean " + interval(p.relative) +
                  ",  wins / ties / losses " + std::to_string(p.wins) + " / " +
                  std::to_string(p.ties) + " / " + std::to_string(p.losses);
    chart.panels.push_back(panel);
  }
  const double width = 1000.0, height = 60.0 + 130.0 * static_cast<double>(chart.panels.size());
  return svg::document(width, height, chart.title,
                       svg::render_strip_chart(chart, {0.0, 0.0, width, height}));
}

std::string lambda_figure(const CompareResult& r) {
  const std::size_t cent = method_index(r, "eets3"), dec = method_index(r, "dec-eets3");
  svg::LineChart chart;
  chart.title = "Trial " + std::to_string(r.options.plot_trial) +
                ": λ_min(I_j(k)) of each target, centralised " +
                "against decentralised EETS (N_ω = 3)";
  chart.x_label = "step k";
  chart.y_label = "λ_min(I_j(k)) [1/m²]";
  chart.log_y = true;
  static const char* const target_colours[] = {"#1f77b4", "#d62728", "#2ca02c",
                                               "#9467bd", "#8c564b", "#17becf"};
  for (const std::size_t m : {cent, dec}) {
    const auto& record = r.plot_trial_records.at(m);
    if (record.empty()) continue;
    for (std::size_t j = 0; j < record.front().targets.size(); ++j) {
      svg::Series s;
      s.label = record.front().targets[j].id + (m == cent ? " centralised" : " decentralised");
      s.colour = target_colours[j % 6];
      s.dash = m == cent ? "" : "7 4";
      for (const auto& line : record) {
        s.x.push_back(line.k);
        s.y.push_back(min_eigenvalue(line.targets.at(j)));
      }
      chart.series.push_back(s);
    }
  }
  return svg::document(1000.0, 560.0, chart.title,
                       svg::render_line_chart(chart, {0.0, 0.0, 1000.0, 560.0}));
}

std::string fig1_figure(const CompareResult& r) {
  constexpr double scale = 0.5;
  std::ostringstream body;
  body << "<text x=\"20\" y=\"34\" font-size=\"22\" font-weight=\"bold\">Fig. 1: the same "
          "eigenvalues, "
          "three orientations of the priors, three different trajectories (EETS N_ω = 3, T = "
          "10)</text>\n";
  double x = 10.0, height = 0.0;
  for (std::size_t i = 0; i < r.fig1.size(); ++i) {
    const std::string plot = render_svg_plot(r.fig1[i].scenario, r.fig1[i].record);
    body << "<text x=\"" << svg::number(x + 10.0)
         << "\" y=\"70\" font-size=\"16\">priors rotated by "
         << svg::number(r.fig1[i].rotation * 180.0 / 3.141592653589793, 0) << "°</text>\n";
    body << svg::nest(plot, x, 80.0, scale, "-fig1-" + std::to_string(i));
    // The nested plot's size, from its root's width and height.
    const auto width_at = plot.find("width=\"");
    const auto height_at = plot.find("height=\"");
    const double w = std::stod(plot.substr(width_at + 7));
    height = std::max(height, std::stod(plot.substr(height_at + 8)) * scale);
    x += w * scale + 10.0;
  }
  return svg::document(x, height + 90.0, "Fig. 1 experiment", body.str());
}

// ------------------------------------------------------------------------------ report

std::string rerun_command(const CompareResult& r, const std::string& verb, int trial,
                          std::size_t m) {
  const std::string flags = r.methods[m].flags();
  return "vantage " + verb + " --scenario " +
         (r.options.out / "trials" / (trial_number(trial) + ".yaml")).string() +
         (flags.empty() ? "" : " " + flags);
}

void report_header(std::ostream& md, const CompareResult& r) {
  const auto& o = r.options;
  md << "# Vantage comparison report\n\n"
     << "Generated by `"
     << (o.command_line.empty() ? std::string("vantage compare") : o.command_line) << "` in "
     << fixed(r.wall_seconds, 1) << " s (" << o.jobs << " job" << (o.jobs == 1 ? "" : "s")
     << "). How the trials are drawn, what every column means and how the statistics are computed: "
        "docs/results.md in the Vantage sources.\n\n"
     << "- " << o.trials << " trials, seed " << o.seed << ": " << o.trial.robots << " robots, "
     << o.trial.targets << " targets, start layout `" << to_string(o.trial.layout) << "`"
     << (o.heterogeneous ? ", heterogeneous robots"
                         : ", identical robots (speed 1 m/s, ω_max 0.6 rad/s, σ " +
                               svg::number(o.trial.bearing_sigma.lo, 4) + " rad)")
     << "; N = " << o.trial.lookahead << ", Δ = " << o.trial.substeps
     << ", fov π, range 20 m, no-go radius " << fixed(o.trial.no_go_radius, 1) << " m; targets in ["
     << svg::number(0.25 * o.trial.area, 3) << ", " << svg::number(o.trial.area, 3) << "] × [0, "
     << svg::number(o.trial.area, 3) << "] m, robots in [" << svg::number(-0.25 * o.trial.area, 3)
     << ", 0] × [0, " << svg::number(o.trial.area, 3) << "] m, the paper's priors × "
     << svg::number(o.trial.prior_scale, 4) << "; closed loop to T = " << o.trial.steps << ".\n"
     << "- Every trial is a scenario file, `" << (o.out / "trials").string()
     << "/NNN.yaml`; each row reruns with the command in the last section.\n"
     << "- Relative information of a method: its value divided by EETS N_ω = 3's on the same "
        "trial, minus 1; "
        "mean with a paired 95 % Student-t interval; a tie is equality to 1e-9 (relative).\n\n";
}

void report_table1(std::ostream& md, const CompareResult& r,
                   const std::vector<MethodSummary>& summaries) {
  md << "## Table I: one plan at k = 0\n\n"
     << "J = min_j λ_min(I_j(N)) of the plan (eq. 16), and the solver's wall time.\n\n"
     << "The paper (MATLAB, 2009; its trials, not ours):\n\n"
     << "| Trial | EETS N_ω = 3 | EETS (N_ω = 3) + SQP | EETS N_ω = 9 | EETS (N_ω = 3) "
        "decentralised |\n"
     << "|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < kPaperTable1.size(); ++i) {
    md << "| " << i + 1;
    for (const auto& cell : kPaperTable1[i])
      md << " | " << fixed(cell.gain, 4) << " (" << fixed(cell.seconds, 2) << " s)";
    md << " |\n";
  }
  md << "| mean relative to EETS N_ω = 3 | – ";
  for (std::size_t c = 1; c < 4; ++c) md << "| " << percent(paper_summary(c).relative.mean) << " ";
  md << "|\n| median time ratio | 1× ";
  for (std::size_t c = 1; c < 4; ++c)
    md << "| " << ratio(paper_summary(c).median_time_ratio) << " ";
  md << "|\n\nOurs (the first " << std::min<std::size_t>(10, r.trials.size()) << " of "
     << r.trials.size() << " trials):\n\n| Trial";
  std::vector<std::size_t> columns;
  for (const char* key : kPaperColumns) columns.push_back(method_index(r, key));
  for (std::size_t m = 4; m < r.methods.size(); ++m) columns.push_back(m);
  for (const std::size_t m : columns) md << " | " << r.methods[m].label;
  md << " |\n|---";
  for (std::size_t c = 0; c < columns.size(); ++c) md << "|---";
  md << "|\n";
  for (std::size_t i = 0; i < std::min<std::size_t>(10, r.trials.size()); ++i) {
    md << "| " << r.trials[i].trial;
    for (const std::size_t m : columns)
      md << " | " << fixed(r.trials[i].one_shot[m].information, 4) << " ("
         << milliseconds(r.trials[i].one_shot[m].seconds) << ")";
    md << " |\n";
  }
  auto summary_of = [&](std::size_t m) -> const MethodSummary& {
    for (const auto& s : summaries)
      if (s.method == m) return s;
    throw std::logic_error("no summary");
  };
  md << "| mean relative to EETS N_ω = 3 (all " << r.trials.size() << ") | – ";
  for (std::size_t c = 1; c < columns.size(); ++c)
    md << "| " << percent(summary_of(columns[c]).one_shot.relative.mean) << " ";
  md << "|\n| median time ratio | 1× ";
  for (std::size_t c = 1; c < columns.size(); ++c)
    md << "| " << ratio(summary_of(columns[c]).one_shot.median_time_ratio) << " ";
  md << "|\n\nDecentralised times are all robots' solves one after the other (a distributed run "
        "plans them in parallel). Ours are the fastest of three solves of one core.\n\n";
}

void report_beside_paper(std::ostream& md, const CompareResult& r,
                         const std::vector<MethodSummary>& summaries) {
  md << "## Beside the paper\n\n"
     << "Each method's mean relative J against EETS N_ω = 3 beside the paper's, with the paper's "
        "own 95 % interval from its 10 rows (the same paired Student-t statistic; "
        "docs/results.md, \"Beside the paper\").\n\n"
     << "| against EETS N_ω = 3 | paper: mean [95 % CI] | ours: mean [95 % CI] | ours in the "
        "paper's interval | ours − paper, in half-widths of the paper's interval |\n"
     << "|---|---|---|---|---|\n";
  int inside = 0;
  for (const auto& m : paper_matches(r, summaries)) {
    inside += m.within() ? 1 : 0;
    md << "| " << r.methods[method_index(r, kPaperColumns[m.column])].label << " | "
       << interval(m.paper.relative) << " | " << interval(m.ours.relative) << " | "
       << pass_mark(m.within()) << " | " << fixed(m.offset(), 2) << " |\n";
  }
  std::vector<double> j;
  for (const auto& t : r.trials) j.push_back(t.one_shot[0].information);
  md << "\n"
     << inside << " of 3 means inside the paper's intervals. Median J of EETS N_ω = 3: "
     << fixed(median(j), 2) << " (the paper: " << fixed(paper_median_j(), 2)
     << "); decentralised plans that tie the centralised one exactly: "
     << decentralised_ties(r, summaries) << " of " << r.trials.size()
     << " (the paper: 0 of 10).\n\n";
}

void report_bound_share(std::ostream& md, const CompareResult& r) {
  md << "## Turn rates at the bound\n\n"
     << "Of each method's k = 0 plans, the turn rates at ±ω_max (within 1e-9 of it): all N of "
        "every robot, and the first of every robot (the one applied). The paper: \"In 200 "
        "trials, control actions were evaluated to be the maximum turn-rate 70 percent of the "
        "time\" (Section VI A).\n\n"
     << "| Method | all planned turn rates | first turn rates | paper |\n|---|---|---|---|\n";
  for (std::size_t m = 0; m < r.methods.size(); ++m) {
    const BoundShare b = bound_share(r, m);
    md << "| " << r.methods[m].label << " | " << fixed(100.0 * b.all, 1) << " % (" << b.at_bound
       << " of " << b.controls << ") | " << fixed(100.0 * b.first, 1) << " % (" << b.first_at_bound
       << " of " << b.first_controls << ") | " << fixed(100.0 * kPaperShareAtBound, 0) << " % |\n";
  }
  md << "\nRecomputed from the trial files by a test (tests/component/test_compare.cpp): the "
        "CSV's `oneshot_controls`, `oneshot_at_max` and `oneshot_first_at_max`.\n\n";
}

void report_closed_loop(std::ostream& md, const CompareResult& r) {
  md << "## Closed loop: whole missions to T = " << r.options.trial.steps << "\n\n"
     << "Per method: final λ_min = min_j λ_min(I_j(T)) (eq. 11), position RMSE of the final "
        "estimates against "
        "the truth, NEES = mean over targets of eᵀ I_j(T) e (2 for a consistent filter), total "
        "planning time. "
        "In process (the `vantage sim` node logic).\n\n| Trial";
  for (const auto& m : r.methods) md << " | " << m.label;
  md << " |\n|---";
  for (std::size_t m = 0; m < r.methods.size(); ++m) md << "|---";
  md << "|\n";
  for (std::size_t i = 0; i < std::min<std::size_t>(10, r.trials.size()); ++i) {
    md << "| " << r.trials[i].trial;
    for (const auto& c : r.trials[i].closed)
      md << " | " << fixed(c.final_lambda_min, 1) << " · " << fixed(c.rmse, 3) << " m · NEES "
         << fixed(c.nees, 2) << " · " << milliseconds(c.planning_seconds);
    md << " |\n";
  }
  auto mean_row = [&](const std::string& name, auto field, auto format) {
    md << "| " << name;
    for (std::size_t m = 0; m < r.methods.size(); ++m) {
      std::vector<double> v;
      for (const auto& t : r.trials) v.push_back(field(t.closed[m]));
      md << " | " << format(mean_of(v));
    }
    md << " |\n";
  };
  mean_row(
      "mean final λ_min", [](const ClosedLoopResult& c) { return c.final_lambda_min; },
      [](double v) { return fixed(v, 1); });
  mean_row(
      "mean RMSE", [](const ClosedLoopResult& c) { return c.rmse; },
      [](double v) { return fixed(v, 4) + " m"; });
  mean_row(
      "mean NEES (2 if consistent)", [](const ClosedLoopResult& c) { return c.nees; },
      [](double v) { return fixed(v, 2); });
  mean_row(
      "targets with NEES > 5.991 (5 % if consistent)",
      [&](const ClosedLoopResult& c) {
        return c.nees_over_95 / static_cast<double>(r.options.trial.targets);
      },
      [](double v) { return fixed(100.0 * v, 1) + " %"; });
  mean_row(
      "mean planning time", [](const ClosedLoopResult& c) { return c.planning_seconds; },
      [](double v) { return milliseconds(v); });
  md << "\n";
}

void report_statistics(std::ostream& md, const CompareResult& r,
                       const std::vector<MethodSummary>& summaries) {
  md << "## Summary: each method against EETS N_ω = 3 (" << r.trials.size() << " paired trials)\n\n"
     << "| Method | one shot: relative J, mean [95 % CI] | W / T / L | median time ratio "
        "| closed loop: relative final λ_min, mean [95 % CI] | W / T / L | median time ratio |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& s : summaries) {
    md << "| " << r.methods[s.method].label << " | " << interval(s.one_shot.relative) << " | "
       << s.one_shot.wins << " / " << s.one_shot.ties << " / " << s.one_shot.losses << " | "
       << ratio(s.one_shot.median_time_ratio) << " | " << interval(s.closed.relative) << " | "
       << s.closed.wins << " / " << s.closed.ties << " / " << s.closed.losses << " | "
       << ratio(s.closed.median_time_ratio) << " |\n";
  }
  md << "\nThe paper: EETS + SQP " << percent(paper_summary(1).relative.mean)
     << " (\"1.3 % better\"), EETS N_ω = 9 " << percent(paper_summary(2).relative.mean)
     << ", decentralised " << percent(paper_summary(3).relative.mean)
     << " (\"35 % less\"), computed from its 10 rows as above.\n\n"
     << "![one shot](relative_oneshot.svg)\n\n![closed loop](relative_closed_loop.svg)\n\n";
}

void report_properties(std::ostream& md, const CompareResult& r) {
  md << "## Exact properties\n\n"
     << "Asserted on the k = 0 plan of every trial (docs/results.md): EETS (3) + SQP ≥ EETS N_ω = "
        "3 (SQP only "
        "replaces a plan it strictly improves); centralised EETS (3) ≥ decentralised EETS (3) (the "
        "centralised "
        "search is exact over a superset of plans); EETS N_ω = 9 ≥ N_ω = 3 and, in Table II, N_ω = "
        "129 ≥ 3 when "
        "the N_ω = 3 plan keeps out of the no-go zones (the option sets are nested, and only a "
        "robot without any "
        "feasible sequence can break the inclusion). Closed-loop comparisons need not hold and are "
        "reported, not "
        "asserted.\n\n";
  if (r.violations.empty()) {
    md << "**Held in every one of the " << r.trials.size() << " trials and " << r.table2.size()
       << " Table II trials.**\n\n";
  } else {
    md << "**VIOLATED " << r.violations.size() << " times:**\n\n";
    for (const auto& v : r.violations) md << "- " << v << "\n";
    md << "\n";
  }
}

void report_table2(std::ostream& md, const CompareResult& r) {
  const PairedSummary ours = table2_summary(r), paper = paper_table2_summary();
  md << "## Table II: 1 robot, 1 target, N = 2, N_ω = 3 against N_ω = 129 (one shot)\n\n"
     << "| | J, the first 7 trials | mean relative gain of N_ω = 129 [95 % CI] | W / T / L | "
        "median time ratio |\n"
     << "|---|---|---|---|---|\n| paper, N_ω = 3 |";
  for (const double v : kPaperTable2Coarse) md << " " << fixed(v, 4);
  md << " | | | |\n| paper, N_ω = 129 |";
  for (const double v : kPaperTable2Fine) md << " " << fixed(v, 4);
  md << " | " << percent(paper.relative.mean) << " on these 7 (\"4 %\" on its 34) | " << paper.wins
     << " / " << paper.ties << " / " << paper.losses << " | |\n| ours, N_ω = 3 |";
  for (std::size_t i = 0; i < std::min<std::size_t>(7, r.table2.size()); ++i)
    md << " " << fixed(r.table2[i].coarse.information, 4);
  md << " | | | |\n| ours, N_ω = 129 |";
  for (std::size_t i = 0; i < std::min<std::size_t>(7, r.table2.size()); ++i)
    md << " " << fixed(r.table2[i].fine.information, 4);
  md << " | " << interval(ours.relative) << " (" << r.table2.size() << " trials) | " << ours.wins
     << " / " << ours.ties << " / " << ours.losses << " | " << ratio(ours.median_time_ratio)
     << " |\n\n"
     << "Trial files: `" << (r.options.out / "table2").string()
     << "/NNN.yaml`; N_ω = 129 is `--options 129`.\n\n";
}

void report_fig1(std::ostream& md, const CompareResult& r) {
  md << "## Fig. 1: the information matrix, not a scalar\n\n"
     << "scenarios/default.yaml (the paper's priors) with T = 10; both prior information matrices "
        "rotated by "
        "0°, 60° and 120°: the same eigenvalues (0.4384, 4.5616 and 0.6972, 4.3028) and "
        "determinants (2 and 3), "
        "different directions of the uncertainty, hence different trajectories.\n\n"
     << "| rotation | I_1(0) | I_2(0) | final λ_min per target | final poses "
        "|\n|---|---|---|---|---|\n";
  for (const auto& run : r.fig1) {
    md << "| " << fixed(run.rotation * 180.0 / 3.141592653589793, 0) << "°";
    for (const auto& t : run.scenario.targets)
      md << " | [[" << fixed(t.information(0, 0), 4) << ", " << fixed(t.information(0, 1), 4)
         << "], [" << fixed(t.information(1, 0), 4) << ", " << fixed(t.information(1, 1), 4)
         << "]]";
    md << " |";
    for (const auto& t : run.record.back().targets)
      md << " " << t.id << " " << fixed(min_eigenvalue(t), 2);
    md << " |";
    for (const auto& robot : run.record.back().robots)
      md << " " << robot.id << " (" << fixed(robot.pose.x, 2) << ", " << fixed(robot.pose.y, 2)
         << ")";
    md << " |\n";
  }
  md << "\n![Fig. 1](fig1.svg)\n\nFiles: `" << (r.options.out / "fig1").string()
     << "/fig1-rotation-{0,60,120}.yaml` (rerun each with `vantage sim --scenario FILE`).\n\n";
}

void report_distributed(std::ostream& md, const CompareResult& r) {
  if (r.distributed.empty()) return;
  int identical = 0;
  for (const auto& d : r.distributed) identical += d.identical ? 1 : 0;
  md << "## Over DDS\n\nThe first " << r.options.distributed
     << " trials, every method, run again with `vantage run` "
     << "(world, planner and agents as separate processes over DDS on localhost, one domain per "
        "run, "
     << r.options.domain_base << " … "
     << r.options.domain_base + static_cast<int>(r.distributed.size()) - 1
     << "), compared line by line with the in-process record, plan timings aside: " << identical
     << " of " << r.distributed.size() << " identical.\n\n";
  for (const auto& d : r.distributed)
    if (!d.identical)
      md << "- trial " << d.trial << ", " << r.methods[d.method].key << " (domain " << d.domain
         << "): " << d.problem << "\n";
  md << "\n";
}

void report_interpretation(std::ostream& md, const CompareResult& r,
                           const std::vector<MethodSummary>& summaries) {
  std::vector<double> one_shot, closed, paper;
  for (const auto& t : r.trials) {
    one_shot.push_back(t.one_shot[0].information);
    closed.push_back(t.closed[0].final_lambda_min);
  }
  for (const auto& row : kPaperTable1) paper.push_back(row[0].gain);
  auto summary_of = [&](const std::string& key) -> const MethodSummary& {
    const std::size_t m = method_index(r, key);
    for (const auto& s : summaries)
      if (s.method == m) return s;
    throw std::logic_error("no summary of " + key);
  };
  const PairedSummary* sqp_summary = &summary_of("eets3+sqp").closed;
  const MethodSummary& dec = summary_of("dec-eets3");
  const MethodSummary& fine = summary_of("eets9");
  md << "## Which of our tables is the paper's \"information gain\"\n\n"
     << "The **one-shot** table. (1) The paper's times are those of one solve (0.12 s for EETS N_ω "
        "= 3, 40 s "
        "for N_ω = 9, in MATLAB): a whole mission would take T times as long. (2) Its values, "
        "median "
     << fixed(median(paper), 2)
     << " for EETS N_ω = 3, are the size of a prior λ_min (0.44 or 0.70 here) plus "
     << "three steps of bearings: our one-shot J has median " << fixed(median(one_shot), 2)
     << ", while the final λ_min of a closed-loop mission to T = " << r.options.trial.steps
     << " has median " << fixed(median(closed), 1)
     << ". (3) In every row of its Table I EETS + SQP is at least EETS, which is an "
     << "exact property of one plan only: in closed loop a better first plan leads elsewhere, and "
        "here EETS + SQP "
     << "ends below EETS in " << (sqp_summary ? sqp_summary->losses : 0) << " of "
     << r.trials.size()
     << " missions. The closed-loop table is what a user of the system gets; the one-shot table is "
        "what the "
        "paper measured.\n\n"
     << "Where the two tables disagree: the decentralised loss is "
     << percent(dec.one_shot.relative.mean) << " one shot but " << percent(dec.closed.relative.mean)
     << " in closed loop (the paper's 35 % is closer to the latter); EETS N_ω = 9 gains "
     << percent(fine.one_shot.relative.mean) << " one shot but "
     << percent(fine.closed.relative.mean)
     << " in closed loop: a difference too small to matter in one plan adds up over T "
        "re-plans.\n\n";
}

void report_rerun(std::ostream& md, const CompareResult& r) {
  md << "## Rerunning a row\n\nTrial " << r.options.plot_trial
     << " (records and plots of every method in `"
     << (r.options.out / "runs" / trial_number(r.options.plot_trial)).string() << "/`):\n\n"
     << "| Method | one shot | closed loop | over DDS |\n|---|---|---|---|\n";
  for (std::size_t m = 0; m < r.methods.size(); ++m) {
    const std::string flags = r.methods[m].flags();
    const bool runnable =
        r.methods[m].turn_rate_options == 3 && r.methods[m].objective == ObjectiveKind::min_eig;
    md << "| " << r.methods[m].label << " | `" << rerun_command(r, "plan", r.options.plot_trial, m)
       << "` | `" << rerun_command(r, "sim", r.options.plot_trial, m) << "` | "
       << (runnable ? "`" + rerun_command(r, "run", r.options.plot_trial, m) + "`"
                    : std::string("edit the file (`vantage run` takes --mode and --method only)"))
       << " |\n";
  }
  md << "\n![λ_min against step]("
     << "lambda_trial_" << trial_number(r.options.plot_trial) << ".svg)\n";
}

}  // namespace

std::vector<std::string> write_compare_outputs(const CompareResult& r) {
  const auto& dir = r.options.out;
  const auto summaries = method_summaries(r);
  std::vector<std::string> written;
  auto put = [&](const std::string& name, const std::string& text) {
    write_file(dir / name, text);
    written.push_back((dir / name).string());
  };
  put("trials.csv", trials_csv(r));
  put("table2.csv", table2_csv(r));
  put("relative_oneshot.svg", relative_figure(r, summaries, false));
  put("relative_closed_loop.svg", relative_figure(r, summaries, true));
  put("lambda_trial_" + trial_number(r.options.plot_trial) + ".svg", lambda_figure(r));
  put("fig1.svg", fig1_figure(r));
  for (const auto& run : r.fig1)
    (void)world::write_outputs(run.scenario, run.record,
                               (dir / "fig1" / run.scenario.name).string());
  for (std::size_t m = 0; m < r.methods.size(); ++m)
    (void)world::write_outputs(
        r.methods[m].applied_to(r.plot_trial_scenario), r.plot_trial_records.at(m),
        (dir / "runs" / trial_number(r.options.plot_trial) / r.methods[m].key).string());
  std::ostringstream md;
  report_header(md, r);
  report_table1(md, r, summaries);
  report_beside_paper(md, r, summaries);
  report_bound_share(md, r);
  report_closed_loop(md, r);
  report_statistics(md, r, summaries);
  report_properties(md, r);
  report_table2(md, r);
  report_fig1(md, r);
  report_distributed(md, r);
  report_interpretation(md, r, summaries);
  report_rerun(md, r);
  put("report.md", md.str());
  return written;
}

void print_compare_summary(std::ostream& out, const CompareResult& r) {
  const auto summaries = method_summaries(r);
  const auto& o = r.options;
  out << "vantage compare: " << r.trials.size() << " trials (seed " << o.seed << ", "
      << o.trial.robots << " robots, " << o.trial.targets << " targets, "
      << to_string(o.trial.layout) << ", T = " << o.trial.steps << "), " << r.methods.size()
      << " methods, " << fixed(r.wall_seconds, 1) << " s\n";
  out << "  against EETS N_ω = 3         one shot: rel. J [95 % CI]         W/T/L      time   "
         "closed loop: rel. λ_min [95 % CI]     W/T/L      time\n";
  for (const auto& s : summaries) {
    auto wtl = [](const PairedSummary& p) {
      return std::to_string(p.wins) + "/" + std::to_string(p.ties) + "/" + std::to_string(p.losses);
    };
    out << "  " << std::left << std::setw(30) << r.methods[s.method].key << std::setw(36)
        << interval(s.one_shot.relative) << std::setw(11) << wtl(s.one_shot) << std::setw(8)
        << ratio(s.one_shot.median_time_ratio) << std::setw(38) << interval(s.closed.relative)
        << std::setw(11) << wtl(s.closed) << ratio(s.closed.median_time_ratio) << std::right
        << "\n";
  }
  const PairedSummary t2 = table2_summary(r);
  out << "  Table II (N_ω = 129 against 3, 1 robot, 1 target, N = 2): " << interval(t2.relative)
      << ", W/T/L " << t2.wins << "/" << t2.ties << "/" << t2.losses << " (paper: +4 %)\n";
  out << "  turn rates at ±ω_max (k = 0 plans, all / first; paper 70 %):";
  for (std::size_t m = 0; m < r.methods.size(); ++m) {
    const BoundShare b = bound_share(r, m);
    out << (m ? ", " : " ") << r.methods[m].key << " " << fixed(100.0 * b.all, 1) << " / "
        << fixed(100.0 * b.first, 1) << " %";
  }
  out << "\n  beside the paper (mean in its 95 % interval):";
  for (const auto& m : paper_matches(r, summaries))
    out << " " << kPaperColumns[m.column] << " " << (m.within() ? "inside" : "OUTSIDE") << " ("
        << percent(m.ours.relative.mean) << " vs " << percent(m.paper.relative.mean) << ")";
  out << "\n";
  if (r.violations.empty()) {
    out << "  exact properties: held in every trial\n";
  } else {
    out << "  exact properties VIOLATED " << r.violations.size() << " times:\n";
    for (const auto& v : r.violations) out << "    " << v << "\n";
  }
  if (!r.distributed.empty()) {
    int identical = 0;
    for (const auto& d : r.distributed) identical += d.identical ? 1 : 0;
    out << "  over DDS: " << identical << " of " << r.distributed.size()
        << " records identical to the in-process ones (timings aside)\n";
    for (const auto& d : r.distributed)
      if (!d.identical)
        out << "    trial " << d.trial << " " << r.methods[d.method].key << ": " << d.problem
            << "\n";
  }
  out << "  report " << (o.out / "report.md").string() << ", table "
      << (o.out / "trials.csv").string() << "\n";
}

namespace {

/// How well one layout matches the paper's Table I: means inside its intervals, then the
/// sum of |offset| (smaller is closer).
struct LayoutMatch {
  int inside = 0;
  double distance = 0.0;
};
LayoutMatch layout_match(const CompareResult& r) {
  LayoutMatch out;
  for (const auto& m : paper_matches(r, method_summaries(r))) {
    out.inside += m.within() ? 1 : 0;
    out.distance += std::fabs(m.offset());
  }
  return out;
}

/// The layout that matches the paper best (most means inside, then the smallest distance).
std::size_t best_layout(const std::vector<CompareResult>& results) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < results.size(); ++i) {
    const LayoutMatch a = layout_match(results[i]), b = layout_match(results[best]);
    if (a.inside > b.inside || (a.inside == b.inside && a.distance < b.distance)) best = i;
  }
  return best;
}

}  // namespace

std::string layouts_report(const std::vector<CompareResult>& results) {
  std::ostringstream md;
  md << "# Vantage comparison: layouts beside the paper\n\n"
     << "Table I (one plan at k = 0) of each layout beside the paper's, with the paper's 95 % "
        "intervals from its 10 rows (docs/results.md, \"Beside the paper\"). Each layout's full "
        "report is in its own directory.\n\n"
     << "| against EETS N_ω = 3 | paper: mean [95 % CI]";
  for (const auto& r : results) md << " | `" << to_string(r.options.trial.layout) << "`";
  md << " |\n|---|---";
  for (std::size_t i = 0; i < results.size(); ++i) md << "|---";
  md << "|\n";
  std::vector<std::vector<PaperMatch>> matches;
  for (const auto& r : results) matches.push_back(paper_matches(r, method_summaries(r)));
  for (std::size_t c = 0; c + 1 < kPaperColumns.size(); ++c) {
    const auto& first = results.front();
    md << "| " << first.methods[method_index(first, kPaperColumns[c + 1])].label << " | "
       << interval(matches.front()[c].paper.relative);
    for (const auto& m : matches)
      md << " | " << interval(m[c].ours.relative) << " (" << pass_mark(m[c].within()) << ", "
         << fixed(m[c].offset(), 2) << ")";
    md << " |\n";
  }
  md << "| median J of EETS N_ω = 3 | " << fixed(paper_median_j(), 2);
  for (const auto& r : results) {
    std::vector<double> j;
    for (const auto& t : r.trials) j.push_back(t.one_shot[0].information);
    md << " | " << fixed(median(j), 2);
  }
  md << " |\n| decentralised exact ties | 0 of 10";
  for (const auto& r : results)
    md << " | " << decentralised_ties(r, method_summaries(r)) << " of " << r.trials.size();
  md << " |\n| EETS N_ω = 3 turn rates at ±ω_max, all / first | 70 %";
  for (const auto& r : results) {
    const BoundShare b = bound_share(r, 0);
    md << " | " << fixed(100.0 * b.all, 1) << " / " << fixed(100.0 * b.first, 1) << " %";
  }
  md << " |\n| report";
  md << " | ";
  for (const auto& r : results) md << " | `" << (r.options.out / "report.md").string() << "`";
  md << " |\n\nIn parentheses: whether our mean lies inside the paper's interval, and our mean "
        "minus the paper's in half-widths of that interval.\n\n";
  const std::size_t best = best_layout(results);
  const LayoutMatch m = layout_match(results[best]);
  md << "**`" << to_string(results[best].options.trial.layout)
     << "` matches the paper best**: " << m.inside << " of 3 means inside its intervals, "
     << fixed(m.distance, 2) << " half-widths from its means in all.";
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (i == best) continue;
    const LayoutMatch o = layout_match(results[i]);
    md << " `" << to_string(results[i].options.trial.layout) << "`: " << o.inside << " of 3, "
       << fixed(o.distance, 2) << " half-widths.";
  }
  md << "\n";
  return md.str();
}

void print_layouts_summary(std::ostream& out, const std::vector<CompareResult>& results) {
  const std::size_t best = best_layout(results);
  out << "vantage compare: layouts beside the paper's Table I (means in its 95 % intervals):\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const LayoutMatch m = layout_match(results[i]);
    out << "  " << std::left << std::setw(10) << to_string(results[i].options.trial.layout)
        << std::right << m.inside << " of 3 inside, " << fixed(m.distance, 2)
        << " half-widths from the paper's means" << (i == best ? "  <- matches best" : "") << "\n";
  }
}

}  // namespace vantage::cli
