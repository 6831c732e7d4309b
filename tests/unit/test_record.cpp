// The run record (docs/record.md): shape, key order, bit-exact doubles and named errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/io/record.hpp"

namespace {

using vantage::parse_record_line;
using vantage::RecordLine;
using vantage::RecordObservation;
using vantage::RecordPlan;
using vantage::RecordRobot;
using vantage::RecordTarget;
using vantage::to_json_line;

std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

#define EXPECT_BITS_EQ(a, b) EXPECT_EQ(bits(a), bits(b)) << (a) << " vs " << (b)

RecordLine awkward_line() {
  RecordLine line;
  line.k = 3;
  line.robots.push_back(RecordRobot{"r1", {1e-300, -0.0, std::numbers::pi}, 0.1 + 0.2});
  line.robots.push_back(
      RecordRobot{"r2", {-1.0 / 3.0, 5e-324, -std::numbers::pi / 7.0}, std::nullopt});
  line.observations.push_back(RecordObservation{"r1", "t1", 2.0 / 3.0, std::nullopt, std::nullopt});
  line.observations.push_back(
      RecordObservation{"r2", "t1", -0.0, 4, vantage::Pose{0.1 + 0.2, -0.0, 3.0}});
  RecordTarget target;
  target.id = "t1";
  target.estimate = Eigen::Vector2d(0.1 + 0.2, 1e300);
  target.information[0] = std::numeric_limits<double>::max();
  target.information[1] = -std::numeric_limits<double>::min();
  target.information[2] = std::numeric_limits<double>::denorm_min();
  target.truth = Eigen::Vector2d(123456789.123456789, -9.87654321e-7);
  line.targets.push_back(target);
  RecordPlan plan;
  plan.objective = std::numbers::e;
  // Deliberately not alphabetical: the robot order must survive.
  plan.controls = {{"r2", {0.1, -0.2, 0.30000000000000004}}, {"r1", {}}};
  plan.seconds = 1.0 / 7.0;
  line.plan = plan;
  return line;
}

void expect_same(const RecordLine& a, const RecordLine& b) {
  EXPECT_EQ(a.k, b.k);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].id, b.robots[i].id);
    EXPECT_BITS_EQ(a.robots[i].pose.x, b.robots[i].pose.x);
    EXPECT_BITS_EQ(a.robots[i].pose.y, b.robots[i].pose.y);
    EXPECT_BITS_EQ(a.robots[i].pose.phi, b.robots[i].pose.phi);
    ASSERT_EQ(a.robots[i].omega.has_value(), b.robots[i].omega.has_value());
    if (a.robots[i].omega) {
      EXPECT_BITS_EQ(*a.robots[i].omega, *b.robots[i].omega);
    }
  }
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t i = 0; i < a.observations.size(); ++i) {
    EXPECT_EQ(a.observations[i].robot, b.observations[i].robot);
    EXPECT_EQ(a.observations[i].target, b.observations[i].target);
    EXPECT_BITS_EQ(a.observations[i].bearing, b.observations[i].bearing);
    EXPECT_EQ(a.observations[i].taken_at, b.observations[i].taken_at);
    ASSERT_EQ(a.observations[i].pose.has_value(), b.observations[i].pose.has_value());
    if (a.observations[i].pose) {
      EXPECT_BITS_EQ(a.observations[i].pose->x, b.observations[i].pose->x);
      EXPECT_BITS_EQ(a.observations[i].pose->y, b.observations[i].pose->y);
      EXPECT_BITS_EQ(a.observations[i].pose->phi, b.observations[i].pose->phi);
    }
  }
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    EXPECT_EQ(a.targets[i].id, b.targets[i].id);
    for (int d = 0; d < 2; ++d) {
      EXPECT_BITS_EQ(a.targets[i].estimate[d], b.targets[i].estimate[d]);
      EXPECT_BITS_EQ(a.targets[i].truth[d], b.targets[i].truth[d]);
    }
    for (int d = 0; d < 3; ++d) {
      EXPECT_BITS_EQ(a.targets[i].information[d], b.targets[i].information[d]);
    }
  }
  ASSERT_EQ(a.plan.has_value(), b.plan.has_value());
  if (a.plan) {
    EXPECT_BITS_EQ(a.plan->objective, b.plan->objective);
    EXPECT_BITS_EQ(a.plan->seconds, b.plan->seconds);
    ASSERT_EQ(a.plan->controls.size(), b.plan->controls.size());
    for (std::size_t i = 0; i < a.plan->controls.size(); ++i) {
      EXPECT_EQ(a.plan->controls[i].first, b.plan->controls[i].first);
      ASSERT_EQ(a.plan->controls[i].second.size(), b.plan->controls[i].second.size());
      for (std::size_t j = 0; j < a.plan->controls[i].second.size(); ++j) {
        EXPECT_BITS_EQ(a.plan->controls[i].second[j], b.plan->controls[i].second[j]);
      }
    }
  }
}

