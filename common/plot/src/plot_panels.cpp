#include "plot_panels.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "vantage/estimation/ellipse.hpp"
#include "vantage/model/sym2.hpp"
#include "vantage/model/xml_text.hpp"

namespace vantage::detail {

namespace {

constexpr double kInsetHeight = 170.0;  // px, drawing area of one inset
constexpr double kInsetGap = 72.0;      // px, title above and two notes below each inset

const char* target_colour(std::size_t j) {
  static const char* const palette[] = {"#d62728", "#1f77b4", "#2ca02c",
                                        "#9467bd", "#ff7f0e", "#17becf"};
  return palette[j % 6];
}

std::string significant(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

/// A round length (1, 2 or 5 times a power of ten) of about `about` metres.
double round_length(double about) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(about)));
  const double f = about / magnitude;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * magnitude;
}

}  // namespace

double uncertainty_insets_height(std::size_t targets) {
  return static_cast<double>(targets) * (kInsetHeight + kInsetGap);
}

std::string render_uncertainty_insets(const std::vector<RecordTarget>& targets, double x, double y,
                                      double width, double map_px_per_m) {
  using svg::number;
  std::ostringstream g;
  g << "<g class=\"uncertainty-insets\" font-size=\"11\">\n";
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const RecordTarget& t = targets[j];
    const double top = y + static_cast<double>(j) * (kInsetHeight + kInsetGap) + 18.0;
    const ConfidenceEllipse e =
        confidence_ellipse_95(t.information[0], t.information[1], t.information[2]);
    if (!t.estimate.allFinite() || !e.ok) {
      g << "<text x=\"" << number(x) << "\" y=\"" << number(top - 4.0) << "\" font-weight=\"bold\">"
        << xml_escape(t.id) << ": no finite 95 % ellipse</text>\n";
      continue;
    }
    const double major = e.major, minor = e.minor, angle = e.angle;
    // The window: centred on the estimate, holding the ellipse and the true target.
    const Eigen::Vector2d error = t.truth - t.estimate;
    const double half_w = std::max({major, std::fabs(error.x()), 1e-9}) * 1.3;
    const double half_h = std::max({major, std::fabs(error.y()), 1e-9}) * 1.3;
    const double scale = std::min(0.5 * width / half_w, 0.5 * kInsetHeight / half_h);  // px per m
    const double cx = x + 0.5 * width, cy = top + 0.5 * kInsetHeight;
    const double magnification = map_px_per_m > 0.0 ? scale / map_px_per_m : 0.0;
    g << "<text x=\"" << number(x) << "\" y=\"" << number(top - 5.0)
      << "\" font-weight=\"bold\" fill=\"" << target_colour(j) << "\">" << xml_escape(t.id)
      << ": final 95 % ellipse, magnified ×" << significant(magnification) << "</text>\n";
    g << "<rect x=\"" << number(x) << "\" y=\"" << number(top) << "\" width=\"" << number(width)
      << "\" height=\"" << number(kInsetHeight) << "\" fill=\"white\" stroke=\"#999\" rx=\"3\"/>\n";
    g << "<ellipse class=\"inset-ellipse\" data-target=\"" << xml_escape(t.id)
      << "\" data-px-per-m=\"" << significant(scale) << "\" cx=\"" << number(cx, 3) << "\" cy=\""
      << number(cy, 3) << "\" rx=\"" << number(major * scale, 3) << "\" ry=\""
      << number(minor * scale, 3) << "\" transform=\"rotate("
      << number(-angle * 180.0 / 3.141592653589793, 3) << ' ' << number(cx, 3) << ' '
      << number(cy, 3)
      << ")\" fill=\"#d62728\" fill-opacity=\"0.1\" stroke=\"#d62728\" stroke-width=\"1.5\"/>\n";
    g << "<circle class=\"inset-estimate\" cx=\"" << number(cx, 3) << "\" cy=\"" << number(cy, 3)
      << "\" r=\"3\" fill=\"#d62728\"/>\n";
    const double tx = cx + error.x() * scale, ty = cy - error.y() * scale;
    g << "<path class=\"inset-truth\" d=\"M" << number(tx - 5) << ',' << number(ty - 5) << " L"
      << number(tx + 5) << ',' << number(ty + 5) << " M" << number(tx - 5) << ',' << number(ty + 5)
      << " L" << number(tx + 5) << ',' << number(ty - 5)
      << "\" stroke=\"black\" stroke-width=\"1.8\"/>\n";
    // Scale bar, bottom left.
    const double bar = round_length(0.3 * width / scale);
    const double bx = x + 10.0, by = top + kInsetHeight - 10.0;
    g << "<path class=\"inset-scale\" d=\"M" << number(bx) << ',' << number(by - 4) << " L"
      << number(bx) << ',' << number(by) << " L" << number(bx + bar * scale) << ',' << number(by)
      << " L" << number(bx + bar * scale) << ',' << number(by - 4)
      << "\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.5\"/>"
      << "<text x=\"" << number(bx + 0.5 * bar * scale) << "\" y=\"" << number(by - 6)
      << "\" text-anchor=\"middle\">" << significant(bar) << " m</text>\n";
    g << "<text x=\"" << number(x) << "\" y=\"" << number(top + kInsetHeight + 14.0)
      << "\" fill=\"#444\">semi-axes " << significant(major) << " × " << significant(minor)
      << " m</text>\n"
      << "<text x=\"" << number(x) << "\" y=\"" << number(top + kInsetHeight + 28.0)
      << "\" fill=\"#444\">error " << significant(error.norm()) << " m, λ_min(I) "
      << significant(lambda_min(Sym2{t.information[0], t.information[1], t.information[2]}))
      << "</text>\n";
  }
  g << "</g>\n";
  return g.str();
}

std::string render_lambda_panel(const PlotTrace& trace, const svg::Rect& area) {
  svg::LineChart chart;
  chart.title = "λ_min(I_j(k)) of each target against the step";
  chart.x_label = "step k";
  chart.y_label = "λ_min [1/m²]";
  chart.log_y = true;
  for (std::size_t j = 0; j < trace.lambda_series().size(); ++j) {
    const PlotTrace::LambdaSeries& series = trace.lambda_series()[j];
    svg::Series s;
    s.label = series.id;
    s.colour = target_colour(j);
    s.x = series.k;
    s.y = series.lambda_min;
    chart.series.push_back(s);
  }
  return svg::render_line_chart(chart, area);
}

}  // namespace vantage::detail
