// The view's building blocks (docs/view.md): the MCAP writer's CRC and framing, its full-disk
// error, and the scene's bounded size per line. The files themselves are checked by the
// reference reader in the integration tests (tests/integration/view.cmake).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "vantage/cli/sim_command.hpp"
#include "vantage/io/output_error.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/io/scenario_writer.hpp"
#include "vantage/view/joined_view.hpp"
#include "vantage/view/mcap_writer.hpp"
#include "vantage/view/view_messages.hpp"

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(McapWriter, Crc32IsTheIeeeOne) {
  EXPECT_EQ(vantage::view::crc32("123456789"), 0xCBF43926U);  // the standard check value
  EXPECT_EQ(vantage::view::crc32(""), 0U);
  // Continued over two parts it equals the CRC of the whole.
  EXPECT_EQ(vantage::view::crc32("56789", vantage::view::crc32("1234")), 0xCBF43926U);
}

TEST(McapWriter, FileStartsAndEndsWithTheMagic) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "vantage_test_view.mcap").string();
  vantage::view::McapWriter writer(path, "test");
  const auto schema = writer.add_schema({"s", "jsonschema", "{}"});
  const auto channel = writer.add_channel({"/t", schema, "json"});
  writer.add_message(channel, 5, 5, "{}");
  writer.flush_chunk();
  writer.finish();
  const std::string bytes = read_file(path);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(bytes.size(), 2 * magic.size());
  EXPECT_EQ(bytes.substr(0, 8), magic);
  EXPECT_EQ(bytes.substr(bytes.size() - 8), magic);
  EXPECT_EQ(bytes.size(), writer.bytes_written());
  std::filesystem::remove(path);
}

TEST(McapWriter, FullDiskNamesTheFile) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    vantage::view::McapWriter writer("/dev/full", "test");
    FAIL() << "writing to /dev/full did not fail";
  } catch (const vantage::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write /dev/full"), std::string::npos) << e.what();
  }
}

// The scene carries each robot's whole path, thinned: its size per line stays bounded, so
// the file grows linearly with the steps.
TEST(ViewMessages, SceneSizeDoesNotGrowWithTheSteps) {
  vantage::Scenario scenario =
      vantage::load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
  scenario.steps = 400;
  const auto record = vantage::cli::simulate(scenario);
  vantage::view::ViewMessages messages(scenario);
  std::size_t at_100 = 0, at_400 = 0;
  for (const auto& line : record) {
    const auto out = messages.of_line(line);
    ASSERT_EQ(messages.channels()[out.front().channel].topic, "/vantage/scene");
    const auto scene = nlohmann::json::parse(out.front().data);
    for (const auto& e : scene["entities"])
      if (e["id"] == "path/r1") {
        EXPECT_LE(e["lines"][0]["points"].size(), 64U) << "k=" << line.k;
      }
    if (line.k == 100) at_100 = out.front().data.size();
    if (line.k == 400) at_400 = out.front().data.size();
  }
  ASSERT_GT(at_100, 0U);
  EXPECT_LT(at_400, at_100 * 5 / 4)
      << "the scene at k=400 is " << at_400 << " bytes, at k=100 " << at_100;
}

// Two builders over the same record give the same messages (run.mcap and the live view).
TEST(ViewMessages, SameRecordSameMessages) {
  vantage::Scenario scenario =
      vantage::load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
  scenario.steps = 10;
  const auto record = vantage::cli::simulate(scenario);
  vantage::view::ViewMessages a(scenario), b(scenario);
  for (const auto& line : record) {
    const auto ma = a.of_line(line), mb = b.of_line(line);
    ASSERT_EQ(ma.size(), mb.size());
    for (std::size_t i = 0; i < ma.size(); ++i) {
      EXPECT_EQ(ma[i].channel, mb[i].channel);
      EXPECT_EQ(ma[i].log_time, static_cast<std::uint64_t>(line.k) * 1000000000U);
      EXPECT_EQ(ma[i].data, mb[i].data);
    }
  }
}

