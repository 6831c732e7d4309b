// The launcher's and the processes' fault handling without DDS (docs/failures.md): run ids
// and the names that carry them, the free-domain search and its locks, the processes'
// rejection reports, what the summary says was lost, and output errors that name the file.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "vantage/app/run_report.hpp"
#include "vantage/cli/domain_lock.hpp"
#include "vantage/cli/run_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/io/output_error.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/plot/plot.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/run_id.hpp"
#include "vantage/world/run_output.hpp"

using namespace vantage;

namespace {

Scenario three_robots() {
  return load_scenario(std::string(VANTAGE_SOURCE_DIR) +
                       "/tests/integration/scenarios/three-robots-short.yaml");
}

std::string fresh_dir(const std::string& name) {
  const std::string dir =
      ::testing::TempDir() + "/vantage-launcher-" + name + "-" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// `record` with robot `id` absent from every line after `last`, and (if `applied` is false)
/// without a turn rate in line `last`.
std::vector<RecordLine> drop_robot(std::vector<RecordLine> record, const std::string& id, int last,
                                   bool applied) {
  for (RecordLine& line : record) {
    auto& robots = line.robots;
    if (line.k > last)
      robots.erase(std::remove_if(robots.begin(), robots.end(),
                                  [&](const RecordRobot& r) { return r.id == id; }),
                   robots.end());
    else if (line.k == last && !applied)
      for (RecordRobot& r : robots)
        if (r.id == id) r.omega.reset();
  }
  return record;
}

}  // namespace

TEST(RunId, OnlyLettersDigitsDotUnderscoreDash) {
  EXPECT_EQ(run_id_problem("run-42_a.b"), "");
  EXPECT_EQ(run_id_problem(std::string(kMaxRunIdLength, 'x')), "");
  EXPECT_NE(run_id_problem(""), "");
  EXPECT_NE(run_id_problem(std::string(kMaxRunIdLength + 1, 'x')), "");
  for (const char* bad : {"a@b", "a b", "a*", "a?", "a/b", "a[1]", "t\x01"})
    EXPECT_NE(run_id_problem(bad), "") << bad;
  const std::string a = new_run_id(), b = new_run_id();
  EXPECT_EQ(run_id_problem(a), "") << a;
  EXPECT_NE(a, b);
  EXPECT_EQ(run_partition("x1"), "vantage-x1");
}

TEST(RunId, AnnouncedNamesComeApartAtTheLastAt) {
  EXPECT_EQ(announced_participant_name("agent/r1", "run-7"), "agent/r1@run-7");
  const ParticipantName robot =
      split_participant_name(announced_participant_name("agent/odd@id", "run-7"));
  EXPECT_EQ(robot.name, "agent/odd@id");
  EXPECT_EQ(robot.run_id, "run-7");
  const ParticipantName foreign = split_participant_name("injector");
  EXPECT_EQ(foreign.name, "injector");
  EXPECT_EQ(foreign.run_id, "");
}

TEST(RunId, StartKeysOrderStartsAndReadBackAsWritten) {
  const StartKey key{1766380000123456789u, 4711};
  EXPECT_EQ(to_string(key), "1766380000123456789.4711");
  EXPECT_EQ(parse_start_key(to_string(key)), key);
  EXPECT_LT((StartKey{5, 9}), (StartKey{6, 1}));  // the time first, then the pid
  EXPECT_LT((StartKey{5, 1}), (StartKey{5, 2}));
  for (const char* bad :
       {"", "12", "12.", ".3", "12.3.4", "12.3x", "-1.2", "x.2", "99999999999999999999.1"})
    EXPECT_FALSE(parse_start_key(bad)) << bad;
  EXPECT_GT(start_key_now().ns, 0u);
}

TEST(RunReport, TheLauncherReadsWhatTheProcessesWrite) {
  const std::string line = app::rejected_report_line(175, "49 bad id, 126 unknown id");
  EXPECT_EQ(line, "175 samples rejected during the run: 49 bad id, 126 unknown id");
  EXPECT_EQ(app::rejected_in_report_line(line), 175u);
  EXPECT_EQ(app::rejected_in_report_line("[agent r1] warning: " + line), 175u);
  EXPECT_EQ(app::rejected_in_report_line("[world] warning: robot 'r2' lost at step 3"),
            std::nullopt);
  EXPECT_EQ(app::rejected_in_report_line(" samples rejected during the run: 3 bad id"),
            std::nullopt);
  EXPECT_EQ(app::rejected_in_report_line("k12 samples rejected during the run: 3 bad id"),
            std::nullopt);
}

TEST(Summary, NamesEachLostRobotWithTheStepItWasLostAt) {
  const Scenario s = three_robots();
  const std::vector<RecordLine> record = cli::simulate(s);
  ASSERT_GT(record.size(), 12u);
  EXPECT_TRUE(cli::lost_robots(s, record).empty());
  // Died after applying its turn rate of step 10: lost at step 11 (its next clock).
  auto lost = cli::lost_robots(s, drop_robot(record, "r2", 10, true));
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].id, "r2");
  EXPECT_EQ(lost[0].step, 11);
  // Died during step 10, before applying one: lost at step 10.
  lost = cli::lost_robots(s, drop_robot(drop_robot(record, "r2", 10, false), "r3", 4, true));
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_EQ(lost[0].id, "r2");
  EXPECT_EQ(lost[0].step, 10);
  EXPECT_EQ(lost[1].id, "r3");
  EXPECT_EQ(lost[1].step, 5);
  // In no line at all: never took part.
  lost = cli::lost_robots(s, drop_robot(record, "r1", -1, true));
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].step, 0);
}

