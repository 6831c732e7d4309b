// The run plot as a standalone SVG, written by hand (no plotting library).
//
// Layout: a square plot area of kPlotSize x kPlotSize px in world coordinates (equal axis
// scaling, y up), tick labels left and below, the title above and the legend on the right.
// Everything that lives in the world is drawn inside one clipped group whose data-*
// attributes give the world window and its pixel rectangle, so a test (or a reader) can map
// the emitted pixel geometry back to metres:
//   px = data-px-left + (x - data-world-x0) * data-px-per-m
//   py = data-px-top  + (data-world-y1 - y) * data-px-per-m

#include "vantage/plot/plot.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "plot_panels.hpp"
#include "vantage/estimation/ellipse.hpp"
#include "vantage/estimation/filter.hpp"
#include "vantage/io/output_error.hpp"
#include "vantage/model/sym2.hpp"
#include "vantage/model/xml_text.hpp"

namespace vantage {

namespace {

constexpr double kPlotSize = 800.0;        // px, square plot area
constexpr double kLeft = 80.0;             // px, room for the y tick labels
constexpr double kBottom = 60.0;           // px, room for the x tick labels
constexpr double kLegendWidth = 290.0;     // px, right of the plot area
constexpr double kMaxPixelRadius = 1.0e5;  // px, clamp for absurd ellipses

constexpr const char* kFinalColour = "#d62728";
constexpr const char* kPriorColour = "#8a8a8a";
constexpr const char* kNoGoColour = "#b71c1c";

// ------------------------------------------------------------------------------- formatting

std::string num(double value, int decimals = 2) {
  if (!std::isfinite(value)) return "0";
  if (std::fabs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;  // no "-0.00"
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string exact(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string short_num(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

/// Distinct robot colours: a colour-blind-friendly palette without reds (reserved for the
/// estimates and the no-go zones) and greys (the priors); golden-angle hues beyond it.
std::string robot_colour(std::size_t index) {
  static const char* const palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b",
                                        "#17becf", "#bcbd22", "#393b79", "#e377c2", "#637939"};
  constexpr std::size_t n = sizeof palette / sizeof palette[0];
  if (index < n) return palette[index];
  const double hue = std::fmod(static_cast<double>(index) * 137.50776405, 360.0);
  return "hsl(" + num(hue, 1) + ",65%,40%)";
}

// ------------------------------------------------------------------------------- geometry

bool finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

using Ellipse = ConfidenceEllipse;
constexpr auto ellipse_95 = confidence_ellipse_95;

struct Box {
  double x0 = std::numeric_limits<double>::infinity();
  double y0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity();
  double y1 = -std::numeric_limits<double>::infinity();
  [[nodiscard]] bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  void add(double x, double y, double hw = 0.0, double hh = 0.0) {
    if (!finite(x, y) || !std::isfinite(hw) || !std::isfinite(hh)) return;
    x0 = std::min(x0, x - hw);
    x1 = std::max(x1, x + hw);
    y0 = std::min(y0, y - hh);
    y1 = std::max(y1, y + hh);
  }
};

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `count` intervals.
double nice_step(double span, int count) {
  const double raw = span / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  const double nice = fraction < 1.5 ? 1.0 : fraction < 3.5 ? 2.0 : fraction < 7.5 ? 5.0 : 10.0;
  return nice * magnitude;
}

/// The world window mapped onto the square plot area.
struct Transform {
  double x0 = 0.0, y0 = 0.0, span = 1.0;  ///< world window [x0, x0+span] x [y0, y0+span]
  double left = kLeft, top = 0.0;         ///< pixel position of the plot area
  [[nodiscard]] double scale() const { return kPlotSize / span; }
  [[nodiscard]] double px(double x) const { return left + (x - x0) * scale(); }
  [[nodiscard]] double py(double y) const { return top + (y0 + span - y) * scale(); }
};

// ------------------------------------------------------------------------------- data

struct Trajectory {
  std::string id;
  std::string colour;
  std::vector<Pose> poses;
};

struct TargetView {
  std::string id;
  double x = 0.0, y = 0.0;
  double information[3] = {0.0, 0.0, 0.0};
};

void add_ellipse_svg(std::ostringstream& svg, const Transform& t, const TargetView& target,
                     const Ellipse& e, const char* cls, const char* style) {
  if (!e.ok || !finite(target.x, target.y)) return;
  const double cx = t.px(target.x);
  const double cy = t.py(target.y);
  const double rx = std::min(e.major * t.scale(), kMaxPixelRadius);
  const double ry = std::min(e.minor * t.scale(), kMaxPixelRadius);
  // The pixel y axis points down, so a counter-clockwise world angle is a negative rotation.
  const double degrees = -e.angle * 180.0 / std::numbers::pi;
  svg << "<ellipse class=\"" << cls << "\" data-target=\"" << xml_escape(target.id) << "\" cx=\""
      << num(cx, 3) << "\" cy=\"" << num(cy, 3) << "\" rx=\"" << num(rx, 3) << "\" ry=\""
      << num(ry, 3) << "\" transform=\"rotate(" << num(degrees, 4) << ' ' << num(cx, 3) << ' '
      << num(cy, 3) << ")\" " << style << "/>\n";
}

/// A true target position.
struct Truth {
  std::string id;
  double x, y;
};

/// Everything the plot shows, gathered from the scenario and the record.
struct PlotData {
  std::vector<Trajectory> trajectories;  ///< scenario order, then robots only the record knows
  std::vector<Truth> truths;
  std::vector<TargetView> priors;  ///< the scenario's
  std::vector<TargetView> finals;  ///< the last record line's
  double no_go = 0.0;
};

PlotData gather(const Scenario& scenario, const PlotTrace& trace) {
  PlotData data;
  // ---- trajectories, in scenario order, then any robot only the record knows.
  std::vector<Trajectory>& trajectories = data.trajectories;
  std::map<std::string, std::size_t> robot_index;
  auto trajectory_of = [&](const std::string& id) -> Trajectory& {
    auto [it, inserted] = robot_index.emplace(id, trajectories.size());
    if (inserted) {
      trajectories.push_back(Trajectory{id, robot_colour(trajectories.size()), {}});
    }
    return trajectories[it->second];
  };
  for (const auto& robot : scenario.robots) trajectory_of(robot.id);
  for (const auto& recorded : trace.trajectories())
    trajectory_of(recorded.id).poses = recorded.poses;

  // ---- targets: truth, prior (scenario) and final (last record line) estimates.
  std::map<std::string, std::size_t> truth_index;
  auto add_truth = [&](const std::string& id, double x, double y) {
    if (truth_index.count(id) != 0 || !finite(x, y)) return;
    truth_index.emplace(id, data.truths.size());
    data.truths.push_back(Truth{id, x, y});
  };
  for (const auto& target : scenario.targets) {
    add_truth(target.id, target.position.x(), target.position.y());
    TargetView prior{target.id, target.estimate.x(), target.estimate.y(), {}};
    prior.information[0] = target.information(0, 0);
    prior.information[1] = 0.5 * (target.information(0, 1) + target.information(1, 0));
    prior.information[2] = target.information(1, 1);
    data.priors.push_back(prior);
  }
  if (!trace.empty()) {
    for (const auto& target : trace.last_targets()) {
      add_truth(target.id, target.truth.x(), target.truth.y());
      TargetView view{target.id, target.estimate.x(), target.estimate.y(), {}};
      for (int i = 0; i < 3; ++i) view.information[i] = target.information[i];
      data.finals.push_back(view);
    }
  }
  data.no_go = std::isfinite(scenario.no_go_radius) ? scenario.no_go_radius : 0.0;
  return data;
}

// ------------------------------------------------------------------------------- scales

/// The square world window of the plot (Transform without its pixel position): everything,
/// with the ellipses allowed to widen the view only so far, and a 4 % margin.
Transform world_window(const Scenario& scenario, const PlotData& data) {
  const double no_go = data.no_go;
  Box box;
  for (const auto& robot : scenario.robots) box.add(robot.pose.x, robot.pose.y);
  for (const auto& trajectory : data.trajectories) {
    for (const auto& pose : trajectory.poses) box.add(pose.x, pose.y);
  }
  for (const auto& truth : data.truths) box.add(truth.x, truth.y);
  for (const auto& prior : data.priors) box.add(prior.x, prior.y);
  for (const auto& target : data.finals) {
    box.add(target.x, target.y, std::max(no_go, 0.0), std::max(no_go, 0.0));
  }
  if (box.empty()) box = Box{-1.0, -1.0, 1.0, 1.0};
  {
    const double span = std::max(box.x1 - box.x0, box.y1 - box.y0);
    const double reach = span > 1e-9 ? 0.5 * span : 1.0;  // how far ellipses may widen it
    const Box limit{box.x0 - reach, box.y0 - reach, box.x1 + reach, box.y1 + reach};
    Box with_ellipses = box;
    auto add_ellipse = [&](const TargetView& target) {
      const Ellipse e =
          ellipse_95(target.information[0], target.information[1], target.information[2]);
      if (e.ok) with_ellipses.add(target.x, target.y, e.half_w, e.half_h);
    };
    for (const auto& prior : data.priors) add_ellipse(prior);
    for (const auto& target : data.finals) add_ellipse(target);
    box.x0 = std::max(with_ellipses.x0, limit.x0);
    box.y0 = std::max(with_ellipses.y0, limit.y0);
    box.x1 = std::min(with_ellipses.x1, limit.x1);
    box.y1 = std::min(with_ellipses.y1, limit.y1);
  }
  double span = std::max(box.x1 - box.x0, box.y1 - box.y0);
  if (!(span > 1e-9)) span = std::max(2.0 * no_go, 2.0);
  span *= 1.08;  // 4 % margin on each side
  const double centre_x = 0.5 * (box.x0 + box.x1);
  const double centre_y = 0.5 * (box.y0 + box.y1);
  Transform t;
  t.span = span;
  t.x0 = centre_x - 0.5 * span;
  t.y0 = centre_y - 0.5 * span;
  return t;
}

// ------------------------------------------------------------------------------- title

std::vector<std::string> title_lines(const Scenario& scenario, const PlotTrace& trace,
                                     const std::vector<TargetView>& finals) {
  std::vector<std::string> title;
  title.push_back(scenario.name.empty() ? std::string("(unnamed scenario)") : scenario.name);
  {
    std::string line = "T = " + std::to_string(scenario.steps) + " steps";
    if (trace.empty()) {
      line += ", no record lines";
    } else {
      line += " (recorded k = " + std::to_string(trace.first_k()) + "\u2026" +
              std::to_string(trace.last_k()) + ")";
    }
    line += ", " + std::string(to_string(scenario.planner.mode)) + " " +
            to_string(scenario.planner.method) + ", objective " +
            to_string(scenario.planner.objective);
    title.push_back(line);
  }
  if (!finals.empty()) {
    constexpr std::size_t per_line = 6;
    for (std::size_t i = 0; i < finals.size(); i += per_line) {
      std::string line = i == 0 ? "final \u03bb_min(I): " : "";
      for (std::size_t j = i; j < std::min(finals.size(), i + per_line); ++j) {
        if (j != i) line += ", ";
        line += finals[j].id + " = " +
                short_num(lambda_min({finals[j].information[0], finals[j].information[1],
                                      finals[j].information[2]}));
      }
      title.push_back(line);
    }
  }
  return title;
}

void write_header(std::ostringstream& svg, const Transform& t, double width, double height,
                  const std::vector<std::string>& title) {
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(width, 0)
      << "\" height=\"" << num(height, 0) << "\" viewBox=\"0 0 " << num(width, 0) << ' '
      << num(height, 0) << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  svg << "<title>" << xml_escape(title.front()) << "</title>\n";
  svg << "<defs><clipPath id=\"plot-clip\"><rect x=\"" << num(t.left) << "\" y=\"" << num(t.top)
      << "\" width=\"" << num(kPlotSize) << "\" height=\"" << num(kPlotSize)
      << "\"/></clipPath></defs>\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";

  double y = 30.0;
  for (std::size_t i = 0; i < title.size(); ++i) {
    svg << "<text class=\"title\" x=\"" << num(t.left) << "\" y=\"" << num(y) << "\" "
        << (i == 0 ? "font-size=\"20\" font-weight=\"bold\"" : "font-size=\"13\" fill=\"#333\"")
        << ">" << xml_escape(title[i]) << "</text>\n";
    y += i == 0 ? 24.0 : 18.0;
  }
}

// ------------------------------------------------------------------------------- axes

/// Grid, frame, tick labels and axis names. Returns the grid step [m].
double write_axes(std::ostringstream& svg, const Transform& t) {
  const double span = t.span;
  const double step = nice_step(span, 8);
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  svg << "<g class=\"grid\" stroke=\"#e3e3e3\" stroke-width=\"1\">\n";
  std::ostringstream labels;
  for (double v = std::ceil(t.x0 / step) * step; v <= t.x0 + span + 1e-9 * step; v += step) {
    const double p = t.px(v);
    svg << "<line x1=\"" << num(p) << "\" y1=\"" << num(t.top) << "\" x2=\"" << num(p) << "\" y2=\""
        << num(t.top + kPlotSize) << "\"/>\n";
    labels << "<text x=\"" << num(p) << "\" y=\"" << num(t.top + kPlotSize + 18.0)
           << "\" text-anchor=\"middle\">" << num(v, decimals) << "</text>\n";
  }
  for (double v = std::ceil(t.y0 / step) * step; v <= t.y0 + span + 1e-9 * step; v += step) {
    const double p = t.py(v);
    svg << "<line x1=\"" << num(t.left) << "\" y1=\"" << num(p) << "\" x2=\""
        << num(t.left + kPlotSize) << "\" y2=\"" << num(p) << "\"/>\n";
    labels << "<text x=\"" << num(t.left - 8.0) << "\" y=\"" << num(p + 4.0)
           << "\" text-anchor=\"end\">" << num(v, decimals) << "</text>\n";
  }
  svg << "</g>\n";
  svg << "<rect class=\"frame\" x=\"" << num(t.left) << "\" y=\"" << num(t.top) << "\" width=\""
      << num(kPlotSize) << "\" height=\"" << num(kPlotSize)
      << "\" fill=\"none\" stroke=\"#444\" stroke-width=\"1\"/>\n";
  svg << "<g class=\"ticks\" font-size=\"12\" fill=\"#333\">\n" << labels.str() << "</g>\n";
  svg << "<text x=\"" << num(t.left + 0.5 * kPlotSize) << "\" y=\"" << num(t.top + kPlotSize + 44.0)
      << "\" text-anchor=\"middle\" font-size=\"14\">x [m]</text>\n";
  svg << "<text x=\"22\" y=\"" << num(t.top + 0.5 * kPlotSize)
      << "\" text-anchor=\"middle\" font-size=\"14\" transform=\"rotate(-90 22 "
      << num(t.top + 0.5 * kPlotSize) << ")\">y [m]</text>\n";
  return step;
}

// ------------------------------------------------------------------------------- targets

/// No-go zones around the final estimates, the priors (faint) and the final ellipses: what
/// lies under the trajectories.
void write_estimate_regions(std::ostringstream& svg, const Transform& t, const PlotData& data) {
  if (data.no_go > 0.0) {
    for (const auto& target : data.finals) {
      if (!finite(target.x, target.y)) continue;
      svg << "<circle class=\"no-go\" data-target=\"" << xml_escape(target.id) << "\" cx=\""
          << num(t.px(target.x), 3) << "\" cy=\"" << num(t.py(target.y), 3) << "\" r=\""
          << num(std::min(data.no_go * t.scale(), kMaxPixelRadius), 3) << "\" fill=\""
          << kNoGoColour << "\" fill-opacity=\"0.05\" stroke=\"" << kNoGoColour
          << "\" stroke-width=\"1.5\" stroke-dasharray=\"8 5\"/>\n";
    }
  }
  for (const auto& prior : data.priors) {
    add_ellipse_svg(svg, t, prior,
                    ellipse_95(prior.information[0], prior.information[1], prior.information[2]),
                    "prior-ellipse",
                    "fill=\"none\" stroke=\"#8a8a8a\" stroke-width=\"1\" stroke-opacity=\"0.7\"");
  }
  for (const auto& prior : data.priors) {
    if (!finite(prior.x, prior.y)) continue;
    svg << "<circle class=\"prior-estimate\" data-target=\"" << xml_escape(prior.id) << "\" cx=\""
        << num(t.px(prior.x), 3) << "\" cy=\"" << num(t.py(prior.y), 3) << "\" r=\"3.5\" fill=\""
        << kPriorColour << "\" fill-opacity=\"0.7\"/>\n";
  }
  for (const auto& target : data.finals) {
    add_ellipse_svg(
        svg, t, target,
        ellipse_95(target.information[0], target.information[1], target.information[2]),
        "final-ellipse",
        "fill=\"#d62728\" fill-opacity=\"0.08\" stroke=\"#d62728\" stroke-width=\"1.5\"");
  }
}

/// True targets (black crosses), final estimates (dots) and the target labels: on top.
void write_targets(std::ostringstream& svg, const Transform& t, const PlotData& data) {
  for (const auto& truth : data.truths) {
    const double x = t.px(truth.x);
    const double y = t.py(truth.y);
    svg << "<path class=\"truth\" data-target=\"" << xml_escape(truth.id) << "\" d=\"M"
        << num(x - 6.0) << ',' << num(y - 6.0) << " L" << num(x + 6.0) << ',' << num(y + 6.0)
        << " M" << num(x - 6.0) << ',' << num(y + 6.0) << " L" << num(x + 6.0) << ','
        << num(y - 6.0) << "\" stroke=\"black\" stroke-width=\"2.2\" fill=\"none\"/>\n";
  }
  for (const auto& target : data.finals) {
    if (!finite(target.x, target.y)) continue;
    svg << "<circle class=\"final-estimate\" data-target=\"" << xml_escape(target.id) << "\" cx=\""
        << num(t.px(target.x), 3) << "\" cy=\"" << num(t.py(target.y), 3) << "\" r=\"4\" fill=\""
        << kFinalColour << "\" stroke=\"white\" stroke-width=\"0.8\"/>\n";
  }
  for (const auto& truth : data.truths) {
    svg << "<text class=\"target-label\" x=\"" << num(t.px(truth.x) + 8.0) << "\" y=\""
        << num(t.py(truth.y) - 8.0) << "\" font-size=\"13\" font-weight=\"bold\">"
        << xml_escape(truth.id) << "</text>\n";
  }
}

// ------------------------------------------------------------------------------- trajectories

/// Trajectories with start and end markers.
void write_trajectories(std::ostringstream& svg, const Transform& t, const Scenario& scenario,
                        const std::vector<Trajectory>& trajectories) {
  for (const auto& trajectory : trajectories) {
    if (trajectory.poses.empty()) continue;
    svg << "<polyline class=\"trajectory\" data-robot=\"" << xml_escape(trajectory.id)
        << "\" fill=\"none\" stroke=\"" << trajectory.colour
        << "\" stroke-width=\"2\" stroke-linejoin=\"round\" stroke-linecap=\"round\" points=\"";
    for (std::size_t i = 0; i < trajectory.poses.size(); ++i) {
      if (i != 0) svg << ' ';
      svg << num(t.px(trajectory.poses[i].x)) << ',' << num(t.py(trajectory.poses[i].y));
    }
    svg << "\"/>\n";
  }
  for (std::size_t r = 0; r < trajectories.size(); ++r) {
    const Trajectory& trajectory = trajectories[r];
    // A robot without recorded poses still shows where it starts (scenario pose).
    Pose start;
    bool have_start = false;
    if (!trajectory.poses.empty()) {
      start = trajectory.poses.front();
      have_start = true;
    } else if (r < scenario.robots.size() && scenario.robots[r].id == trajectory.id) {
      start = scenario.robots[r].pose;
      have_start = finite(start.x, start.y);
    }
    if (have_start) {
      svg << "<circle class=\"start\" data-robot=\"" << xml_escape(trajectory.id) << "\" cx=\""
          << num(t.px(start.x)) << "\" cy=\"" << num(t.py(start.y)) << "\" r=\"5\" fill=\"white\""
          << " stroke=\"" << trajectory.colour << "\" stroke-width=\"2\"/>\n";
    }
    if (trajectory.poses.empty()) continue;
    const Pose& end = trajectory.poses.back();
    const double heading = std::isfinite(end.phi) ? end.phi : 0.0;
    const double dx = std::cos(heading);
    const double dy = -std::sin(heading);  // pixel y points down
    const double ex = t.px(end.x);
    const double ey = t.py(end.y);
    const double tip_x = ex + 11.0 * dx, tip_y = ey + 11.0 * dy;
    const double back_x = ex - 5.0 * dx, back_y = ey - 5.0 * dy;
    svg << "<polygon class=\"end\" data-robot=\"" << xml_escape(trajectory.id) << "\" points=\""
        << num(tip_x) << ',' << num(tip_y) << ' ' << num(back_x - 6.0 * dy) << ','
        << num(back_y + 6.0 * dx) << ' ' << num(back_x + 6.0 * dy) << ',' << num(back_y - 6.0 * dx)
        << "\" fill=\"" << trajectory.colour
        << "\" stroke=\"white\" stroke-width=\"0.8\" stroke-linejoin=\"round\"/>\n";
  }
}

/// The world, clipped to the plot area; its data-* attributes map pixels back to metres
/// (see the top of this file).
void write_world(std::ostringstream& svg, const Transform& t, const Scenario& scenario,
                 const PlotData& data) {
  svg << "<g id=\"plot-area\" clip-path=\"url(#plot-clip)\" data-world-x0=\"" << exact(t.x0)
      << "\" data-world-y0=\"" << exact(t.y0) << "\" data-world-x1=\"" << exact(t.x0 + t.span)
      << "\" data-world-y1=\"" << exact(t.y0 + t.span) << "\" data-px-left=\"" << exact(t.left)
      << "\" data-px-top=\"" << exact(t.top) << "\" data-px-per-m=\"" << exact(t.scale())
      << "\">\n";
  write_estimate_regions(svg, t, data);
  write_trajectories(svg, t, scenario, data.trajectories);
  write_targets(svg, t, data);
  svg << "</g>\n";
}

// ------------------------------------------------------------------------------- legend

/// Rows of the legend: a header, one per robot, six symbols, two notes.
double legend_height(const PlotData& data) {
  return 24.0 * static_cast<double>(data.trajectories.size() + 8) + 36.0;
}

/// One row per robot, then one per symbol, then two notes (`grid_step` [m] is one).
void write_legend(std::ostringstream& svg, const Transform& t, const PlotData& data,
                  double grid_step) {
  const double x = t.left + kPlotSize + 20.0;
  double y = t.top;
  svg << "<g class=\"legend\" font-size=\"13\">\n";
  svg << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(kLegendWidth - 30.0)
      << "\" height=\"" << num(legend_height(data))
      << "\" fill=\"white\" stroke=\"#999\" stroke-width=\"1\" rx=\"4\"/>\n";
  y += 24.0;
  svg << "<text x=\"" << num(x + 12.0) << "\" y=\"" << num(y)
      << "\" font-weight=\"bold\">Legend</text>\n";
  const double sx = x + 29.0;  // symbol centre
  const double tx = x + 54.0;  // text column
  // Emits one row: `symbol` draws itself centred on (sx, cy).
  auto row = [&](const auto& symbol, const std::string& text) {
    y += 24.0;
    symbol(y);
    svg << "<text x=\"" << num(tx) << "\" y=\"" << num(y + 4.5) << "\">" << xml_escape(text)
        << "</text>\n";
  };
  for (const auto& trajectory : data.trajectories) {
    row(
        [&](double cy) {
          svg << "<line x1=\"" << num(sx - 15.0) << "\" y1=\"" << num(cy) << "\" x2=\""
              << num(sx + 15.0) << "\" y2=\"" << num(cy) << "\" stroke=\"" << trajectory.colour
              << "\" stroke-width=\"3\"/>";
        },
        "robot " + trajectory.id + (trajectory.poses.empty() ? " (not recorded)" : ""));
  }
  row(
      [&](double cy) {
        svg << "<circle cx=\"" << num(sx) << "\" cy=\"" << num(cy)
            << "\" r=\"5\" fill=\"white\" stroke=\"#333\" stroke-width=\"2\"/>";
      },
      "start");
  row(
      [&](double cy) {
        svg << "<polygon points=\"" << num(sx + 9.0) << ',' << num(cy) << ' ' << num(sx - 7.0)
            << ',' << num(cy - 6.0) << ' ' << num(sx - 7.0) << ',' << num(cy + 6.0)
            << "\" fill=\"#333\"/>";
      },
      "end, pointing along heading");
  row(
      [&](double cy) {
        svg << "<path d=\"M" << num(sx - 6.0) << ',' << num(cy - 6.0) << " L" << num(sx + 6.0)
            << ',' << num(cy + 6.0) << " M" << num(sx - 6.0) << ',' << num(cy + 6.0) << " L"
            << num(sx + 6.0) << ',' << num(cy - 6.0)
            << "\" stroke=\"black\" stroke-width=\"2.2\"/>";
      },
      "true target");
  row(
      [&](double cy) {
        svg << "<ellipse cx=\"" << num(sx) << "\" cy=\"" << num(cy) << "\" rx=\"15\" ry=\"8\""
            << " fill=\"" << kFinalColour << "\" fill-opacity=\"0.08\" stroke=\"" << kFinalColour
            << "\" stroke-width=\"1.5\"/><circle cx=\"" << num(sx) << "\" cy=\"" << num(cy)
            << "\" r=\"4\" fill=\"" << kFinalColour << "\"/>";
      },
      "final estimate, 95 % ellipse");
  row(
      [&](double cy) {
        svg << "<ellipse cx=\"" << num(sx) << "\" cy=\"" << num(cy) << "\" rx=\"15\" ry=\"8\""
            << " fill=\"none\" stroke=\"" << kPriorColour
            << "\" stroke-width=\"1\" stroke-opacity=\"0.7\"/><circle cx=\"" << num(sx)
            << "\" cy=\"" << num(cy) << "\" r=\"3.5\" fill=\"" << kPriorColour
            << "\" fill-opacity=\"0.7\"/>";
      },
      "prior estimate, 95 % ellipse");
  row(
      [&](double cy) {
        svg << "<circle cx=\"" << num(sx) << "\" cy=\"" << num(cy) << "\" r=\"9\" fill=\""
            << kNoGoColour << "\" fill-opacity=\"0.05\" stroke=\"" << kNoGoColour
            << "\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>";
      },
      data.no_go > 0.0 ? "no-go zone, r = " + short_num(data.no_go) + " m"
                       : "no-go zone (r = 0: none)");
  y += 24.0;
  svg << "<text x=\"" << num(x + 12.0) << "\" y=\"" << num(y + 4.5)
      << "\" font-size=\"11\" fill=\"#555\">ellipses: cov = inv(I), \u03c7\u00b2\u2082(0.95) = "
         "5.991</text>\n";
  y += 20.0;
  svg << "<text x=\"" << num(x + 12.0) << "\" y=\"" << num(y + 4.5)
      << "\" font-size=\"11\" fill=\"#555\">grid step " << short_num(grid_step) << " m</text>\n";
  svg << "</g>\n";
}

}  // namespace

void PlotTrace::add(const RecordLine& line) {
  if (lines_++ == 0) {
    first_k_ = line.k;
    for (const auto& target : line.targets) lambda_.push_back({target.id, {}, {}});
  }
  last_k_ = line.k;
  for (const auto& robot : line.robots) {
    if (!finite(robot.pose.x, robot.pose.y)) continue;
    auto it = std::find_if(trajectories_.begin(), trajectories_.end(),
                           [&](const Trajectory& t) { return t.id == robot.id; });
    if (it == trajectories_.end())
      it = trajectories_.insert(trajectories_.end(), Trajectory{robot.id, {}});
    it->poses.push_back(robot.pose);
  }
  for (std::size_t j = 0; j < lambda_.size() && j < line.targets.size(); ++j) {
    lambda_[j].k.push_back(line.k);
    lambda_[j].lambda_min.push_back(min_eigenvalue(line.targets[j]));
  }
  last_targets_ = line.targets;
}

PlotTrace PlotTrace::of(const std::vector<RecordLine>& record) {
  PlotTrace trace;
  for (const RecordLine& line : record) trace.add(line);
  return trace;
}

std::string render_svg_plot(const Scenario& scenario, const std::vector<RecordLine>& record) {
  return render_trace_svg(scenario, PlotTrace::of(record));
}

std::string render_trace_svg(const Scenario& scenario, const PlotTrace& trace) {
  const PlotData data = gather(scenario, trace);
  const std::vector<std::string> title = title_lines(scenario, trace, data.finals);
  const double title_height = 16.0 + 26.0 + 18.0 * static_cast<double>(title.size() - 1);

  Transform t = world_window(scenario, data);
  t.left = kLeft;
  t.top = title_height + 14.0;
  const double width = kLeft + kPlotSize + kLegendWidth;
  // Below the legend, the magnified final ellipses; below the map, the lambda_min panel.
  const double insets_top = t.top + legend_height(data) + 24.0;
  const double insets_bottom =
      insets_top + detail::uncertainty_insets_height(trace.empty() ? 0 : data.finals.size());
  const double height =
      std::max(t.top + kPlotSize + kBottom + detail::kLambdaPanelHeight, insets_bottom + 20.0);

  std::ostringstream svg;
  write_header(svg, t, width, height, title);
  const double grid_step = write_axes(svg, t);
  write_world(svg, t, scenario, data);
  write_legend(svg, t, data, grid_step);
  if (!trace.empty()) {
    svg << detail::render_uncertainty_insets(trace.last_targets(), t.left + kPlotSize + 20.0,
                                             insets_top, kLegendWidth - 30.0, t.scale());
  }
  svg << detail::render_lambda_panel(
      trace, {0.0, t.top + kPlotSize + kBottom, kLeft + kPlotSize, detail::kLambdaPanelHeight});
  svg << "</svg>";  // no trailing newline: the document ends with </svg>
  return svg.str();
}

void write_svg_plot(const Scenario& scenario, const std::vector<RecordLine>& record,
                    const std::string& path) {
  write_svg_plot(scenario, PlotTrace::of(record), path);
}

void write_svg_plot(const Scenario& scenario, const PlotTrace& trace, const std::string& path) {
  const std::string text = render_trace_svg(scenario, trace);
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw OutputError(path, OutputError::last_system_error("cannot open it"));
  out << text << '\n';
  out.flush();
  if (!out) throw OutputError(path, OutputError::last_system_error("the write failed"));
  out.close();
  if (!out) throw OutputError(path, OutputError::last_system_error("closing it failed"));
}

}  // namespace vantage