/// Expects parse_record_line(text) to refuse the line with a message that contains `key`.
void expect_error_naming(const std::string& text, const std::string& key) {
  const vantage::Expected<RecordLine> line = parse_record_line(text);
  ASSERT_FALSE(line.ok()) << "no error for: " << text;
  EXPECT_EQ(line.status().code(), vantage::StatusCode::invalid_input);
  EXPECT_NE(line.status().message().find(key), std::string::npos)
      << "message \"" << line.status().message() << "\" does not name \"" << key << "\"";
}

const char* const kGood =
    R"({"k":2,"robots":[{"id":"r1","pose":[0,1.5,0.25],"omega":0.1}],)"
    R"("observations":[{"robot":"r1","target":"t1","bearing":0.5}],)"
    R"("targets":[{"id":"t1","estimate":[1,2],"information":[1,0,1],"truth":[1.5,2.5]}],)"
    R"("plan":{"objective":1.0,"controls":{"r1":[0.1,0.2]},"seconds":0.01}})";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vantage_test_record_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

}  // namespace

TEST(Record, AwkwardDoublesRoundTripBitExact) {
  const RecordLine line = awkward_line();
  const std::string text = to_json_line(line);
  EXPECT_EQ(text.find('\n'), std::string::npos);
  const RecordLine back = parse_record_line(text).value();
  expect_same(line, back);
  EXPECT_TRUE(std::signbit(back.robots[0].pose.y));  // -0.0 keeps its sign
  EXPECT_TRUE(std::signbit(back.observations[1].bearing));
  // And the text is stable: writing what we read gives the same line.
  EXPECT_EQ(to_json_line(back), text);
}

TEST(Record, RandomDoublesRoundTripBitExact) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  std::uniform_int_distribution<std::uint64_t> any_bits;
  for (int trial = 0; trial < 200; ++trial) {
    auto random_double = [&]() {
      if (trial % 2 == 0) return uniform(rng);
      // Random bit patterns cover every exponent; skip NaN/Inf (refused by design).
      for (;;) {
        const double v = std::bit_cast<double>(any_bits(rng));
        if (std::isfinite(v)) return v;
      }
    };
    RecordLine line;
    line.k = trial;
    line.robots.push_back(
        RecordRobot{"r", {random_double(), random_double(), random_double()}, random_double()});
    line.observations.push_back(
        RecordObservation{"r", "t", random_double(), std::nullopt, std::nullopt});
    RecordTarget target;
    target.id = "t";
    target.estimate = Eigen::Vector2d(random_double(), random_double());
    target.information[0] = random_double();
    target.information[1] = random_double();
    target.information[2] = random_double();
    target.truth = Eigen::Vector2d(random_double(), random_double());
    line.targets.push_back(target);
    RecordPlan plan;
    plan.objective = random_double();
    plan.controls = {{"r", {random_double(), random_double(), random_double()}}};
    plan.seconds = random_double();
    line.plan = plan;
    expect_same(line, parse_record_line(to_json_line(line)).value());
  }
}

