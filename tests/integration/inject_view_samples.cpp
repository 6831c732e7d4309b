// vantage_test_view_injector: a stranger on a run's view feed (docs/view.md, "Joining a run:
// vantage_view"; view_join.sh). It joins the run's partition with the view feed's own writer
// and, once --viewers viewers (default 1) matched, writes bad samples that every vantage_view must
// reject and count, never show:
//   * a scenario that is no scenario (unparsable YAML);
//   * a line of another run id ("someone-else") in this run's partition;
//   * a line that is not JSON;
//   * the line of --line-file (a record line with an id of no robot of the run, made by
//     the test), under its own k.
//   vantage_test_view_injector --domain D --run-id ID --line-file F [--viewers N] [--wait-s S]
// Prints "view injector: 4 samples written"; exit 0, 1 when fewer viewers matched within
// --wait-s. (A viewer that matches only after the injector left never gets its samples: they
// live as long as their writer.)
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include "vantage/dds/view_feed.hpp"

int main(int argc, char** argv) {
  int domain = 0;
  std::string run_id, line_file;
  double wait_s = 30;
  std::size_t viewers = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--domain")
      domain = std::stoi(value);
    else if (flag == "--run-id")
      run_id = value;
    else if (flag == "--line-file")
      line_file = value;
    else if (flag == "--viewers")
      viewers = static_cast<std::size_t>(std::stoul(value));
    else if (flag == "--wait-s")
      wait_s = std::stod(value);
    else {
      std::cerr << "view injector: unknown flag " << flag << "\n";
      return 2;
    }
  }
  std::ifstream in(line_file);
  std::string line;
  if (run_id.empty() || !std::getline(in, line)) {
    std::cerr << "usage: vantage_test_view_injector --domain D --run-id ID --line-file F\n";
    return 2;
  }
  vantage::dds::ViewFeedWriter feed({domain, "", run_id, {}});
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(wait_s * 1000));
  while (feed.matched_readers() < viewers) {
    if (std::chrono::steady_clock::now() > deadline) {
      std::cerr << "view injector: " << feed.matched_readers() << " of " << viewers
                << " viewers matched within " << wait_s << " s\n";
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const int k = std::stoi(line.substr(line.find(':') + 1));  // {"k":N,...
  feed.publish_scenario("robots: [unclosed");
  feed.publish_line({"someone-else", 0, line, {}});
  feed.publish_line({run_id, 0, "{not json", {}});
  feed.publish_line({run_id, k, line, {}});
  feed.wait_acknowledged(std::chrono::milliseconds(3000));
  std::cout << "view injector: 4 samples written" << std::endl;
  return 0;
}
