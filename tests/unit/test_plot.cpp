// The SVG run plot: structure, and the geometry of what it draws, read back from the
// emitted attributes through the world-to-pixel transform the plot area advertises.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/plot/plot.hpp"

namespace {

using vantage::RecordLine;
using vantage::RecordRobot;
using vantage::RecordTarget;
using vantage::Scenario;

const double kChi2 = 5.991464547107979;

using Attributes = std::map<std::string, std::string>;

/// Every element `<tag ...>` whose class attribute is `cls` (or any class when empty).
std::vector<Attributes> elements(const std::string& svg, const std::string& tag,
                                 const std::string& cls = "") {
  std::vector<Attributes> out;
  const std::regex element("<" + tag + R"(\s([^>]*?)/?>)");
  const std::regex attribute(R"(([\w:-]+)="([^"]*)\")");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element);
       it != std::sregex_iterator(); ++it) {
    Attributes attributes;
    const std::string body = (*it)[1];
    for (auto a = std::sregex_iterator(body.begin(), body.end(), attribute);
         a != std::sregex_iterator(); ++a) {
      attributes[(*a)[1]] = (*a)[2];
    }
    if (cls.empty() || attributes["class"] == cls) out.push_back(attributes);
  }
  return out;
}

double number(const Attributes& attributes, const std::string& key) {
  const auto it = attributes.find(key);
  if (it == attributes.end()) throw std::runtime_error("no attribute " + key);
  return std::stod(it->second);
}

/// The pixel <-> world mapping advertised by the plot area.
struct Transform {
  double x0, y1, left, top, scale;
  explicit Transform(const std::string& svg) {
    const auto area = elements(svg, "g");
    for (const auto& g : area) {
      if (g.count("id") != 0 && g.at("id") == "plot-area") {
        x0 = number(g, "data-world-x0");
        y1 = number(g, "data-world-y1");
        left = number(g, "data-px-left");
        top = number(g, "data-px-top");
        scale = number(g, "data-px-per-m");
        const double x1 = number(g, "data-world-x1");
        const double y0 = number(g, "data-world-y0");
        // Equal axis scaling: the window is square.
        EXPECT_NEAR(x1 - x0, y1 - y0, 1e-9 * (x1 - x0));
        return;
      }
    }
    throw std::runtime_error("no plot-area group");
  }
  [[nodiscard]] double world_x(double px) const { return x0 + (px - left) / scale; }
  [[nodiscard]] double world_y(double py) const { return y1 - (py - top) / scale; }
  [[nodiscard]] bool inside(double px, double py) const {
    return px >= left - 1e-6 && px <= left + 800.0 + 1e-6 && py >= top - 1e-6 &&
           py <= top + 800.0 + 1e-6;
  }
};

/// Rotation angle [deg] of an element's transform="rotate(a cx cy)".
double rotation(const Attributes& attributes) {
  const std::regex rotate(R"(rotate\(([-0-9.eE+]+))");
  std::smatch match;
  const std::string text = attributes.at("transform");
  if (!std::regex_search(text, match, rotate)) throw std::runtime_error("no rotate()");
  return std::stod(match[1]);
}

/// a == b modulo 180 degrees (an ellipse is symmetric under a half turn).
void expect_angle_mod_180(double a, double b) {
  double d = std::fmod(a - b, 180.0);
  if (d < 0.0) d += 180.0;
  EXPECT_TRUE(d < 1e-3 || d > 180.0 - 1e-3) << a << " vs " << b;
}

/// A NaN or an infinity printed into an attribute or a text node.
bool has_non_finite(const std::string& svg) {
  static const std::regex bad(R"([">\s,(-](nan|inf)\b)", std::regex::icase);
  return std::regex_search(svg, bad);
}

Scenario small_scenario() {
  Scenario scenario;
  scenario.name = "two robots & <two> targets";
  scenario.steps = 4;
  scenario.no_go_radius = 1.5;
  vantage::RobotSpec r1;
  r1.id = "r1";
  r1.pose = {0.0, 0.0, 0.0};
  vantage::RobotSpec r2;
  r2.id = "r2";
  r2.pose = {10.0, 0.0, std::numbers::pi / 2.0};
  scenario.robots = {r1, r2};
  vantage::TargetSpec t1;
  t1.id = "t1";
  t1.position = Eigen::Vector2d(5.0, 8.0);
  t1.estimate = Eigen::Vector2d(4.0, 7.0);
  t1.information = Eigen::Matrix2d::Identity() * 0.25;
  vantage::TargetSpec t2;
  t2.id = "t2";
  t2.position = Eigen::Vector2d(-3.0, 6.0);
  t2.estimate = Eigen::Vector2d(-2.0, 5.0);
  t2.information = Eigen::Matrix2d::Identity() * 0.25;
  scenario.targets = {t1, t2};
  return scenario;
}

/// Information R diag(4, 1) R^T with R a rotation by `theta`.
std::array<double, 3> rotated_information(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  // R diag(a, b) R^T = [[a c^2 + b s^2, (a - b) c s], [(a - b) c s, a s^2 + b c^2]]
  return {4.0 * c * c + s * s, 3.0 * c * s, 4.0 * s * s + c * c};
}

std::vector<RecordLine> small_record(const Scenario& scenario) {
  std::vector<RecordLine> record;
  for (int k = 0; k <= scenario.steps; ++k) {
    RecordLine line;
    line.k = k;
    const double s = static_cast<double>(k);
    line.robots.push_back(RecordRobot{"r1", {s, 0.5 * s, 0.3}, 0.1});
    line.robots.push_back(RecordRobot{"r2", {10.0 - 0.2 * s, s, 1.7}, -0.1});
    if (k == scenario.steps) {
      for (auto& robot : line.robots) robot.omega.reset();
    }
    RecordTarget t1;
    t1.id = "t1";
    t1.estimate = Eigen::Vector2d(5.1, 7.9);
    t1.information[0] = 4.0;  // covariance diag(0.25, 1)
    t1.information[1] = 0.0;
    t1.information[2] = 1.0;
    t1.truth = scenario.targets[0].position;
    RecordTarget t2;
    t2.id = "t2";
    t2.estimate = Eigen::Vector2d(-2.9, 6.2);
    const auto info = rotated_information(std::numbers::pi / 6.0);
    for (int i = 0; i < 3; ++i) t2.information[i] = info[static_cast<std::size_t>(i)];
    t2.truth = scenario.targets[1].position;
    line.targets = {t1, t2};
    record.push_back(line);
  }
  return record;
}

}  // namespace