TEST(Record, NullOmegaAndNoPlanAtFinalStep) {
  RecordLine line;
  line.k = 40;
  line.robots.push_back(RecordRobot{"r1", {1.0, 2.0, 0.5}, std::nullopt});
  const std::string text = to_json_line(line);
  const auto json = nlohmann::json::parse(text);
  EXPECT_TRUE(json["robots"][0]["omega"].is_null());
  EXPECT_FALSE(json.contains("plan"));
  EXPECT_TRUE(json["observations"].is_array());
  EXPECT_TRUE(json["targets"].is_array());
  const RecordLine back = parse_record_line(text).value();
  EXPECT_FALSE(back.robots[0].omega.has_value());
  EXPECT_FALSE(back.plan.has_value());
  EXPECT_EQ(back.k, 40);
}

TEST(Record, KeyOrderMatchesSpec) {
  const std::string text = to_json_line(awkward_line());
  const auto json = nlohmann::ordered_json::parse(text);
  auto keys = [](const nlohmann::ordered_json& object) {
    std::vector<std::string> out;
    for (auto it = object.begin(); it != object.end(); ++it) out.push_back(it.key());
    return out;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(keys(json), (V{"k", "robots", "observations", "targets", "plan"}));
  EXPECT_EQ(keys(json["robots"][0]), (V{"id", "pose", "omega"}));
  EXPECT_EQ(keys(json["observations"][0]), (V{"robot", "target", "bearing"}));
  EXPECT_EQ(keys(json["targets"][0]), (V{"id", "estimate", "information", "truth"}));
  EXPECT_EQ(keys(json["plan"]), (V{"objective", "controls", "seconds"}));
  EXPECT_EQ(keys(json["plan"]["controls"]), (V{"r2", "r1"}));  // given robot order
  EXPECT_EQ(json["robots"][0]["pose"].size(), 3U);
  EXPECT_EQ(json["targets"][0]["information"].size(), 3U);
  EXPECT_TRUE(json["k"].is_number_integer());
  // Compact, starts with k.
  EXPECT_EQ(text.rfind("{\"k\":3,\"robots\":[{\"id\":\"r1\",\"pose\":[", 0), 0U) << text;
}

TEST(Record, ByIsWrittenOnlyWhenGivenAndReadBack) {
  RecordLine line = awkward_line();
  EXPECT_EQ(to_json_line(line).find("\"by\""), std::string::npos)
      << "no key when the mode's planner made the plan";
  line.plan->by = {{"r2", vantage::PlanSource::held}, {"r1", vantage::PlanSource::planner}};
  const std::string text = to_json_line(line);
  const auto json = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (auto it = json["plan"].begin(); it != json["plan"].end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"objective", "controls", "seconds", "by"}));
  EXPECT_EQ(json["plan"]["by"].dump(), R"({"r2":"held","r1":"planner"})");
  EXPECT_EQ(parse_record_line(text).value().plan->by, line.plan->by);
  EXPECT_EQ(vantage::planned_by(*line.plan, vantage::PlanningMode::centralised), "mixed");
  line.plan->by = {{"r2", vantage::PlanSource::agent}, {"r1", vantage::PlanSource::agent}};
  EXPECT_EQ(vantage::planned_by(*line.plan, vantage::PlanningMode::centralised), "agents");
  line.plan->by.clear();
  EXPECT_EQ(vantage::planned_by(*line.plan, vantage::PlanningMode::decentralised), "agents");
  EXPECT_EQ(vantage::planned_by(*line.plan, vantage::PlanningMode::centralised), "planner");
  const std::string good = kGood;
  const std::string with_by =
      replaced(good, R"("seconds":0.01})", R"("seconds":0.01,"by":{"r1":"agent"}})");
  EXPECT_EQ(parse_record_line(with_by).value().plan->by,
            (decltype(line.plan->by){{"r1", vantage::PlanSource::agent}}));
  expect_error_naming(replaced(with_by, R"("agent")", R"("someone")"),
                      R"(plan.by.r1: expected "planner", "agent" or "held", got "someone")");
  expect_error_naming(replaced(with_by, R"({"r1":"agent"})", R"(["agent"])"),
                      "plan.by: expected an object");
}

