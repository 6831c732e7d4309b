#include "vantage/plot/svg_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <regex>
#include <sstream>

#include "vantage/model/xml_text.hpp"

namespace vantage::svg {

std::string number(double value, int decimals) {
  if (!std::isfinite(value)) return "0";
  if (std::fabs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kFont = "DejaVu Sans, Helvetica, Arial, sans-serif";

double tick_step(double span, int count) {
  const double raw = span / std::max(count, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  return (fraction < 1.5 ? 1.0 : fraction < 3.5 ? 2.0 : fraction < 7.5 ? 5.0 : 10.0) * magnitude;
}

/// Enough decimals to tell the ticks apart.
int tick_decimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 2;
  const double step = std::fabs(ticks[1] - ticks[0]);
  return std::clamp(-static_cast<int>(std::floor(std::log10(step) + 1e-9)), 0, 6);
}

/// A tick label of a logarithmic axis: 0.01, 0.1, 1, 10, 100, 1000, 1e+04 ...
std::string decade_label(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

/// A value axis mapped onto a pixel interval.
struct Axis {
  double lo = 0.0, hi = 1.0;  ///< data range
  double p0 = 0.0, p1 = 1.0;  ///< pixels of lo and hi
  bool log = false;
  std::vector<double> ticks;
  [[nodiscard]] double at(double v) const {
    const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
    const double u = ((log ? std::log10(v) : v) - a) / (b - a);
    return p0 + u * (p1 - p0);
  }
};

Axis linear_axis(double lo, double hi, int count) {
  if (!(lo <= hi)) lo = hi = 0.0;
  Axis axis;
  axis.ticks = nice_ticks(lo, hi, count);
  axis.lo = std::min(lo, axis.ticks.front());
  axis.hi = std::max(hi, axis.ticks.back());
  return axis;
}

Axis log_axis(double lo, double hi) {
  Axis axis;
  axis.log = true;
  axis.lo = std::pow(10.0, std::floor(std::log10(lo)));
  axis.hi = std::pow(10.0, std::ceil(std::log10(hi)));
  if (axis.hi <= axis.lo) axis.hi = axis.lo * 10.0;
  for (double v = axis.lo; v <= axis.hi * 1.000001; v *= 10.0) axis.ticks.push_back(v);
  return axis;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (hi - lo < 1e-12 * std::max(1.0, std::fabs(lo))) {
    const double pad = std::max(1.0, std::fabs(lo)) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double step = tick_step(hi - lo, count);
  std::vector<double> ticks;
  for (double v = std::floor(lo / step) * step; v <= hi + 0.5 * step; v += step) {
    ticks.push_back(std::fabs(v) < 1e-9 * step ? 0.0 : v);
    if (v >= hi - 1e-9 * step) break;
  }
  if (ticks.size() < 2) ticks.push_back(ticks.back() + step);
  return ticks;
}

std::string render_line_chart(const LineChart& chart, const Rect& area) {
  bool any_label = false;
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  for (const auto& s : chart.series) {
    any_label = any_label || !s.label.empty();
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (chart.log_y && !(s.y[i] > 0.0)))
        continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
    }
  }
  if (!(x_lo <= x_hi)) {  // nothing to draw: a unit window
    x_lo = 0.0;
    x_hi = 1.0;
  }
  if (!(y_lo <= y_hi)) {
    y_lo = 1.0;
    y_hi = 10.0;
  }
  const double legend_width = any_label ? 190.0 : 0.0;
  const Rect plot{area.x + 70.0, area.y + 34.0,
                  std::max(area.width - 70.0 - 16.0 - legend_width, 10.0),
                  std::max(area.height - 34.0 - 48.0, 10.0)};
  Axis xa = linear_axis(x_lo, x_hi, 8);
  xa.p0 = plot.x;
  xa.p1 = plot.x + plot.width;
  Axis ya = chart.log_y ? log_axis(y_lo, y_hi) : linear_axis(y_lo, y_hi, 6);
  ya.p0 = plot.y + plot.height;
  ya.p1 = plot.y;

  std::ostringstream g;
  g << "<g class=\"line-chart\" font-family=\"" << kFont << "\">\n";
  g << "<text class=\"chart-title\" x=\"" << number(plot.x) << "\" y=\"" << number(area.y + 20.0)
    << "\" font-size=\"15\" font-weight=\"bold\">" << xml_escape(chart.title) << "</text>\n";
  g << "<g class=\"grid\" stroke=\"#e3e3e3\" stroke-width=\"1\">\n";
  std::ostringstream labels;
  const int xd = tick_decimals(xa.ticks), yd = tick_decimals(ya.ticks);
  for (const double v : xa.ticks) {
    const double p = xa.at(v);
    g << "<line x1=\"" << number(p) << "\" y1=\"" << number(plot.y) << "\" x2=\"" << number(p)
      << "\" y2=\"" << number(plot.y + plot.height) << "\"/>\n";
    labels << "<text x=\"" << number(p) << "\" y=\"" << number(plot.y + plot.height + 17.0)
           << "\" text-anchor=\"middle\">" << number(v, xd) << "</text>\n";
  }
  for (const double v : ya.ticks) {
    const double p = ya.at(v);
    g << "<line x1=\"" << number(plot.x) << "\" y1=\"" << number(p) << "\" x2=\""
      << number(plot.x + plot.width) << "\" y2=\"" << number(p) << "\"/>\n";
    labels << "<text x=\"" << number(plot.x - 7.0) << "\" y=\"" << number(p + 4.0)
           << "\" text-anchor=\"end\">" << (chart.log_y ? decade_label(v) : number(v, yd))
           << "</text>\n";
  }
  g << "</g>\n<g class=\"ticks\" font-size=\"11\" fill=\"#333\">\n" << labels.str() << "</g>\n";
  g << "<rect x=\"" << number(plot.x) << "\" y=\"" << number(plot.y) << "\" width=\""
    << number(plot.width) << "\" height=\"" << number(plot.height)
    << "\" fill=\"none\" stroke=\"#444\"/>\n";
  g << "<text x=\"" << number(plot.x + 0.5 * plot.width) << "\" y=\""
    << number(plot.y + plot.height + 38.0) << "\" text-anchor=\"middle\" font-size=\"13\">"
    << xml_escape(chart.x_label) << "</text>\n";
  const double ylx = area.x + 16.0, yly = plot.y + 0.5 * plot.height;
  g << "<text x=\"" << number(ylx) << "\" y=\"" << number(yly)
    << "\" text-anchor=\"middle\" font-size=\"13\""
    << " transform=\"rotate(-90 " << number(ylx) << ' ' << number(yly) << ")\">"
    << xml_escape(chart.y_label) << (chart.log_y ? " (log scale)" : "") << "</text>\n";

  for (const auto& s : chart.series) {
    std::string d;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (chart.log_y && !(s.y[i] > 0.0)))
        continue;
      d += (d.empty() ? "M" : " L") + number(xa.at(s.x[i])) + ',' + number(ya.at(s.y[i]));
    }
    if (d.empty()) continue;
    g << "<path class=\"series\" data-label=\"" << xml_escape(s.label)
      << "\" fill=\"none\" stroke=\"" << s.colour
      << "\" stroke-width=\"2\" stroke-linejoin=\"round\""
      << (s.dash.empty() ? "" : " stroke-dasharray=\"" + s.dash + "\"") << " d=\"" << d << "\"/>\n";
  }
  if (any_label) {
    double y = plot.y + 8.0;
    const double x = plot.x + plot.width + 14.0;
    g << "<g class=\"legend\" font-size=\"12\">\n";
    for (const auto& s : chart.series) {
      if (s.label.empty()) continue;
      g << "<line x1=\"" << number(x) << "\" y1=\"" << number(y) << "\" x2=\"" << number(x + 26.0)
        << "\" y2=\"" << number(y) << "\" stroke=\"" << s.colour << "\" stroke-width=\"2.5\""
        << (s.dash.empty() ? "" : " stroke-dasharray=\"" + s.dash + "\"") << "/>"
        << "<text x=\"" << number(x + 32.0) << "\" y=\"" << number(y + 4.0) << "\">"
        << xml_escape(s.label) << "</text>\n";
      y += 20.0;
    }
    g << "</g>\n";
  }
  g << "</g>\n";
  return g.str();
}

std::string render_strip_chart(const StripChart& chart, const Rect& area) {
  std::ostringstream g;
  g << "<g class=\"strip-chart\" font-family=\"" << kFont << "\">\n";
  g << "<text class=\"chart-title\" x=\"" << number(area.x + 10.0) << "\" y=\""
    << number(area.y + 22.0) << "\" font-size=\"16\" font-weight=\"bold\">"
    << xml_escape(chart.title) << "</text>\n";
  if (chart.panels.empty()) return g.str() + "</g>\n";
  const double top = area.y + 36.0;
  const double panel_height = (area.height - 36.0) / static_cast<double>(chart.panels.size());
  for (std::size_t k = 0; k < chart.panels.size(); ++k) {
    const StripPanel& panel = chart.panels[k];
    const Rect plot{area.x + 24.0, top + k * panel_height + 24.0, area.width - 48.0,
                    std::max(panel_height - 24.0 - 40.0, 12.0)};
    double lo = chart.reference, hi = chart.reference;
    auto widen = [&](double v) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    };
    for (const double v : panel.values) widen(v);
    widen(panel.lo);
    widen(panel.hi);
    Axis xa = linear_axis(lo, hi, 8);
    xa.p0 = plot.x;
    xa.p1 = plot.x + plot.width;
    const double cy = plot.y + 0.5 * plot.height;
    g << "<g class=\"strip-panel\" data-title=\"" << xml_escape(panel.title) << "\">\n";
    g << "<text x=\"" << number(plot.x) << "\" y=\"" << number(plot.y - 7.0)
      << "\" font-size=\"13\">" << xml_escape(panel.title) << "</text>\n";
    g << "<rect x=\"" << number(plot.x) << "\" y=\"" << number(plot.y) << "\" width=\""
      << number(plot.width) << "\" height=\"" << number(plot.height)
      << "\" fill=\"#fafafa\" stroke=\"#444\"/>\n";
    const int decimals = tick_decimals(xa.ticks);
    for (const double v : xa.ticks) {
      const double p = xa.at(v);
      g << "<line x1=\"" << number(p) << "\" y1=\"" << number(plot.y + plot.height) << "\" x2=\""
        << number(p) << "\" y2=\"" << number(plot.y + plot.height + 4.0) << "\" stroke=\"#444\"/>"
        << "<text x=\"" << number(p) << "\" y=\"" << number(plot.y + plot.height + 16.0)
        << "\" text-anchor=\"middle\" font-size=\"11\" fill=\"#333\">" << number(v, decimals)
        << "</text>\n";
    }
    g << "<text x=\"" << number(plot.x + plot.width) << "\" y=\""
      << number(plot.y + plot.height + 32.0)
      << "\" text-anchor=\"end\" font-size=\"11\" fill=\"#555\">" << xml_escape(chart.x_label)
      << "</text>\n";
    const double rx = xa.at(chart.reference);
    g << "<line class=\"reference\" x1=\"" << number(rx) << "\" y1=\"" << number(plot.y)
      << "\" x2=\"" << number(rx) << "\" y2=\"" << number(plot.y + plot.height)
      << "\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>\n";
    // Quartile box.
    std::vector<double> finite_values;
    for (const double v : panel.values)
      if (std::isfinite(v)) finite_values.push_back(v);
    std::sort(finite_values.begin(), finite_values.end());
    if (!finite_values.empty()) {
      const auto quantile = [&](double q) {
        const double pos = q * static_cast<double>(finite_values.size() - 1);
        const std::size_t i = static_cast<std::size_t>(std::floor(pos));
        const std::size_t j = std::min(i + 1, finite_values.size() - 1);
        return finite_values[i] +
               (pos - static_cast<double>(i)) * (finite_values[j] - finite_values[i]);
      };
      const double q1 = xa.at(quantile(0.25)), q2 = xa.at(quantile(0.5)),
                   q3 = xa.at(quantile(0.75));
      g << "<rect class=\"quartiles\" x=\"" << number(q1) << "\" y=\""
        << number(plot.y + 0.15 * plot.height) << "\" width=\"" << number(std::max(q3 - q1, 0.5))
        << "\" height=\"" << number(0.7 * plot.height) << "\" fill=\"none\" stroke=\""
        << panel.colour << "\" stroke-opacity=\"0.6\"/>"
        << "<line x1=\"" << number(q2) << "\" y1=\"" << number(plot.y + 0.15 * plot.height)
        << "\" x2=\"" << number(q2) << "\" y2=\"" << number(plot.y + 0.85 * plot.height)
        << "\" stroke=\"" << panel.colour << "\" stroke-opacity=\"0.6\"/>\n";
    }
    // Dots, with a low-discrepancy jitter so that equal values stay visible as a column.
    for (std::size_t i = 0; i < panel.values.size(); ++i) {
      if (!std::isfinite(panel.values[i])) continue;
      const double jitter = std::fmod(0.6180339887498949 * static_cast<double>(i + 1), 1.0) - 0.5;
      g << "<circle class=\"value\" cx=\"" << number(xa.at(panel.values[i])) << "\" cy=\""
        << number(cy + 0.6 * plot.height * jitter) << "\" r=\"2.6\" fill=\"" << panel.colour
        << "\" fill-opacity=\"0.45\"/>\n";
    }
    if (std::isfinite(panel.lo) && std::isfinite(panel.hi)) {
      g << "<line class=\"interval\" x1=\"" << number(xa.at(panel.lo)) << "\" y1=\"" << number(cy)
        << "\" x2=\"" << number(xa.at(panel.hi)) << "\" y2=\"" << number(cy)
        << "\" stroke=\"black\" stroke-width=\"2\"/>\n";
      for (const double v : {panel.lo, panel.hi})
        g << "<line x1=\"" << number(xa.at(v)) << "\" y1=\"" << number(cy - 7.0) << "\" x2=\""
          << number(xa.at(v)) << "\" y2=\"" << number(cy + 7.0)
          << "\" stroke=\"black\" stroke-width=\"2\"/>\n";
    }
    if (std::isfinite(panel.mean)) {
      const double mx = xa.at(panel.mean);
      g << "<polygon class=\"mean\" points=\"" << number(mx) << ',' << number(cy - 6.0) << ' '
        << number(mx + 6.0) << ',' << number(cy) << ' ' << number(mx) << ',' << number(cy + 6.0)
        << ' ' << number(mx - 6.0) << ',' << number(cy) << "\" fill=\"black\"/>\n";
    }
    g << "</g>\n";
  }
  g << "</g>\n";
  return g.str();
}