TEST(Plot, IsAWellFormedLookingSvgDocument) {
  const Scenario scenario = small_scenario();
  const std::string svg = vantage::render_svg_plot(scenario, small_record(scenario));
  EXPECT_TRUE(svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0);
  ASSERT_GE(svg.size(), 6U);
  EXPECT_EQ(svg.substr(svg.size() - 6), "</svg>");
  EXPECT_EQ(elements(svg, "svg").size(), 1U);
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  // The name is escaped, never raw markup.
  EXPECT_NE(svg.find("two robots &amp; &lt;two&gt; targets"), std::string::npos);
  EXPECT_EQ(svg.find("<two>"), std::string::npos);
  EXPECT_FALSE(has_non_finite(svg));
  // Balanced groups.
  std::size_t open = 0, close = 0;
  for (std::size_t at = svg.find("<g"); at != std::string::npos; at = svg.find("<g", at + 1)) {
    if (svg[at + 2] == ' ' || svg[at + 2] == '>') ++open;
  }
  for (std::size_t at = svg.find("</g>"); at != std::string::npos; at = svg.find("</g>", at + 1)) {
    ++close;
  }
  EXPECT_EQ(open, close);
  // Title with the steps and the final min eigenvalue of each target (t1: min(4, 1) = 1).
  EXPECT_NE(svg.find("T = 4 steps"), std::string::npos);
  EXPECT_NE(svg.find("t1 = 1,"), std::string::npos);
}