TEST(Record, OwnStateIsWrittenOnlyWhenGivenAndReadBack) {
  RecordLine line = awkward_line();
  EXPECT_EQ(to_json_line(line).find("own_state"), std::string::npos)
      << "no key when every agent agreed";
  line.plan->own_state = {"r2"};
  const std::string text = to_json_line(line);
  EXPECT_EQ(nlohmann::ordered_json::parse(text)["plan"]["own_state"].dump(), R"(["r2"])");
  EXPECT_EQ(parse_record_line(text).value().plan->own_state, line.plan->own_state);
  const std::string with_own =
      replaced(kGood, R"("seconds":0.01})", R"("seconds":0.01,"own_state":["r1"]})");
  EXPECT_EQ(parse_record_line(with_own).value().plan->own_state, std::vector<std::string>{"r1"});
  expect_error_naming(replaced(with_own, R"(["r1"])", R"("r1")"),
                      "plan.own_state: expected an array");
  expect_error_naming(replaced(with_own, R"(["r1"])", R"([1])"),
                      "plan.own_state[0]: expected a robot id");
  // plan.cut_short: the same shape, written only when a negotiation stopped at its deadline.
  line.plan->own_state.clear();
  EXPECT_EQ(to_json_line(line).find("cut_short"), std::string::npos)
      << "no key when every negotiation finished";
  line.plan->cut_short = {"r1", "r2"};
  EXPECT_EQ(parse_record_line(to_json_line(line)).value().plan->cut_short, line.plan->cut_short);
  const std::string with_cut =
      replaced(kGood, R"("seconds":0.01})", R"("seconds":0.01,"cut_short":["r1"]})");
  EXPECT_EQ(parse_record_line(with_cut).value().plan->cut_short, std::vector<std::string>{"r1"});
  expect_error_naming(replaced(with_cut, R"(["r1"])", R"("r1")"),
                      "plan.cut_short: expected an array");
  expect_error_naming(replaced(with_cut, R"(["r1"])", R"([1])"),
                      "plan.cut_short[0]: expected a robot id");
}

TEST(Record, BoundIsWrittenOnlyWhenGivenAndReadBack) {
  RecordLine line = awkward_line();
  EXPECT_EQ(to_json_line(line).find("\"bound\""), std::string::npos)
      << "no key for a proven optimum";
  EXPECT_FALSE(parse_record_line(to_json_line(line)).value().plan->bound);
  line.plan->bound = line.plan->objective + 0.1000000000000001;
  const std::string text = to_json_line(line);
  const auto json = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (auto it = json["plan"].begin(); it != json["plan"].end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"objective", "bound", "controls", "seconds"}));
  const auto back = parse_record_line(text).value().plan->bound;
  ASSERT_TRUE(back);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(*back), std::bit_cast<std::uint64_t>(*line.plan->bound));
  expect_error_naming(
      replaced(kGood, R"("plan":{"objective":)", R"("plan":{"bound":"x","objective":)"),
      "plan.bound");
}