TEST(ViewMessages, PlanSaysWhichRobotsCheckCannotReplay) {
  // The record's plan.own_state, plan.cut_short and plan.partial (docs/record.md) reach the
  // plan message as arrays (empty when none) and the events as one warning each.
  vantage::Scenario scenario =
      vantage::load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
  scenario.steps = 3;
  auto record = vantage::cli::simulate(scenario);
  record[2].plan->partial = {"r1", "r2"};
  record[2].plan->cut_short = {"r2"};
  vantage::view::ViewMessages view(scenario);
  // Per line: the plan message's JSON and the events' texts.
  auto messages_of = [&](const vantage::RecordLine& line) {
    nlohmann::json plan;
    std::string events;
    for (const auto& m : view.of_line(line)) {
      const std::string& topic = view.channels()[m.channel].topic;
      if (topic == "/vantage/plan") plan = nlohmann::json::parse(m.data);
      if (topic == "/vantage/events") events += nlohmann::json::parse(m.data).at("message");
    }
    return std::pair{plan, events};
  };
  (void)messages_of(record[0]);
  const auto [plain, plain_events] = messages_of(record[1]);
  for (const char* key : {"own_state", "cut_short", "partial"})
    EXPECT_EQ(plain.at(key), nlohmann::json::array()) << key;
  EXPECT_EQ(plain_events.find("robot(s)"), std::string::npos) << plain_events;
  const auto [marked, events] = messages_of(record[2]);
  EXPECT_EQ(marked.at("partial"), nlohmann::json::array({"r1", "r2"}));
  EXPECT_EQ(marked.at("cut_short"), nlohmann::json::array({"r2"}));
  EXPECT_NE(events.find("step 2: 2 robot(s) hold their part of a joint plan for other robots "
                        "or poses"),
            std::string::npos)
      << events;
  EXPECT_NE(events.find("step 2: 1 robot(s) applied a negotiation cut short at its deadline"),
            std::string::npos)
      << events;
}

// vantage_view's view (docs/view.md, "Joining a run"): from the scenario's YAML and the record
// lines' JSON, with the notes, the very messages the world's builder gives.
TEST(JoinedView, FeedTextGivesTheWorldsMessages) {
  vantage::Scenario scenario =
      vantage::load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
  scenario.steps = 10;
  const auto record = vantage::cli::simulate(scenario);
  const vantage::view::FeedScenario parsed =
      vantage::view::parse_feed_scenario(vantage::format_scenario_yaml(scenario), "feed");
  ASSERT_TRUE(parsed.status.ok()) << parsed.status.message();
  vantage::view::JoinedView joined(*parsed.scenario);
  vantage::view::ViewMessages world(scenario);
  ASSERT_EQ(joined.channels().size(), world.channels().size());
  const std::vector<std::pair<vantage::LogLevel, std::string>> notes = {
      {vantage::LogLevel::warn, "robot 'r2' lost at step 3"}};
  for (const auto& line : record) {
    if (line.k == 3) world.note(notes[0].first, notes[0].second);
    std::vector<vantage::view::ViewMessage> got;
    const vantage::Status taken = joined.take_line(
        line.k, vantage::to_json_line(line),
        line.k == 3 ? notes : std::vector<std::pair<vantage::LogLevel, std::string>>{}, got);
    ASSERT_TRUE(taken.ok()) << taken.message();
    const auto expected = world.of_line(line);
    ASSERT_EQ(got.size(), expected.size()) << "k=" << line.k;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].channel, expected[i].channel);
      EXPECT_EQ(got[i].log_time, expected[i].log_time);
      EXPECT_EQ(got[i].data, expected[i].data);
    }
  }
  EXPECT_TRUE(joined.complete());
}

// What a viewer refuses, named, and a refused line changes nothing.
TEST(JoinedView, BadFeedSamplesAreRefused) {
  EXPECT_FALSE(vantage::view::parse_feed_scenario("robots: [unclosed", "feed").status.ok());
  vantage::Scenario scenario =
      vantage::load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
  scenario.steps = 3;
  const auto record = vantage::cli::simulate(scenario);
  vantage::view::JoinedView joined(scenario);
  std::vector<vantage::view::ViewMessage> out;
  const auto refused = [&](int k, const std::string& text) {
    const vantage::Status s = joined.take_line(k, text, {}, out);
    EXPECT_FALSE(s.ok()) << text;
    return s.message();
  };
  EXPECT_NE(refused(0, "{not json").find("not a record line"), std::string::npos);
  const std::string line0 = vantage::to_json_line(record[0]);
  EXPECT_NE(refused(1, line0).find("the sample says k=1, its line k=0"), std::string::npos);
  vantage::RecordLine stranger = record[0];
  stranger.robots[0].id = "r9";
  EXPECT_EQ(refused(0, vantage::to_json_line(stranger)), "unknown robot 'r9' in robots");
  stranger = record[0];
  stranger.targets[0].id = "t9";
  EXPECT_EQ(refused(0, vantage::to_json_line(stranger)), "unknown target 't9' in targets");
  stranger = record[0];
  stranger.k = 99;
  EXPECT_EQ(refused(99, vantage::to_json_line(stranger)), "step 99 outside 0 ... 3");
  EXPECT_FALSE(joined.last_k());
  ASSERT_TRUE(joined.take_line(0, line0, {}, out).ok());
  EXPECT_NE(refused(0, line0).find("not after the last line taken (k=0)"), std::string::npos);
  EXPECT_EQ(*joined.last_k(), 0);
}

}  // namespace