TEST(Plot, OnePolylinePerRobotWithMarkersInsideThePlot) {
  const Scenario scenario = small_scenario();
  const auto record = small_record(scenario);
  const std::string svg = vantage::render_svg_plot(scenario, record);
  const Transform t(svg);
  const auto lines = elements(svg, "polyline");
  ASSERT_EQ(lines.size(), 2U);
  std::set<std::string> colours;
  for (std::size_t r = 0; r < lines.size(); ++r) {
    EXPECT_EQ(lines[r].at("data-robot"), scenario.robots[r].id);
    colours.insert(lines[r].at("stroke"));
    std::istringstream points(lines[r].at("points"));
    std::string point;
    std::size_t count = 0;
    while (points >> point) {
      const auto comma = point.find(',');
      const double px = std::stod(point.substr(0, comma));
      const double py = std::stod(point.substr(comma + 1));
      EXPECT_TRUE(t.inside(px, py)) << point;
      // Maps back to the recorded pose (y up).
      EXPECT_NEAR(t.world_x(px), record[count].robots[r].pose.x, 0.01 / t.scale + 1e-9);
      EXPECT_NEAR(t.world_y(py), record[count].robots[r].pose.y, 0.01 / t.scale + 1e-9);
      ++count;
    }
    EXPECT_EQ(count, record.size());
  }
  EXPECT_EQ(colours.size(), 2U);  // one distinct colour per robot
  EXPECT_EQ(elements(svg, "circle", "start").size(), 2U);
  const auto ends = elements(svg, "polygon", "end");
  ASSERT_EQ(ends.size(), 2U);
  // r1 ends at (4, 2) heading 0.3 rad: the first polygon point is the tip, ahead of the end.
  {
    std::istringstream points(ends[0].at("points"));
    std::string tip;
    points >> tip;
    const double px = std::stod(tip.substr(0, tip.find(',')));
    const double py = std::stod(tip.substr(tip.find(',') + 1));
    const double dx = t.world_x(px) - 4.0, dy = t.world_y(py) - 2.0;
    EXPECT_NEAR(std::atan2(dy, dx), 0.3, 1e-2);
  }
  // True targets: black crosses inside the plot, labelled by id.
  const auto truths = elements(svg, "path", "truth");
  ASSERT_EQ(truths.size(), 2U);
  for (const auto& truth : truths) EXPECT_EQ(truth.at("stroke"), "black");
  EXPECT_NE(svg.find(">t1</text>"), std::string::npos);
  EXPECT_NE(svg.find(">t2</text>"), std::string::npos);
}

TEST(Plot, FinalEllipsesHaveThe95PercentGeometry) {
  const Scenario scenario = small_scenario();
  const auto record = small_record(scenario);
  const std::string svg = vantage::render_svg_plot(scenario, record);
  const Transform t(svg);
  const auto ellipses = elements(svg, "ellipse", "final-ellipse");
  ASSERT_EQ(ellipses.size(), 2U);
  const double tolerance = 0.002 / t.scale;  // emitted with 3 decimals in pixels

  // t1: information diag(4, 1) -> covariance diag(0.25, 1): semi-axes sqrt(chi2) along y and
  // 0.5 sqrt(chi2) along x.
  const auto& e1 = ellipses[0];
  EXPECT_EQ(e1.at("data-target"), "t1");
  EXPECT_NEAR(t.world_x(number(e1, "cx")), 5.1, tolerance);
  EXPECT_NEAR(t.world_y(number(e1, "cy")), 7.9, tolerance);
  EXPECT_NEAR(number(e1, "rx") / t.scale, std::sqrt(kChi2), tolerance);
  EXPECT_NEAR(number(e1, "ry") / t.scale, 0.5 * std::sqrt(kChi2), tolerance);
  expect_angle_mod_180(rotation(e1), 90.0);  // the long (rx) axis is vertical

  // t2: the same information rotated by 30 degrees: the covariance's long axis is the
  // information's short one, at 30 + 90 = 120 degrees counter-clockwise, i.e. -120 in SVG.
  const auto& e2 = ellipses[1];
  EXPECT_EQ(e2.at("data-target"), "t2");
  EXPECT_NEAR(number(e2, "rx") / t.scale, std::sqrt(kChi2), tolerance);
  EXPECT_NEAR(number(e2, "ry") / t.scale, 0.5 * std::sqrt(kChi2), tolerance);
  expect_angle_mod_180(rotation(e2), -120.0);

  // Final estimate dots at the estimates.
  const auto dots = elements(svg, "circle", "final-estimate");
  ASSERT_EQ(dots.size(), 2U);
  EXPECT_NEAR(t.world_x(number(dots[1], "cx")), -2.9, tolerance);
  EXPECT_NEAR(t.world_y(number(dots[1], "cy")), 6.2, tolerance);

  // Priors: information 0.25 I -> covariance 4 I -> circles of radius 2 sqrt(chi2).
  const auto priors = elements(svg, "ellipse", "prior-ellipse");
  ASSERT_EQ(priors.size(), 2U);
  for (const auto& prior : priors) {
    EXPECT_NEAR(number(prior, "rx") / t.scale, 2.0 * std::sqrt(kChi2), tolerance);
    EXPECT_NEAR(number(prior, "ry") / t.scale, 2.0 * std::sqrt(kChi2), tolerance);
  }
  EXPECT_NEAR(t.world_x(number(priors[0], "cx")), 4.0, tolerance);
  EXPECT_NEAR(t.world_y(number(priors[0], "cy")), 7.0, tolerance);
}