TEST(Record, PlanningRunsNameWhoPlannedWhichSteps) {
  vantage::PlanningRuns runs(vantage::PlanningMode::centralised);
  auto line = [](int k, std::vector<std::pair<std::string, vantage::PlanSource>> by) {
    RecordLine l;
    l.k = k;
    l.plan = RecordPlan{};
    l.plan->by = std::move(by);
    return l;
  };
  using vantage::PlanSource;
  for (int k = 0; k < 3; ++k) runs.add(line(k, {}));
  EXPECT_TRUE(runs.as_the_mode_plans());
  runs.add(line(3, {{"r1", PlanSource::held}, {"r2", PlanSource::held}}));
  for (int k = 4; k < 6; ++k)
    runs.add(line(k, {{"r1", PlanSource::agent}, {"r2", PlanSource::agent}}));
  runs.add(line(6, {}));
  RecordLine last;
  last.k = 7;  // k = T: no plan
  runs.add(last);
  EXPECT_FALSE(runs.as_the_mode_plans());
  EXPECT_EQ(runs.describe(), "planner 0-2, held 3, agents 4-5, planner 6");
}

TEST(Record, GoodLineParses) {
  const RecordLine line = parse_record_line(kGood).value();
  EXPECT_EQ(line.k, 2);
  ASSERT_EQ(line.robots.size(), 1U);
  EXPECT_EQ(line.robots[0].pose, (vantage::Pose{0.0, 1.5, 0.25}));
  ASSERT_TRUE(line.plan);
  ASSERT_EQ(line.plan->controls.size(), 1U);
  EXPECT_EQ(line.plan->controls[0].first, "r1");
  EXPECT_EQ(line.plan->controls[0].second, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(line.targets[0].information[2], 1.0);
}

TEST(Record, ErrorsNameTheKey) {
  const std::string good = kGood;
  expect_error_naming(replaced(good, R"("k":2,)", ""), "k: missing key");
  expect_error_naming(replaced(good, R"("k":2)", R"("k":"2")"), "k");
  expect_error_naming(replaced(good, R"("k":2)", R"("k":2.5)"), "k");
  expect_error_naming(replaced(good, R"("pose":[0,1.5,0.25])", R"("pose":[0,1.5])"),
                      "robots[0].pose: expected 3 numbers");
  expect_error_naming(replaced(good, R"("pose":[0,1.5,0.25])", R"("pose":[0,"x",0.25])"),
                      "robots[0].pose");
  expect_error_naming(replaced(good, R"("pose":[0,1.5,0.25],)", ""), "robots[0].pose");
  expect_error_naming(replaced(good, R"("omega":0.1)", R"("omega":"fast")"), "robots[0].omega");
  expect_error_naming(replaced(good, R"(,"omega":0.1)", ""), "robots[0].omega");
  expect_error_naming(replaced(good, R"("id":"r1")", R"("id":1)"), "robots[0].id");
  expect_error_naming(
      replaced(good, R"([{"id":"r1","pose":[0,1.5,0.25],"omega":0.1}])", R"({"id":"r1"})"),
      "robots: expected an array");
  expect_error_naming(replaced(good, R"([{"id":"r1","pose":[0,1.5,0.25],"omega":0.1}])", "[7]"),
                      "robots[0]: expected an object");
  expect_error_naming(replaced(good, R"("bearing":0.5)", R"("bearing":null)"),
                      "observations[0].bearing");
  expect_error_naming(replaced(good, R"("target":"t1",)", ""), "observations[0].target");
  expect_error_naming(replaced(good, R"("information":[1,0,1])", R"("information":[1,0])"),
                      "targets[0].information: expected 3 numbers");
  expect_error_naming(replaced(good, R"("truth":[1.5,2.5])", R"("truth":true)"),
                      "targets[0].truth");
  expect_error_naming(replaced(good, R"("estimate":[1,2],)", ""), "targets[0].estimate");
  expect_error_naming(replaced(good, R"({"r1":[0.1,0.2]})", R"({"r1":[0.1,"a"]})"),
                      "plan.controls.r1[1]");
  expect_error_naming(replaced(good, R"({"r1":[0.1,0.2]})", R"([0.1,0.2])"), "plan.controls");
  expect_error_naming(replaced(good, R"(,"seconds":0.01)", ""), "plan.seconds");
  expect_error_naming(replaced(good, R"("objective":1.0)", R"("objective":1e999)"),
                      "invalid JSON");  // nlohmann refuses the overflow before we see a key
  expect_error_naming("[1,2,3]", "object");
  expect_error_naming("{\"k\":", "JSON");
}

TEST(Record, NonFiniteValuesAreRefused) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (const double value : bad) {
    auto expect_refused = [](const RecordLine& line, const std::string& field) {
      try {
        (void)to_json_line(line);
        ADD_FAILURE() << "no error for " << field;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      }
    };
    RecordLine line = awkward_line();
    line.robots[1].pose.phi = value;
    expect_refused(line, "robots[1].pose[2]");
    line = awkward_line();
    line.robots[0].omega = value;
    expect_refused(line, "robots[0].omega");
    line = awkward_line();
    line.observations[1].bearing = value;
    expect_refused(line, "observations[1].bearing");
    line = awkward_line();
    line.targets[0].information[1] = value;
    expect_refused(line, "targets[0].information[1]");
    line = awkward_line();
    line.targets[0].truth.y() = value;
    expect_refused(line, "targets[0].truth[1]");
    line = awkward_line();
    line.plan->controls[0].second[2] = value;
    expect_refused(line, "plan.controls.r2[2]");
    line = awkward_line();
    line.plan->seconds = value;
    expect_refused(line, "plan.seconds");
  }
}