TEST(Summary, TakesTheStepTheWorldLogged) {
  const std::string line = world::robot_lost_message("r2", 33);
  EXPECT_EQ(line, "robot 'r2' lost at step 33");
  const auto read = world::robot_lost_in_log_line("[world] warning: " + line);
  ASSERT_TRUE(read);
  EXPECT_EQ(read->id, "r2");
  EXPECT_EQ(read->step, 33);
  EXPECT_FALSE(
      world::robot_lost_in_log_line("[world] warning: planner lost at step 3: robots ..."));
  EXPECT_FALSE(world::robot_lost_in_log_line("robot 'r2' lost at step "));
  EXPECT_FALSE(world::robot_lost_in_log_line("robot '' lost at step 4"));
  // In real time a robot's samples can stop arriving steps before the world drops it: the
  // record alone says step 11, the world's log line says 33, and the summary follows the world.
  const Scenario s = three_robots();
  const std::vector<RecordLine> record = drop_robot(cli::simulate(s), "r2", 10, true);
  auto lost = cli::lost_robots(s, record, {{"r2", 33}});
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].step, 33);
  lost = cli::lost_robots(s, record, {{"r1", 4}});  // r1 is in the last line: it was not lost
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].id, "r2");
  EXPECT_EQ(lost[0].step, 11);
}

TEST(Summary, CountsTheBearingsFusedLate) {
  std::vector<RecordLine> record = cli::simulate(three_robots());
  EXPECT_EQ(cli::late_bearings(record), 0u);
  ASSERT_GE(record[3].observations.size(), 2u);
  record[3].observations[0].taken_at = 2;
  record[3].observations[1].taken_at = 2;
  EXPECT_EQ(cli::late_bearings(record), 2u);
}

TEST(DomainLock, OneHolderAtATime) {
  const std::string dir = fresh_dir("lock");
  std::optional<cli::DomainLock> first = cli::DomainLock::try_lock(7, dir);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->path(), dir + "/vantage-domain-7.lock");
  EXPECT_FALSE(cli::DomainLock::try_lock(7, dir))
      << "a second open file description must not get the flock";
  EXPECT_TRUE(cli::DomainLock::try_lock(8, dir));
  first.reset();
  EXPECT_TRUE(cli::DomainLock::try_lock(7, dir)) << "released with its descriptor";
  EXPECT_THROW((void)cli::DomainLock::try_lock(7, dir + "/missing"), std::runtime_error);
}

TEST(DomainLock, SearchTriesTwentyToFiftyNineFirstThenEveryDomainOnce) {
  for (unsigned seed : {0u, 13u, 39u, 40u, 12345u}) {
    const std::vector<int> order = cli::domain_search_order(seed);
    ASSERT_EQ(order.size(), static_cast<std::size_t>(kMaxDomainId + 1));
    EXPECT_EQ(order.front(), 20 + static_cast<int>(seed % 40));
    for (std::size_t i = 0; i < 40; ++i) EXPECT_TRUE(order[i] >= 20 && order[i] < 60) << order[i];
    EXPECT_EQ(std::set<int>(order.begin(), order.end()).size(), order.size());
  }
}

TEST(DomainLock, ABoundDiscoveryPortMakesTheDomainTaken) {
  // A domain nobody here uses: the benchmarks take 200..215, the tests 60..187.
  const int domain = 229;
  if (cli::domain_in_use(domain))
    GTEST_SKIP() << "domain " << domain << " is in use on this machine";
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(cli::metatraffic_unicast_port(domain, 5)));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  EXPECT_TRUE(cli::domain_in_use(domain)) << "participant id 5's discovery port is bound";
  ::close(fd);
  EXPECT_FALSE(cli::domain_in_use(domain));
}

TEST(DomainLock, AFreeDomainIsOneNobodyElseHolds) {
  const std::string dir = fresh_dir("free");
  const unsigned seed = 3;
  std::optional<cli::DomainLock> first = cli::lock_free_domain(seed, dir);
  ASSERT_TRUE(first);
  std::optional<cli::DomainLock> second = cli::lock_free_domain(seed, dir);
  ASSERT_TRUE(second);
  EXPECT_NE(first->domain(), second->domain()) << "two launchers at once get two domains";
  EXPECT_FALSE(cli::domain_in_use(first->domain()));
}

TEST(OutputError, AFullDiskStopsTheRecordAtTheLineThatFailed) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  Scenario s = three_robots();
  const std::vector<RecordLine> record = cli::simulate(s);
  const std::string dir = fresh_dir("full");
  std::filesystem::create_symlink("/dev/full", dir + "/run.jsonl");
  world::RunWriter writer(s, dir);
  try {
    writer.append(record[0]);
    FAIL() << "no error writing to /dev/full";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), dir + "/run.jsonl");
    EXPECT_EQ(std::string(e.what()),
              "cannot write " + dir + "/run.jsonl: No space left on device (at line k=0)");
  }
  std::filesystem::create_symlink("/dev/full", dir + "/plot.svg");
  try {
    write_svg_plot(s, record, dir + "/plot.svg");
    FAIL() << "no error writing the plot to /dev/full";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + dir + "/plot.svg: No space left on device");
  }
}

TEST(OutputError, AnOutputDirectoryThatCannotBeMadeIsNamed) {
  const std::string dir = fresh_dir("blocked");
  { std::ofstream(dir + "/file") << "x"; }
  try {
    world::RunWriter writer(three_robots(), dir + "/file/out");
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), dir + "/file/out");
    EXPECT_NE(std::string(e.what()).find("cannot create the output directory"), std::string::npos)
        << e.what();
  }
}