TEST(Plot, DashedNoGoCirclesAroundTheFinalEstimates) {
  const Scenario scenario = small_scenario();
  const std::string svg = vantage::render_svg_plot(scenario, small_record(scenario));
  const Transform t(svg);
  const auto circles = elements(svg, "circle", "no-go");
  ASSERT_EQ(circles.size(), 2U);
  const double tolerance = 0.002 / t.scale;
  EXPECT_NEAR(number(circles[0], "r") / t.scale, 1.5, tolerance);
  EXPECT_NEAR(t.world_x(number(circles[0], "cx")), 5.1, tolerance);
  EXPECT_NEAR(t.world_y(number(circles[0], "cy")), 7.9, tolerance);
  EXPECT_NEAR(t.world_x(number(circles[1], "cx")), -2.9, tolerance);
  EXPECT_FALSE(circles[0].at("stroke-dasharray").empty());
  // The whole no-go circle fits in the view.
  for (const auto& c : circles) {
    EXPECT_TRUE(t.inside(number(c, "cx") - number(c, "r"), number(c, "cy") - number(c, "r")));
    EXPECT_TRUE(t.inside(number(c, "cx") + number(c, "r"), number(c, "cy") + number(c, "r")));
  }
}

TEST(Plot, HugeEllipsesDoNotBlowUpTheView) {
  Scenario scenario = small_scenario();
  for (auto& target : scenario.targets) target.information = Eigen::Matrix2d::Identity() * 1e-12;
  const std::string svg = vantage::render_svg_plot(scenario, small_record(scenario));
  const Transform t(svg);
  // Content spans about 13 m; a 95 % prior of radius ~2.4e6 m must not set the scale.
  EXPECT_GT(t.scale, 800.0 / 60.0);
  EXPECT_FALSE(has_non_finite(svg));
}

TEST(Plot, EmptyRecordStillRenders) {
  Scenario scenario = small_scenario();
  std::string svg;
  ASSERT_NO_THROW(svg = vantage::render_svg_plot(scenario, {}));
  EXPECT_EQ(svg.substr(svg.size() - 6), "</svg>");
  EXPECT_TRUE(elements(svg, "polyline").empty());
  EXPECT_TRUE(elements(svg, "ellipse", "final-ellipse").empty());
  EXPECT_EQ(elements(svg, "ellipse", "prior-ellipse").size(), 2U);
  EXPECT_EQ(elements(svg, "circle", "start").size(), 2U);  // scenario start poses
  EXPECT_NE(svg.find(">t1</text>"), std::string::npos);

  // Even an empty scenario.
  ASSERT_NO_THROW(svg = vantage::render_svg_plot(Scenario{}, {}));
  EXPECT_EQ(svg.substr(svg.size() - 6), "</svg>");
  EXPECT_FALSE(has_non_finite(svg));
}

TEST(Plot, SingularInformationDrawsNoEllipse) {
  const Scenario scenario = small_scenario();
  auto record = small_record(scenario);
  record.back().targets[0].information[0] = 0.0;  // unbounded in x
  const std::string svg = vantage::render_svg_plot(scenario, record);
  const auto ellipses = elements(svg, "ellipse", "final-ellipse");
  ASSERT_EQ(ellipses.size(), 1U);
  EXPECT_EQ(ellipses[0].at("data-target"), "t2");
  EXPECT_EQ(elements(svg, "circle", "final-estimate").size(), 2U);
}

TEST(Plot, WriteSvgPlot) {
  const Scenario scenario = small_scenario();
  const auto record = small_record(scenario);
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("vantage_test_plot_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / "plot.svg").string();
  vantage::write_svg_plot(scenario, record, path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), vantage::render_svg_plot(scenario, record) + "\n");
  std::filesystem::remove_all(dir);

  const std::string bad = "/nonexistent-vantage-dir/sub/plot.svg";
  try {
    vantage::write_svg_plot(scenario, record, bad);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}