std::string document(double width, double height, const std::string& title,
                     const std::string& body) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << number(width, 0)
      << "\" height=\"" << number(height, 0) << "\" viewBox=\"0 0 " << number(width, 0) << ' '
      << number(height, 0) << "\" font-family=\"" << kFont << "\">\n"
      << "<title>" << xml_escape(title) << "</title>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << body << "</svg>";
  return out.str();
}

std::string nest(const std::string& document_text, double x, double y, double scale,
                 const std::string& id_suffix) {
  std::string text = document_text;
  if (text.rfind("<?xml", 0) == 0) text.erase(0, text.find("?>") + 2);
  const std::size_t root = text.find("<svg ");
  if (root == std::string::npos) return {};
  const std::size_t root_end = text.find('>', root);
  std::string tag = text.substr(root, root_end - root);
  // The root keeps its viewBox, so a smaller width and height scale everything inside.
  for (const char* attribute : {"width", "height"}) {
    const std::regex size(std::string("\\s") + attribute + R"re(="([0-9.]+)")re");
    std::smatch match;
    if (std::regex_search(tag, match, size))
      tag.replace(
          static_cast<std::size_t>(match.position(0)), static_cast<std::size_t>(match.length(0)),
          std::string(" ") + attribute + "=\"" + number(std::stod(match[1]) * scale) + "\"");
  }
  tag.insert(5, "x=\"" + number(x) + "\" y=\"" + number(y) + "\" ");
  text.replace(root, root_end - root, tag);
  text =
      std::regex_replace(text, std::regex(R"re(\bid="([^"]*)")re"), "id=\"$1" + id_suffix + "\"");
  text =
      std::regex_replace(text, std::regex(R"re(url\(#([^)]*)\))re"), "url(#$1" + id_suffix + ")");
  return text + "\n";
}

}  // namespace vantage::svg
