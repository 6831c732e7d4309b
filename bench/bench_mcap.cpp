// The MCAP record's size and write time per step (docs/view.md): a 16-robot 80-step run
// (scenarios/sixteen-robots.yaml, decentralised: its centralised exact search is beyond the
// budget) and a 2000-step run of scenarios/default.yaml. The records come from the
// in-process run (`vantage sim`'s); each is then written as run.mcap `--repeat` times, and
// the median time is reported, with the JSONL record's size beside it. A Markdown table on
// stdout; not a test (timings are never pass/fail).
//   ./build/bin/vantage_bench_mcap [--out DIR] [--repeat N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "vantage/cli/sim_command.hpp"
#include "vantage/io/record.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/view/record_view.hpp"

namespace {

struct Case {
  const char* label;
  const char* file;
  int steps;  // 0: the scenario's
  bool decentralised;
};

}  // namespace

int main(int argc, char** argv) {
  std::string out = "out/bench-mcap";
  int repeat = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--out")
      out = argv[i + 1];
    else if (flag == "--repeat")
      repeat = std::max(1, std::stoi(argv[i + 1]));
  }
  std::filesystem::create_directories(out);
  const std::string source = VANTAGE_SOURCE_DIR;
  const std::vector<Case> cases = {
      {"16 robots, 80 steps", "/scenarios/sixteen-robots.yaml", 0, true},
      {"2 robots, 2000 steps", "/scenarios/default.yaml", 2000, false},
  };
  std::printf(
      "| run | steps | MCAP [bytes] | per step [bytes] | JSONL per step [bytes] | write per step "
      "[us] (median of %d) |\n",
      repeat);
  std::printf("|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    vantage::Scenario scenario = vantage::load_scenario(source + c.file);
    if (c.steps > 0) scenario.steps = c.steps;
    if (c.decentralised) scenario.planner.mode = vantage::PlanningMode::decentralised;
    const std::vector<vantage::RecordLine> record = vantage::cli::simulate(scenario);
    std::size_t jsonl = 0;
    for (const auto& line : record) jsonl += vantage::to_json_line(line).size() + 1;
    const std::string path = out + "/run.mcap";
    std::vector<double> seconds;
    for (int r = 0; r < repeat; ++r) {
      const auto start = std::chrono::steady_clock::now();
      vantage::view::McapRecordWriter writer(scenario, path);
      for (const auto& line : record) writer.append(line);
      writer.finish();
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(seconds.begin(), seconds.end());
    const auto bytes = std::filesystem::file_size(path);
    const double lines = static_cast<double>(record.size());
    std::printf("| %s | %zu | %ju | %.0f | %.0f | %.1f |\n", c.label, record.size(),
                static_cast<std::uintmax_t>(bytes), static_cast<double>(bytes) / lines,
                static_cast<double>(jsonl) / lines, seconds[seconds.size() / 2] / lines * 1e6);
  }
  return 0;
}
