// The run plot's readable uncertainty (docs/results.md, "Plots"): a magnified inset of every
// target's final 95 % ellipse and a panel of lambda_min against the step, read back from
// the emitted SVG.

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "plot_panels.hpp"
#include "vantage/analysis/trials.hpp"
#include "vantage/plot/plot.hpp"

namespace {

using namespace vantage;

/// The attributes of every `<tag ... class="cls" ...>`.
std::vector<std::string> tags(const std::string& svg, const std::string& tag,
                              const std::string& cls) {
  std::vector<std::string> out;
  const std::regex element("<" + tag + R"(\s[^>]*class=")" + cls + R"("[^>]*>)");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element);
       it != std::sregex_iterator(); ++it)
    out.push_back(it->str());
  return out;
}

double attribute(const std::string& element, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(element, m, std::regex("\\s" + name + "=\"([^\"]*)\"")))
    throw std::runtime_error(name);
  return std::stod(m[1]);
}

/// A mission of `steps` lines whose information grows by `gain` per step and target.
std::vector<RecordLine> growing_record(const Scenario& s, int steps, double gain) {
  std::vector<RecordLine> record;
  for (int k = 0; k <= steps; ++k) {
    RecordLine line;
    line.k = k;
    for (const auto& r : s.robots) line.robots.push_back(RecordRobot{r.id, r.pose, 0.0});
    for (const auto& t : s.targets) {
      RecordTarget rt;
      rt.id = t.id;
      rt.estimate = t.position + Eigen::Vector2d(0.01, -0.02);
      rt.truth = t.position;
      rt.information[0] = t.information(0, 0) + gain * k;
      rt.information[1] = t.information(0, 1);
      rt.information[2] = t.information(1, 1) + 2.0 * gain * k;
      line.targets.push_back(rt);
    }
    record.push_back(line);
  }
  return record;
}

TEST(PlotPanels, EveryTargetHasAMagnifiedEllipseOfThe95PercentSize) {
  const Scenario s = paper_default_scenario(20);
  const auto record = growing_record(s, 20, 500.0);
  const std::string svg = render_svg_plot(s, record);
  const auto insets = tags(svg, "ellipse", "inset-ellipse");
  ASSERT_EQ(insets.size(), s.targets.size());
  for (std::size_t j = 0; j < insets.size(); ++j) {
    const RecordTarget& t = record.back().targets[j];
    // Covariance eigenvalues of I = [[a, b], [b, c]]: 1 / eig(I).
    const double a = t.information[0], b = t.information[1], c = t.information[2];
    const double root = std::hypot(0.5 * (a - c), b);
    const double small = 0.5 * (a + c) - root, large = 0.5 * (a + c) + root;
    const double px_per_m = attribute(insets[j], "data-px-per-m");
    EXPECT_NEAR(attribute(insets[j], "rx") / px_per_m, std::sqrt(5.991464547107979 / small),
                2e-3 * std::sqrt(1 / small));
    EXPECT_NEAR(attribute(insets[j], "ry") / px_per_m, std::sqrt(5.991464547107979 / large),
                2e-3 * std::sqrt(1 / small));
    // Magnified enough to read: the ellipse spans tens of pixels, not the map's 1-2.
    EXPECT_GT(attribute(insets[j], "rx"), 30.0);
    EXPECT_NE(svg.find(t.id + ": final 95 % ellipse, magnified ×"), std::string::npos);
  }
  EXPECT_NE(svg.find(" m</text>"), std::string::npos) << "no scale bar label in metres";
}

TEST(PlotPanels, LambdaPanelHasOneRisingLinePerTarget) {
  const Scenario s = paper_default_scenario(20);
  const auto record = growing_record(s, 20, 5.0);
  const std::string svg = render_svg_plot(s, record);
  const auto lines = tags(svg, "path", "series");
  ASSERT_EQ(lines.size(), s.targets.size());
  for (const auto& line : lines) {
    std::smatch d;
    ASSERT_TRUE(std::regex_search(line, d, std::regex(R"re(\sd="([^"]*)")re")));
    const std::string path = d[1];
    std::vector<double> ys;
    const std::regex point(R"([ML]([-0-9.]+),([-0-9.]+))");
    for (auto it = std::sregex_iterator(path.begin(), path.end(), point);
         it != std::sregex_iterator(); ++it)
      ys.push_back(std::stod((*it)[2]));
    ASSERT_EQ(ys.size(), record.size());
    for (std::size_t k = 1; k < ys.size(); ++k)
      EXPECT_LT(ys[k], ys[k - 1]) << "lambda_min grows, so the line rises";
  }
}

TEST(PlotPanels, NothingToDrawWithoutARecord) {
  const Scenario s = paper_default_scenario(20);
  const std::string svg = render_svg_plot(s, {});
  EXPECT_TRUE(tags(svg, "ellipse", "inset-ellipse").empty());
  EXPECT_TRUE(tags(svg, "path", "series").empty());
  // A target whose information is singular gets a note, not an ellipse.
  auto record = growing_record(s, 2, 1.0);
  record.back().targets[0].information[0] = 0.0;
  record.back().targets[0].information[1] = 0.0;
  const std::string text = detail::render_uncertainty_insets(record.back().targets, 0, 0, 200, 30);
  EXPECT_EQ(tags(text, "ellipse", "inset-ellipse").size(), 1U);
  EXPECT_NE(text.find("t1: no finite 95 % ellipse"), std::string::npos);
}

}  // namespace