TEST_F(TempDir, WriteThenReadRecord) {
  std::vector<RecordLine> lines;
  for (int k = 0; k < 3; ++k) {
    RecordLine line = awkward_line();
    line.k = k;
    if (k == 2) {
      line.plan.reset();
      for (auto& robot : line.robots) robot.omega.reset();
    }
    lines.push_back(line);
  }
  const auto path = (dir_ / "run.jsonl").string();
  {
    std::ofstream out(path);
    vantage::write_record(out, lines);
    out << "\n   \n";  // blank lines are skipped
  }
  const auto back = vantage::read_record(path);
  ASSERT_EQ(back.size(), lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) expect_same(lines[i], back[i]);

  std::ostringstream text;
  vantage::write_record(text, lines);
  const std::string s = text.str();
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 3);
  EXPECT_EQ(s.back(), '\n');
}

TEST_F(TempDir, ReadRecordReportsFileAndLine) {
  const auto path = (dir_ / "bad.jsonl").string();
  {
    std::ofstream out(path);
    out << kGood << "\n\n" << replaced(kGood, R"("bearing":0.5)", R"("bearing":"x")") << "\n";
  }
  try {
    (void)vantage::read_record(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ":3: ", 0), 0U) << message;
    EXPECT_NE(message.find("observations[0].bearing"), std::string::npos) << message;
  }
}

TEST_F(TempDir, ReadRecordMissingFileNamesThePath) {
  const auto path = (dir_ / "missing.jsonl").string();
  try {
    (void)vantage::read_record(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

namespace vantage {
namespace {

TEST(Record, MeasuredPoseIsMarkedOnlyWhenMeasuredAndReadBack) {
  RecordLine line;
  line.k = 3;
  line.robots.push_back(RecordRobot{"r1", {1.0, 2.0, 0.5}, 0.6, true});
  line.robots.push_back(RecordRobot{"r2", {1.0, 2.0, 0.5}, 0.6, false});
  const std::string text = to_json_line(line);
  const auto json = nlohmann::json::parse(text);
  EXPECT_EQ(json["robots"][0]["measured"], true);
  EXPECT_FALSE(
      json["robots"][1].contains("measured"));  // records of simulated bodies are unchanged
  const RecordLine back = parse_record_line(text).value();
  EXPECT_TRUE(back.robots[0].measured);
  EXPECT_FALSE(back.robots[1].measured);
  auto bad = json;
  bad["robots"][0]["measured"] = "yes";
  EXPECT_FALSE(parse_record_line(bad.dump()).ok());
}

}  // namespace
}  // namespace vantage
