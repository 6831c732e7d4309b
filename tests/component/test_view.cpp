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

}  // namespace
