#pragma once
// Small SVG charts written by hand (no plotting library), for the figures of
// `vantage compare` (docs/results.md) and the lambda_min panel of the run plot: a line chart
// (linear or logarithmic y) and a strip chart of per-trial values with their mean and
// confidence interval. Each renders into a rectangle of a larger document as a <g> element,
// so one SVG can hold several panels.

#include <string>
#include <vector>

namespace vantage::svg {

/// Fixed-point text with `decimals` digits, "0" for a non-finite value, never "-0.00".
[[nodiscard]] std::string number(double value, int decimals = 2);

/// A pixel rectangle of the document.
struct Rect {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;
};

/// Tick positions covering [lo, hi] with a "nice" step (1, 2 or 5 times a power of ten),
/// about `count` intervals; lo == hi gives ticks around the value.
[[nodiscard]] std::vector<double> nice_ticks(double lo, double hi, int count);

/// One line of a line chart: points (x[i], y[i]); non-finite points (and, on a log axis,
/// y <= 0) are left out.
struct Series {
  std::string label;   ///< legend text; empty: not in the legend
  std::string colour;  ///< any SVG colour
  std::string dash;    ///< stroke-dasharray ("6 4"); empty: solid
  std::vector<double> x, y;
};

struct LineChart {
  std::string title;
  std::string x_label, y_label;
  bool log_y = false;  ///< logarithmic y axis (decade ticks)
  std::vector<Series> series;
};

/// The chart inside `area`: title above, axes with tick labels, grid, the lines, and the
/// legend right of the plot. A <g class="line-chart"> fragment; each line is a
/// <path class="series" data-label=...> (a series without a point draws nothing).
[[nodiscard]] std::string render_line_chart(const LineChart& chart, const Rect& area);

/// One panel of a strip chart: every value as a dot (deterministic vertical jitter), the
/// quartile box, the mean as a diamond with its interval as whiskers.
struct StripPanel {
  std::string title;  ///< shown above the panel
  std::vector<double> values;
  double mean = 0.0, lo = 0.0, hi = 0.0;  ///< non-finite lo / hi: no whiskers
  std::string colour = "#1f77b4";
};

struct StripChart {
  std::string title;
  std::string x_label;             ///< under every panel
  double reference = 0.0;          ///< a vertical line at this value in every panel (e.g. 0 %)
  std::vector<StripPanel> panels;  ///< stacked top to bottom, each with its own x axis
};

/// The panels stacked inside `area` (a <g class="strip-chart"> fragment).
[[nodiscard]] std::string render_strip_chart(const StripChart& chart, const Rect& area);

/// A standalone SVG document of `width` x `height` px with a white background and `body`.
[[nodiscard]] std::string document(double width, double height, const std::string& title,
                                   const std::string& body);

/// A whole SVG document placed inside another at (x, y), drawn `scale` times its size:
/// several complete plots side by side in one figure. The XML declaration is dropped and
/// `id_suffix` is appended to every id (and url(#id) reference) so that the ids of the
/// nested documents stay unique. Returns "" when `document_text` has no <svg> root.
[[nodiscard]] std::string nest(const std::string& document_text, double x, double y, double scale,
                               const std::string& id_suffix);

}  // namespace vantage::svg
