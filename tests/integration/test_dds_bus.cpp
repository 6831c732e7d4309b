// Integration tests of vantage_dds: conversion (no DDS), the profiles, and the Bus over
// real DDS participants on loopback. (Validation is the core's: tests/unit/test_validate.cpp.)
//
// Isolation: every test uses its own domain (VANTAGE_TEST_DOMAIN_BASE, default 60, plus a
// fixed per-test index) and a partition unique to this process, so concurrent runs of this
// executable (other build trees, ctest -j) never see each other's samples. PeerLost events
// of foreign participants are skipped by name.
//
// The executable has its own main(): `test_dds_bus --hold-bus DOMAIN PARTITION NAME` is the
// peer process of the kill -9 test, `test_dds_bus --load-profile FILE` loads a profile
// file without creating any participant.

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "sample_messages.hpp"
#include "vantage/cli/domain_lock.hpp"
#include "vantage/dds/bus.hpp"
#include "vantage/dds/convert.hpp"
#include "vantage/dds/fastdds_log.hpp"
#include "vantage/dds/qos.hpp"
#include "vantage/dds/static_discovery.hpp"
#include "vantage/protocol/validate.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
using namespace vantage;
using namespace vantage::dds;
using namespace vantage::test;
namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

constexpr double kPi = std::numbers::pi;
constexpr const char* g_self = "/proc/self/exe";

// ---------------------------------------------------------------------------- helpers

int domain_for(int index) {
  int base = 60;
  if (const char* env = std::getenv("VANTAGE_TEST_DOMAIN_BASE"); env != nullptr && *env != '\0') {
    base = std::atoi(env);
  }
  return (base + index) % (kMaxDomainId + 1);
}

std::string partition_for(const std::string& test) {
  return "vantage-test-" + std::to_string(::getpid()) + "-" + test;
}

std::string current_test_name() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

BusOptions bus_options(int index, const std::string& role) {
  BusOptions options;
  options.domain = domain_for(index);
  options.participant_name = role + "-" + std::to_string(::getpid());
  options.partition = partition_for(current_test_name());
  return options;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

std::string source_path(const std::string& relative) {
  return std::string(VANTAGE_SOURCE_DIR) + "/" + relative;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

#define EXPECT_BITS(a, b) \
  EXPECT_TRUE(same_bits((a), (b))) << #a " = " << (a) << ", " #b " = " << (b)

void expect_same(const Pose& a, const Pose& b) {
  EXPECT_BITS(a.x, b.x);
  EXPECT_BITS(a.y, b.y);
  EXPECT_BITS(a.phi, b.phi);
}

void expect_same(const RobotSpec& a, const RobotSpec& b) {
  EXPECT_EQ(a.id, b.id);
  expect_same(a.pose, b.pose);
  EXPECT_BITS(a.speed, b.speed);
  EXPECT_BITS(a.max_turn_rate, b.max_turn_rate);
  EXPECT_BITS(a.sensor.fov, b.sensor.fov);
  EXPECT_BITS(a.sensor.range, b.sensor.range);
  EXPECT_BITS(a.sensor.bearing_sigma, b.sensor.bearing_sigma);
}

void expect_same(const ObservationsMsg& a, const ObservationsMsg& b) {
  EXPECT_EQ(a.robot_id, b.robot_id);
  EXPECT_EQ(a.k, b.k);
  expect_same(a.pose, b.pose);
  ASSERT_EQ(a.bearings.size(), b.bearings.size());
  for (std::size_t i = 0; i < a.bearings.size(); ++i) {
    EXPECT_EQ(a.bearings[i].target_id, b.bearings[i].target_id);
    EXPECT_BITS(a.bearings[i].bearing, b.bearings[i].bearing);
  }
}

void expect_same(const PlanMsg& a, const PlanMsg& b) {
  EXPECT_EQ(a.robot_id, b.robot_id);
  EXPECT_EQ(a.k, b.k);
  ASSERT_EQ(a.plan.controls.size(), b.plan.controls.size());
  for (std::size_t i = 0; i < a.plan.controls.size(); ++i)
    EXPECT_BITS(a.plan.controls[i], b.plan.controls[i]);
  EXPECT_EQ(a.plan.step_multiplier, b.plan.step_multiplier);
  EXPECT_BITS(a.objective, b.objective);
  EXPECT_BITS(a.tiebreak, b.tiebreak);
  EXPECT_BITS(a.seconds, b.seconds);
  EXPECT_EQ(a.source, b.source);
  EXPECT_BITS(a.bound, b.bound);
}

void expect_same(const ProposalMsg& a, const ProposalMsg& b) {
  EXPECT_EQ(a.to_robot_id, b.to_robot_id);
  EXPECT_EQ(a.from_robot_id, b.from_robot_id);
  EXPECT_EQ(a.k, b.k);
  EXPECT_EQ(a.negotiators, b.negotiators);
  EXPECT_EQ(a.round, b.round);
  EXPECT_EQ(a.turn, b.turn);
  EXPECT_EQ(a.finished, b.finished);
  EXPECT_EQ(a.warm, b.warm);
  EXPECT_EQ(a.improvements, b.improvements);
  EXPECT_EQ(a.moves, b.moves);
  for (const auto& [x, y] : {std::pair{&a.alone, &b.alone}, {&a.current, &b.current}}) {
    ASSERT_EQ(x->size(), y->size());
    for (std::size_t r = 0; r < x->size(); ++r) {
      ASSERT_EQ((*x)[r].controls.size(), (*y)[r].controls.size());
      for (std::size_t i = 0; i < (*x)[r].controls.size(); ++i)
        EXPECT_BITS((*x)[r].controls[i], (*y)[r].controls[i]);
      EXPECT_EQ((*x)[r].step_multiplier, (*y)[r].step_multiplier);
    }
  }
  EXPECT_EQ(a.searched_at, b.searched_at);
  EXPECT_EQ(a.changed_at, b.changed_at);
}

void expect_same(const TargetsMsg& a, const TargetsMsg& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.k, b.k);
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    EXPECT_EQ(a.targets[i].id, b.targets[i].id);
    for (int r = 0; r < 2; ++r) {
      EXPECT_BITS(a.targets[i].estimate(r), b.targets[i].estimate(r));
      for (int c = 0; c < 2; ++c) {
        EXPECT_BITS(a.targets[i].information(r, c), b.targets[i].information(r, c));
      }
    }
  }
  EXPECT_EQ(a.fused, b.fused);
}

void expect_same(const ClockMsg& a, const ClockMsg& b) {
  EXPECT_EQ(a.k, b.k);
  EXPECT_EQ(a.finished, b.finished);
  EXPECT_EQ(a.live_robots, b.live_robots);
  EXPECT_EQ(a.planner_plans, b.planner_plans);
}

void expect_same(const TruthMsg& a, const TruthMsg& b) {
  EXPECT_EQ(a.target_id, b.target_id);
  EXPECT_BITS(a.position.x(), b.position.x());
  EXPECT_BITS(a.position.y(), b.position.y());
}

void expect_same(const DoneMsg& a, const DoneMsg& b) {
  EXPECT_EQ(a.robot_id, b.robot_id);
  EXPECT_EQ(a.k, b.k);
  EXPECT_BITS(a.omega, b.omega);
  expect_same(a.pose, b.pose);
  EXPECT_EQ(a.plan_source, b.plan_source);
  ASSERT_EQ(a.controls.size(), b.controls.size());
  for (std::size_t i = 0; i < a.controls.size(); ++i) EXPECT_BITS(a.controls[i], b.controls[i]);
}

/// The next message event, skipping PeerLost (foreign participants come and go).
std::optional<Event> next_message(Bus& bus, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  Event event;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left <= 0ms || !bus.wait(event, left)) return std::nullopt;
    if (!std::holds_alternative<PeerLost>(event)) return event;
  }
}

bool wait_for_peer_named(Bus& bus, const std::string& name, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    for (const std::string& peer : bus.peers()) {
      if (peer == name) return true;
    }
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

/// Waits for PeerLost{name}; returns the time it took, or nullopt on timeout.
std::optional<std::chrono::milliseconds> wait_for_peer_lost(Bus& bus, const std::string& name,
                                                            std::chrono::milliseconds timeout) {
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + timeout;
  Event event;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left <= 0ms || !bus.wait(event, left)) return std::nullopt;
    if (const auto* lost = std::get_if<PeerLost>(&event); lost && lost->participant_name == name) {
      return std::chrono::duration_cast<std::chrono::milliseconds>(
          std::chrono::steady_clock::now() - start);
    }
  }
}

bool writer_matched(fdds::DataWriter& writer, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  fdds::PublicationMatchedStatus status;
  while (std::chrono::steady_clock::now() < deadline) {
    if (writer.get_publication_matched_status(status) == ReturnCode::RETCODE_OK &&
        status.current_count >= 1) {
      return true;
    }
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

pid_t spawn_self(std::vector<std::string> args) {
  args.insert(args.begin(), g_self);
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, g_self, nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Keeps every log message (the Bus and Fast DDS's log thread call it, hence the lock).
class CapturingLog final : public LogSink {
 public:
  void write(LogLevel level, std::string_view message) override {
    std::lock_guard lock(mutex_);
    text_ += message;
    text_ += '\n';
    levels_.push_back(level);
  }
  [[nodiscard]] std::string text() const {
    std::lock_guard lock(mutex_);
    return text_;
  }
  [[nodiscard]] std::vector<LogLevel> levels() const {
    std::lock_guard lock(mutex_);
    return levels_;
  }

 private:
  mutable std::mutex mutex_;
  std::string text_;
  std::vector<LogLevel> levels_;
};

// ------------------------------------------------------------------ conversion (no DDS)

TEST(Convert, EveryTypeRoundTripsBitExact) {
  expect_same(from_idl(to_idl(sample_robot())), sample_robot());
  expect_same(from_idl(to_idl(sample_observations())), sample_observations());
  expect_same(from_idl(to_idl(sample_plan())), sample_plan());
  expect_same(from_idl(to_idl(sample_targets())), sample_targets());
  expect_same(from_idl(to_idl(sample_clock())), sample_clock());
  expect_same(from_idl(to_idl(sample_truth())), sample_truth());
  expect_same(from_idl(to_idl(sample_done())), sample_done());
}

TEST(Convert, IdlFieldsCarryTheCoreValues) {
  const vantage_msgs::Observations obs = to_idl(sample_observations());
  EXPECT_EQ(obs.robot_id(), "r1");
  EXPECT_EQ(obs.k(), 3);
  ASSERT_EQ(obs.bearings().size(), 3U);
  EXPECT_EQ(obs.bearings()[1].target_id(), "t2");
  EXPECT_BITS(obs.bearings()[1].bearing(), -kPi);

  const vantage_msgs::Targets targets = to_idl(sample_targets());
  ASSERT_EQ(targets.beliefs().size(), 2U);
  EXPECT_BITS(targets.beliefs()[0].info_xx(), 1.0);
  EXPECT_BITS(targets.beliefs()[0].info_xy(), 1.4142135623730951);
  EXPECT_BITS(targets.beliefs()[0].info_yy(), 4.0);

  const vantage_msgs::Clock clock = to_idl(sample_clock());
  EXPECT_EQ(clock.live_robots(), (std::vector<std::string>{"r1", "r2"}));
  EXPECT_FALSE(clock.planner_plans());

  // The plan sources keep their wire values (docs/protocol.md): other implementations
  // compare the enumerators.
  EXPECT_EQ(to_idl(sample_plan()).source(), vantage_msgs::PLAN_SOURCE_AGENT);
  const vantage_msgs::Done done = to_idl(sample_done());
  EXPECT_EQ(done.plan_source(), vantage_msgs::PLAN_SOURCE_HELD);
  ASSERT_EQ(done.controls().size(), 3U);
  EXPECT_BITS(done.controls()[1], -0.0);
  PlanMsg planner_plan = sample_plan();
  planner_plan.source = PlanSource::planner;
  EXPECT_EQ(to_idl(planner_plan).source(), vantage_msgs::PLAN_SOURCE_PLANNER);

  const vantage_msgs::RobotDescription robot = to_idl(sample_robot());
  EXPECT_BITS(robot.sensor().bearing_sigma(), 0.05);
  EXPECT_BITS(robot.pose().phi(), kAlmostPi);
}

TEST(Convert, InformationIsRebuiltSymmetric) {
  vantage_msgs::Targets sample;
  sample.source("r3");
  vantage_msgs::TargetBelief belief;
  belief.id("t1");
  belief.info_xx(2.0);
  belief.info_xy(-0.5);
  belief.info_yy(3.0);
  sample.beliefs().push_back(belief);
  const TargetsMsg msg = from_idl(sample);
  ASSERT_EQ(msg.targets.size(), 1U);
  EXPECT_BITS(msg.targets[0].information(0, 1), -0.5);
  EXPECT_BITS(msg.targets[0].information(1, 0), -0.5);
}

// ------------------------------------------------------------------------ Fast DDS log

TEST(FastDdsLog, EntriesGoThroughTheSinkAtTheLevelAsked) {
  CapturingLog info_log;
  ::testing::internal::CaptureStdout();
  {
    const FastDdsLogRoute route(info_log, LogLevel::info);
    EPROSIMA_LOG_WARNING(VANTAGE_TEST, "a routine warning");
    EPROSIMA_LOG_ERROR(VANTAGE_TEST, "an error\nover two lines");
  }  // consumed before the route goes
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "")
      << "Fast DDS's default consumer prints to stdout";
  EXPECT_EQ(info_log.text(), "Fast DDS VANTAGE_TEST: an error over two lines\n")
      << "at info, Fast DDS's warnings (routine) are not built; errors are, one line each";
  EXPECT_EQ(info_log.levels(), std::vector<LogLevel>{LogLevel::error});

  CapturingLog debug_log;
  {
    const FastDdsLogRoute route(debug_log, LogLevel::debug);
    EPROSIMA_LOG_WARNING(VANTAGE_TEST, "a routine warning");
  }
  EXPECT_EQ(debug_log.text(), "Fast DDS VANTAGE_TEST: a routine warning\n");
  EXPECT_EQ(debug_log.levels(), std::vector<LogLevel>{LogLevel::debug});
}

// ------------------------------------------------------------------------ profiles

TEST(Profiles, BuiltinProfileIsLocalhostXml) {
  const std::string file = read_text(source_path("deploy/profiles/localhost.xml"));
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(std::string(builtin_profile_xml()), file)
      << "the embedded profile must be the bytes of deploy/profiles/localhost.xml";
}

TEST(Profiles, DefaultParticipantIsLocalhostOnly) {
  const fdds::DomainParticipantQos qos = participant_qos(BusOptions{}, "probe");
  EXPECT_NO_THROW(check_localhost_only(qos));
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1U);
  const auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      qos.transport().user_transports.front());
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_FALSE(builtin.initialPeersList.empty());
  EXPECT_EQ(builtin.discovery_config.leaseDuration, eprosima::fastrtps::Duration_t(1, 0));
  EXPECT_EQ(builtin.discovery_config.leaseDuration_announcementperiod,
            eprosima::fastrtps::Duration_t(0, 250000000));
  EXPECT_EQ(qos.name().to_string(), "probe");
}

TEST(Profiles, LocalhostCheckRefusesTheFastDdsDefaults) {
  EXPECT_THROW(check_localhost_only(fdds::PARTICIPANT_QOS_DEFAULT), std::runtime_error);
  fdds::DomainParticipantQos qos = participant_qos(BusOptions{}, "probe");
  auto wide = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  qos.transport().user_transports.push_back(wide);  // no whitelist: every interface
  EXPECT_THROW(check_localhost_only(qos), std::runtime_error);
}

std::string topic_section(const std::string& xml) {
  const auto begin = xml.find("BEGIN TOPIC PROFILES");
  const auto end = xml.find("END TOPIC PROFILES");
  if (begin == std::string::npos || end == std::string::npos || end < begin) return {};
  return xml.substr(begin, end - begin);
}

TEST(Profiles, MultihostProfileHasTheSameTopicQos) {
  const std::string local = topic_section(read_text(source_path("deploy/profiles/localhost.xml")));
  const std::string multi =
      topic_section(read_text(source_path("deploy/profiles/udp-multihost.xml")));
  ASSERT_FALSE(local.empty());
  EXPECT_EQ(local, multi);
  for (Topic topic : kAllTopics) {
    EXPECT_NE(local.find('"' + writer_profile(topic) + '"'), std::string::npos) << to_string(topic);
    EXPECT_NE(local.find('"' + reader_profile(topic) + '"'), std::string::npos) << to_string(topic);
  }
}

TEST(Profiles, MultihostProfileLoads) {
  // In a child process (one profile source per process), without creating a participant:
  // a multi-host participant would send multicast off the machine.
  const pid_t pid =
      spawn_self({"--load-profile", source_path("deploy/profiles/udp-multihost.xml")});
  ASSERT_GT(pid, 0);
  EXPECT_EQ(wait_exit(pid), 0);
}

TEST(Profiles, TopicQosComesFromTheProfiles) {
  // A raw participant's publisher/subscriber read the QoS back from the loaded profiles.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  BusOptions options = bus_options(0, "qos-raw");
  fdds::DomainParticipant* participant = factory->create_participant(
      options.domain, participant_qos(options, options.participant_name));
  ASSERT_NE(participant, nullptr);
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(publisher, nullptr);
  ASSERT_NE(subscriber, nullptr);
  for (Topic topic : kAllTopics) {
    const fdds::DataWriterQos w = writer_qos(*publisher, topic);
    const fdds::DataReaderQos r = reader_qos(*subscriber, topic);
    EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS) << to_string(topic);
    EXPECT_EQ(r.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS) << to_string(topic);
    // Fast repair of lost packets (deploy/profiles/localhost.xml, "Reliability timing").
    EXPECT_EQ(w.reliable_writer_qos().times.heartbeatPeriod,
              eprosima::fastrtps::Duration_t(0, 10000000));
    EXPECT_EQ(w.reliable_writer_qos().times.nackResponseDelay,
              eprosima::fastrtps::Duration_t(0, 0));
    EXPECT_EQ(r.reliable_reader_qos().times.heartbeatResponseDelay,
              eprosima::fastrtps::Duration_t(0, 0));
    EXPECT_EQ(r.reliable_reader_qos().times.initialAcknackDelay,
              eprosima::fastrtps::Duration_t(0, 5000000));
    EXPECT_EQ(w.resource_limits().max_instances, 0) << to_string(topic);
    EXPECT_EQ(w.durability().kind, r.durability().kind) << to_string(topic);
    // Every topic is transient-local: a sample written before a reader matched (a late
    // process, discovery still running) must still reach it, or lockstep would stall.
    EXPECT_EQ(w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS) << to_string(topic);
    if (topic == Topic::done || topic == Topic::plan) {
      EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS) << to_string(topic);
      EXPECT_EQ(w.history().depth, 64) << to_string(topic);
      EXPECT_EQ(r.history().depth, 64) << to_string(topic);
    }
    // A bounded history: memory does not grow with the mission; a planner restarted mid-run
    // starts from the agents' fused state and needs only the samples since
    // (docs/protocol.md, "Planner failover"). Writer payloads are allocated at their size.
    if (topic == Topic::observations) {
      EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
      EXPECT_EQ(r.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
      EXPECT_EQ(w.history().depth, 256);
      EXPECT_EQ(r.history().depth, 256);
      EXPECT_EQ(w.resource_limits().max_samples_per_instance, 256);
      EXPECT_EQ(r.resource_limits().max_samples_per_instance, 256);
      EXPECT_EQ(w.endpoint().history_memory_policy,
                eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE);
    }
  }
  EXPECT_EQ(participant->delete_contained_entities(), ReturnCode::RETCODE_OK);
  EXPECT_EQ(factory->delete_participant(participant), ReturnCode::RETCODE_OK);
}

TEST(Profiles, ProfileFileAndEnvironment) {
  const std::string localhost = source_path("deploy/profiles/localhost.xml");
  {
    BusOptions options = bus_options(1, "file");
    options.profile_file = localhost;
    Bus bus(options);
    EXPECT_EQ(bus.profile_source(), localhost);
  }
  {
    // The library reads no environment variable (docs/architecture.md): the processes pass
    // VANTAGE_DDS_PROFILE in as profile_file (common/runner), a Bus without one is built-in.
    ASSERT_EQ(::setenv("VANTAGE_DDS_PROFILE", "/nonexistent/profile.xml", 1), 0);
    Bus bus(bus_options(1, "env"));
    ::unsetenv("VANTAGE_DDS_PROFILE");
    EXPECT_EQ(bus.profile_source(), "built-in deploy/profiles/localhost.xml");
  }
  {
    Bus bus(bus_options(1, "builtin"));
    EXPECT_EQ(bus.profile_source(), "built-in deploy/profiles/localhost.xml");
  }
  BusOptions missing = bus_options(1, "missing");
  missing.profile_file = "/nonexistent/vantage-profile.xml";
  try {
    Bus bus(missing);
    ADD_FAILURE() << "a missing profile file must throw";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/vantage-profile.xml"), std::string::npos)
        << error.what();
  }
  // A different profile set in the same process is refused (Fast DDS would keep the first).
  const std::string other = ::testing::TempDir() + "vantage-other-profile.xml";
  {
    std::ofstream out(other);
    out << read_text(localhost) << "<!-- changed -->\n";
  }
  BusOptions different = bus_options(1, "different");
  different.profile_file = other;
  EXPECT_THROW(Bus bus(different), std::runtime_error);
  std::remove(other.c_str());
}

TEST(Profiles, DomainOutOfRangeThrows) {
  BusOptions options;
  options.domain = kMaxDomainId + 1;
  EXPECT_THROW(Bus bus(options), std::runtime_error);
  options.domain = -1;
  EXPECT_THROW(Bus bus(options), std::runtime_error);
}

// ----------------------------------------------------------------------------- bus

TEST(BusTest, EveryMessageTypeRoundTripsBitExact) {
  BusOptions sender_options = bus_options(2, "sender");
  sender_options.publications.assign(kAllTopics.begin(), kAllTopics.end());
  BusOptions receiver_options = bus_options(2, "receiver");
  receiver_options.subscriptions.assign(kAllTopics.begin(), kAllTopics.end());
  // The proposal topics are per recipient robot: their own test below.
  std::erase(sender_options.publications, Topic::proposal);
  std::erase(receiver_options.subscriptions, Topic::proposal);
  Bus sender(sender_options);
  Bus receiver(receiver_options);
  for (Topic topic : kAllTopics) {
    if (topic == Topic::proposal) continue;
    ASSERT_TRUE(sender.wait_for_readers(topic, 1, 10s)) << to_string(topic);
    ASSERT_TRUE(receiver.wait_for_writers(topic, 1, 10s)) << to_string(topic);
    EXPECT_EQ(sender.matched_readers(topic), 1U);
    EXPECT_EQ(receiver.matched_writers(topic), 1U);
  }
  EXPECT_TRUE(wait_for_peer_named(receiver, sender.participant_name(), 5s));

  sender.publish(sample_robot());
  sender.publish(sample_observations());
  sender.publish(sample_plan());
  sender.publish(sample_targets());
  sender.publish(sample_clock());
  sender.publish(sample_truth());
  sender.publish(sample_done());

  std::optional<RobotSpec> robot;
  std::optional<ObservationsMsg> observations;
  std::optional<PlanMsg> plan;
  std::optional<TargetsMsg> targets;
  std::optional<ClockMsg> clock;
  std::optional<TruthMsg> truth;
  std::optional<DoneMsg> done;
  for (int i = 0; i < 7; ++i) {
    const auto event = next_message(receiver, 5s);
    ASSERT_TRUE(event) << "only " << i << " of 7 messages arrived";
    std::visit(
        [&](const auto& msg) {
          using T = std::decay_t<decltype(msg)>;
          if constexpr (std::is_same_v<T, RobotSpec>) robot = msg;
          if constexpr (std::is_same_v<T, ObservationsMsg>) observations = msg;
          if constexpr (std::is_same_v<T, PlanMsg>) plan = msg;
          if constexpr (std::is_same_v<T, TargetsMsg>) targets = msg;
          if constexpr (std::is_same_v<T, ClockMsg>) clock = msg;
          if constexpr (std::is_same_v<T, TruthMsg>) truth = msg;
          if constexpr (std::is_same_v<T, DoneMsg>) done = msg;
        },
        *event);
  }
  ASSERT_TRUE(robot && observations && plan && targets && clock && truth && done);
  expect_same(*robot, sample_robot());
  expect_same(*observations, sample_observations());
  expect_same(*plan, sample_plan());
  expect_same(*targets, sample_targets());
  expect_same(*clock, sample_clock());
  expect_same(*truth, sample_truth());
  expect_same(*done, sample_done());
  EXPECT_FALSE(next_message(receiver, 200ms)) << "one sample each";
  EXPECT_EQ(receiver.rejects().total(), 0U);
}

TEST(BusTest, AProposalReachesItsRecipientOnly) {
  // Coordinated mode hands the negotiation from robot to robot: on the recipient's own topic
  // (vantage/proposal/<robot>) in every layout, so a turn costs one sample to one reader.
  for (TopicLayout layout : {TopicLayout::shared, TopicLayout::per_robot}) {
    auto agent = [&](const std::string& robot) {
      BusOptions o = bus_options(
          2, "agent-" + robot + (layout == TopicLayout::shared ? "-shared" : "-per-robot"));
      o.partition += layout == TopicLayout::shared ? "-shared" : "-per-robot";
      o.topic_layout = layout;
      o.known_robot_ids = {"r1", "r2", "r3"};
      o.own_robot_id = robot;
      o.publications = {Topic::proposal};
      o.subscriptions = {Topic::proposal};
      return o;
    };
    Bus r1(agent("r1"));
    Bus r2(agent("r2"));
    Bus r3(agent("r3"));
    ASSERT_TRUE(r1.wait_for_readers(Topic::proposal, 2, 10s)) << "r1 writes r2's and r3's topics";
    ASSERT_TRUE(r2.wait_for_writers(Topic::proposal, 2, 10s)) << "r1 and r3 write r2's topic";
    ASSERT_TRUE(r3.wait_for_writers(Topic::proposal, 2, 10s));
    r1.publish(sample_proposal());  // to r2
    const auto event = next_message(r2, 5s);
    ASSERT_TRUE(event);
    const auto* got = std::get_if<ProposalMsg>(&*event);
    ASSERT_NE(got, nullptr);
    expect_same(*got, sample_proposal());
    EXPECT_FALSE(next_message(r3, 300ms)) << "r3 is not its recipient";
    EXPECT_FALSE(next_message(r2, 100ms)) << "one sample";
    ProposalMsg to_self = sample_proposal();
    to_self.to_robot_id = "r1";
    to_self.from_robot_id = "r2";
    EXPECT_THROW(r1.publish(to_self), std::invalid_argument)
        << "r1 has no writer of its own proposal topic";
    EXPECT_EQ(r2.rejects().total() + r3.rejects().total(), 0U);
  }
}

TEST(BusTest, ObservationsArriveCompleteAndInOrder) {
  BusOptions sender_options = bus_options(3, "sender");
  BusOptions receiver_options = bus_options(3, "receiver");
  receiver_options.subscriptions = {Topic::observations};
  Bus sender(sender_options);
  Bus receiver(receiver_options);
  ASSERT_TRUE(sender.wait_for_readers(Topic::observations, 1, 10s));

  // Many robots (instances: more than Fast DDS's default limit of 10), many steps, and one
  // large sample at the sequence limit (fragmented on the wire).
  constexpr int kRobots = 16;
  constexpr int kSteps = 20;
  for (int k = 0; k < kSteps; ++k) {
    for (int r = 0; r < kRobots; ++r) {
      ObservationsMsg msg{.robot_id = numbered("r", r),
                          .k = k,
                          .pose = Pose{double(r), double(k), 0.25},
                          .bearings = {}};
      msg.bearings.push_back({"t1", 0.001 * k});
      sender.publish(msg);
    }
  }
  ObservationsMsg big{.robot_id = "big", .k = kSteps, .pose = Pose{}, .bearings = {}};
  for (std::size_t i = 0; i < kMaxSequenceLength; ++i) {
    big.bearings.push_back(
        {numbered("target-", static_cast<long long>(i)), -kPi + 1e-3 * double(i)});
  }
  sender.publish(big);

  std::vector<int> next_k(kRobots, 0);
  bool got_big = false;
  for (int i = 0; i < kRobots * kSteps + 1; ++i) {
    const auto event = next_message(receiver, 10s);
    ASSERT_TRUE(event) << "only " << i << " samples arrived";
    const auto* msg = std::get_if<ObservationsMsg>(&*event);
    ASSERT_NE(msg, nullptr);
    if (msg->robot_id == "big") {
      expect_same(*msg, big);
      got_big = true;
      continue;
    }
    const int r = std::stoi(msg->robot_id.substr(1));
    EXPECT_EQ(msg->k, next_k[static_cast<std::size_t>(r)]) << msg->robot_id;
    next_k[static_cast<std::size_t>(r)] = msg->k + 1;
  }
  EXPECT_TRUE(got_big);
  for (int k : next_k) EXPECT_EQ(k, kSteps);
}

TEST(BusTest, MalformedSamplesAreRejectedCountedAndNeverDelivered) {
  CapturingLog captured;
  BusOptions receiver_options = bus_options(4, "receiver");
  receiver_options.logger = Logger(captured);
  receiver_options.subscriptions = {Topic::observations, Topic::truth};
  receiver_options.known_robot_ids = {"r1", "r2"};
  receiver_options.known_target_ids = {"t1", "t2"};
  Bus receiver(receiver_options);

  // A raw participant writing the generated types directly, bypassing Bus::publish's checks.
  BusOptions raw_options = bus_options(4, "raw-writer");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(
      raw_options.domain, participant_qos(raw_options, raw_options.participant_name));
  ASSERT_NE(participant, nullptr);
  fdds::TypeSupport obs_type = make_type_support(Topic::observations);
  fdds::TypeSupport truth_type = make_type_support(Topic::truth);
  ASSERT_EQ(obs_type.register_type(participant), ReturnCode::RETCODE_OK);
  ASSERT_EQ(truth_type.register_type(participant), ReturnCode::RETCODE_OK);
  fdds::Topic* obs_topic = participant->create_topic(
      topic_name(Topic::observations), obs_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Topic* truth_topic = participant->create_topic(
      topic_name(Topic::truth), truth_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(obs_topic, nullptr);
  ASSERT_NE(truth_topic, nullptr);
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  publisher_qos.partition().push_back(raw_options.partition.c_str());
  fdds::Publisher* publisher = participant->create_publisher(publisher_qos);
  ASSERT_NE(publisher, nullptr);
  fdds::DataWriter* obs_writer =
      publisher->create_datawriter(obs_topic, writer_qos(*publisher, Topic::observations));
  fdds::DataWriter* truth_writer =
      publisher->create_datawriter(truth_topic, writer_qos(*publisher, Topic::truth));
  ASSERT_NE(obs_writer, nullptr);
  ASSERT_NE(truth_writer, nullptr);
  ASSERT_TRUE(receiver.wait_for_writers(Topic::observations, 1, 10s));
  ASSERT_TRUE(receiver.wait_for_writers(Topic::truth, 1, 10s));
  // Volatile: the writer side must have matched too, or the samples are not for this reader.
  ASSERT_TRUE(writer_matched(*obs_writer, 10s));
  ASSERT_TRUE(writer_matched(*truth_writer, 10s));
  ASSERT_TRUE(wait_for_peer_named(receiver, raw_options.participant_name, 5s));

  auto observation = [](const std::string& robot, int k, const std::string& target,
                        double bearing) {
    ObservationsMsg msg{
        .robot_id = robot, .k = k, .pose = Pose{1.0, 2.0, 0.5}, .bearings = {{target, bearing}}};
    return to_idl(msg);
  };
  auto bad_nan = observation("r1", 1, "t1", std::numeric_limits<double>::quiet_NaN());
  auto bad_robot = observation("intruder", 1, "t1", 0.1);
  auto bad_target = observation("r2", 1, "t9", 0.1);
  auto bad_id = observation(std::string(65, 'x'), 1, "t1", 0.1);
  auto bad_k = observation("r2", -4, "t1", 0.1);
  auto good = observation("r2", 7, "t2", 0.25);
  ASSERT_TRUE(obs_writer->write(&bad_nan));
  ASSERT_TRUE(obs_writer->write(&bad_robot));
  ASSERT_TRUE(obs_writer->write(&bad_target));
  ASSERT_TRUE(obs_writer->write(&bad_id));
  ASSERT_TRUE(obs_writer->write(&bad_k));
  ASSERT_TRUE(obs_writer->write(&good));
  vantage_msgs::Truth bad_truth;
  bad_truth.target_id("t1");
  bad_truth.x(std::numeric_limits<double>::infinity());
  ASSERT_TRUE(truth_writer->write(&bad_truth));

  // The valid sample is delivered (same writer, reliable: in order, so every bad one before
  // it has been handled), and nothing else.
  const auto event = next_message(receiver, 5s);
  if (!event) FAIL() << "the valid sample never arrived; log:\n" << captured.text();
  const auto* delivered = std::get_if<ObservationsMsg>(&*event);
  ASSERT_NE(delivered, nullptr);
  EXPECT_EQ(delivered->robot_id, "r2");
  EXPECT_EQ(delivered->k, 7);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (receiver.rejects().count(Topic::truth) == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_FALSE(next_message(receiver, 300ms)) << "a rejected sample was delivered";
  const std::string log = captured.text();

  const RejectCounters rejects = receiver.rejects();
  EXPECT_EQ(rejects.count(Topic::observations, RejectReason::non_finite), 1U);
  EXPECT_EQ(rejects.count(Topic::observations, RejectReason::unknown_id), 2U);
  EXPECT_EQ(rejects.count(Topic::observations, RejectReason::bad_id), 1U);
  EXPECT_EQ(rejects.count(Topic::observations, RejectReason::negative_step), 1U);
  EXPECT_EQ(rejects.count(Topic::observations), 5U);
  EXPECT_EQ(rejects.count(Topic::truth, RejectReason::non_finite), 1U);
  EXPECT_EQ(rejects.total(), 6U);

  EXPECT_NE(log.find("rejected observations sample from r1: non-finite bearing to target 't1'"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("rejected observations sample from intruder: unknown robot id 'intruder'"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("rejected observations sample from r2: unknown target id 't9'"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("rejected truth sample from participant '" + raw_options.participant_name +
                     "': non-finite truth x"),
            std::string::npos)
      << log;

  EXPECT_EQ(participant->delete_contained_entities(), ReturnCode::RETCODE_OK);
  EXPECT_EQ(factory->delete_participant(participant), ReturnCode::RETCODE_OK);
}

TEST(BusTest, PublishRefusesInvalidMessages) {
  Bus bus(bus_options(5, "publisher"));
  auto obs = sample_observations();
  obs.bearings[0].bearing = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(bus.publish(obs), std::invalid_argument);
  auto robot = sample_robot();
  robot.sensor.bearing_sigma = 0.0;
  EXPECT_THROW(bus.publish(robot), std::invalid_argument);
  EXPECT_THROW(bus.publish(ClockMsg{.k = -1, .finished = false, .live_robots = {}}),
               std::invalid_argument);
  EXPECT_NO_THROW(bus.publish(sample_clock()));
}

TEST(BusTest, LateJoinerGetsTransientLocalState) {
  BusOptions world_options = bus_options(6, "world");
  Bus world(world_options);
  world.publish(sample_robot());
  world.publish(ClockMsg{.k = 1, .finished = false, .live_robots = {"r1"}});
  world.publish(
      ClockMsg{.k = 2,
               .finished = false,
               .live_robots = {"r1"}});  // keep-last 1: the late joiner sees the latest only
  world.publish(sample_truth());
  TruthMsg other = sample_truth();
  other.target_id = "t1";
  world.publish(other);

  BusOptions late_options = bus_options(6, "late");
  late_options.subscriptions = {Topic::robot_description, Topic::clock, Topic::truth};
  Bus late(late_options);
  std::optional<RobotSpec> robot;
  std::vector<ClockMsg> clocks;
  std::vector<TruthMsg> truths;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while ((!robot || clocks.empty() || truths.size() < 2) &&
         std::chrono::steady_clock::now() < deadline) {
    const auto event = next_message(late, 500ms);
    if (!event) continue;
    if (const auto* r = std::get_if<RobotSpec>(&*event)) robot = *r;
    if (const auto* c = std::get_if<ClockMsg>(&*event)) clocks.push_back(*c);
    if (const auto* t = std::get_if<TruthMsg>(&*event)) truths.push_back(*t);
  }
  ASSERT_TRUE(robot);
  expect_same(*robot, sample_robot());
  ASSERT_EQ(clocks.size(), 1U);
  EXPECT_EQ(clocks[0].k, 2);
  EXPECT_EQ(truths.size(), 2U) << "one instance per target";
}

TEST(BusTest, PeerLostWhenTheOtherParticipantIsDestroyed) {
  Bus watcher(bus_options(7, "watcher"));
  auto other = std::make_unique<Bus>(bus_options(7, "leaving"));
  const std::string name = other->participant_name();
  ASSERT_TRUE(wait_for_peer_named(watcher, name, 10s));
  EXPECT_TRUE(watcher.wait_for_peers(1, 1s));
  other.reset();
  const auto took = wait_for_peer_lost(watcher, name, 5s);
  ASSERT_TRUE(took) << "no PeerLost for " << name;
  std::cout << "PeerLost after clean shutdown: " << took->count() << " ms\n";
  for (const std::string& peer : watcher.peers()) EXPECT_NE(peer, name);
}

TEST(BusTest, PeerLostWhenTheOtherProcessIsKilled) {
  const BusOptions options = bus_options(8, "watcher");
  Bus watcher(options);
  const std::string name = numbered("killed-", ::getpid());
  const pid_t pid =
      spawn_self({"--hold-bus", std::to_string(options.domain), options.partition, name});
  ASSERT_GT(pid, 0);
  const bool seen = wait_for_peer_named(watcher, name, 15s);
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  ASSERT_TRUE(seen) << "the helper process never appeared";
  const auto took = wait_for_peer_lost(watcher, name, 5s);
  ASSERT_TRUE(took) << "no PeerLost for the killed process";
  std::cout << "PeerLost after SIGKILL: " << took->count() << " ms\n";
  EXPECT_LT(took->count(), 3000) << "the 1 s lease should drop it in about 1 s";
}

// ------------------------------------------------------------------------- run ids

/// Options of a Bus of run `run` (a run id unique to this test process), named `name`.
BusOptions run_bus(int index, const std::string& run, const std::string& name) {
  BusOptions options;
  options.domain = domain_for(index);
  options.participant_name = name;
  options.run_id = "t" + std::to_string(::getpid()) + "-" + run;
  return options;
}

TEST(BusRunId, SamplesAndPeersStayWithinTheRun) {
  Bus world(run_bus(9, "x", "world"));
  Bus agent(run_bus(9, "x", "agent/r1"));
  Bus other(run_bus(9, "y", "agent/r1"));
  EXPECT_EQ(world.participant_name(), "world@t" + std::to_string(::getpid()) + "-x");
  for (Bus* bus : {&agent, &other}) bus->subscribe(Topic::clock);
  ASSERT_TRUE(world.wait_for_peer("agent/r1", 10s));
  world.publish(ClockMsg{.k = 3, .finished = false, .live_robots = {"r1"}});
  const auto got = next_message(agent, 10s);
  ASSERT_TRUE(got && std::holds_alternative<ClockMsg>(*got))
      << "the run's own agent gets the clock";
  EXPECT_EQ(std::get<ClockMsg>(*got).k, 3);
  // The other run's agent gets nothing (the clock is transient-local: it would get it
  // whenever it matched) and matches nothing: the partitions differ.
  EXPECT_FALSE(next_message(other, 1s)) << "a clock crossed into another run";
  EXPECT_EQ(other.matched_writers(Topic::clock), 0U);
  EXPECT_EQ(world.peers(), std::vector<std::string>{"agent/r1"})
      << "one agent/r1 of our run, by its name alone";
  EXPECT_FALSE(other.has_peer("world"));
}

/// Polls `done` every 10 ms up to `timeout`.
template <class Done>
bool eventually(Done done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

TEST(BusRunId, PeerLostOnlyForTheRunAndForTheFirstOfAName) {
  Bus watcher(run_bus(10, "x", "agent/r1"));
  BusOptions everyone_options = run_bus(10, "x", "everyone");
  everyone_options.run_id.clear();  // no run: sees every participant by its announced name
  Bus everyone(everyone_options);
  auto foreign = std::make_unique<Bus>(run_bus(10, "y", "world"));
  // The world the run counts on is the first the watcher saw; a second one comes later.
  auto world = std::make_unique<Bus>(run_bus(10, "x", "world"));
  ASSERT_TRUE(watcher.wait_for_peer("world", 10s));
  const std::uint64_t first_incarnation = world->incarnation();
  auto second_world = std::make_unique<Bus>(run_bus(10, "x", "world"));
  auto marker = std::make_unique<Bus>(run_bus(10, "x", "marker"));
  const std::string foreign_name = foreign->participant_name();
  ASSERT_TRUE(watcher.wait_for_peer("marker", 10s));
  ASSERT_TRUE(watcher.wait_for_peers(3, 10s)) << "world, world, marker";
  ASSERT_TRUE(everyone.wait_for_peer(foreign_name, 10s));
  auto worlds = [&] {
    const auto peers = watcher.peers();
    return std::count(peers.begin(), peers.end(), "world");
  };
  EXPECT_EQ(worlds(), 2);
  EXPECT_TRUE(watcher.has_peer("world", first_incarnation));
  // Gone in this order, each noticed before the next goes: the other run's world, the second
  // world of ours (a process refusing to start, say), the marker. The first PeerLost the
  // watcher gets must be the marker's: neither of the two before it is a loss of the run's.
  foreign.reset();
  ASSERT_TRUE(eventually([&] { return !everyone.has_peer(foreign_name); }, 10s));
  const std::uint64_t second_incarnation = second_world->incarnation();
  second_world.reset();
  ASSERT_TRUE(eventually([&] { return worlds() == 1; }, 10s));
  EXPECT_FALSE(watcher.has_peer("world", second_incarnation));
  marker.reset();
  Event event;
  ASSERT_TRUE(watcher.wait(event, 5s)) << "no PeerLost at all";
  ASSERT_TRUE(std::holds_alternative<PeerLost>(event));
  EXPECT_EQ(std::get<PeerLost>(event).participant_name, "marker");
  EXPECT_TRUE(watcher.has_peer("world")) << "the run's world is still there";
  // A world started again while the first is there: the first leaving is the run's loss,
  // though another of its name remains (a process restarted at once), with its incarnation.
  auto restarted = std::make_unique<Bus>(run_bus(10, "x", "world"));
  ASSERT_TRUE(eventually([&] { return worlds() == 2; }, 10s));
  world.reset();
  ASSERT_TRUE(watcher.wait(event, 5s)) << "no PeerLost for the first world of the run";
  ASSERT_TRUE(std::holds_alternative<PeerLost>(event));
  const PeerLost lost = std::get<PeerLost>(event);
  EXPECT_EQ(lost.participant_name, "world");
  EXPECT_EQ(lost.incarnation, first_incarnation);
  EXPECT_EQ(lost.remaining, 1);
  restarted.reset();
  ASSERT_TRUE(wait_for_peer_lost(watcher, "world", 5s))
      << "no PeerLost for the last world of the run";
}

TEST(BusRunId, ABadRunIdIsRefused) {
  BusOptions options = run_bus(11, "x", "world");
  options.run_id = "a@b";
  EXPECT_THROW(Bus bus(options), std::runtime_error);
}

// ------------------------------------------------------- static endpoint discovery

/// The participants of a run of robots r1 and r2 as the processes have them
/// (common/runner/src/dds_runner.cpp): world, planner, agents.
std::vector<RunParticipant> two_robot_run() {
  using T = Topic;
  const std::vector<T> agent_pubs{T::robot_description, T::observations, T::plan, T::targets,
                                  T::done};
  const std::vector<T> agent_subs{T::clock, T::truth, T::plan, T::observations, T::targets};
  return {{"world",
           "",
           {T::clock, T::truth},
           {T::robot_description, T::observations, T::plan, T::targets, T::done}},
          {"planner", "", {T::plan, T::targets}, {T::clock, T::observations}},
          {"agent/r1", "r1", agent_pubs, agent_subs},
          {"agent/r2", "r2", agent_pubs, agent_subs}};
}

/// The topics of that run: every topic but the proposals of coordinated mode.
constexpr std::size_t kTwoRobotRunTopics = kTopicCount - 1;

BusOptions static_bus(int index, const std::string& run, const std::string& name) {
  BusOptions options = run_bus(index, run, name);
  options.endpoint_discovery = EndpointDiscovery::static_table;
  options.run_participants = two_robot_run();
  options.known_robot_ids = {"r1", "r2"};
  for (const RunParticipant& member : options.run_participants)
    if (member.name == name) {
      options.own_robot_id = member.own_robot_id;
      options.publications = member.publications;
      options.subscriptions = member.subscriptions;
    }
  return options;
}

TEST(StaticDiscovery, EveryEndpointHasOneIdWhoeverHasIt) {
  for (TopicLayout layout : {TopicLayout::shared, TopicLayout::per_robot}) {
    BusOptions options = static_bus(12, "x", "world");
    options.topic_layout = layout;
    const std::vector<StaticParticipant> table = static_endpoint_table(options);
    ASSERT_EQ(table.size(), 4U);
    EXPECT_EQ(table[2].announced_name, "agent/r1@" + options.run_id);
    std::map<std::int16_t, std::tuple<Topic, std::string, EndpointKind>> described;
    for (const StaticParticipant& participant : table) {
      std::set<std::int16_t> own;
      for (const StaticEndpoint& endpoint : participant.endpoints) {
        EXPECT_GE(endpoint.user_id, 1);
        EXPECT_TRUE(own.insert(endpoint.user_id).second)
            << participant.announced_name << " has id " << endpoint.user_id << " twice";
        const auto what = std::make_tuple(endpoint.topic, endpoint.sender, endpoint.kind);
        const auto [it, first] = described.emplace(endpoint.user_id, what);
        EXPECT_TRUE(first || it->second == what)
            << "id " << endpoint.user_id << " names two endpoints";
      }
    }
    if (layout == TopicLayout::shared) {
      EXPECT_EQ(described.size(), 2 * kTwoRobotRunTopics);
      // The world's observations reader and the planner's are one description.
      EXPECT_EQ(table[0].user_id(Topic::observations, "", EndpointKind::reader),
                table[1].user_id(Topic::observations, "", EndpointKind::reader));
    } else {
      EXPECT_TRUE(table[2].user_id(Topic::observations, "r1", EndpointKind::writer));
      EXPECT_FALSE(table[2].user_id(Topic::observations, "r2", EndpointKind::writer))
          << "r1 writes only its own";
      EXPECT_TRUE(table[2].user_id(Topic::observations, "r2", EndpointKind::reader));
      EXPECT_FALSE(table[2].user_id(Topic::plan, "r2", EndpointKind::reader))
          << "r1 reads only its own plans";
    }
  }
  EXPECT_THROW((void)static_user_id(Topic::plan, "r9", EndpointKind::writer, {"r1"},
                                    TopicLayout::per_robot, "x"),
               std::invalid_argument);
  // Runs get ranges of their own (Fast DDS matches by id alone): two run ids, no shared id.
  std::set<std::int16_t> run_a, run_b;
  for (const StaticParticipant& participant : static_endpoint_table(static_bus(12, "a", "world")))
    for (const StaticEndpoint& endpoint : participant.endpoints) run_a.insert(endpoint.user_id);
  for (const StaticParticipant& participant : static_endpoint_table(static_bus(12, "b", "world")))
    for (const StaticEndpoint& endpoint : participant.endpoints) run_b.insert(endpoint.user_id);
  ASSERT_EQ(run_a.size(), 2 * kTwoRobotRunTopics);
  EXPECT_EQ(*run_a.rbegin() - *run_a.begin() + 1, static_cast<int>(2 * kTwoRobotRunTopics))
      << "one contiguous range (the proposal topic, last, is not used)";
  EXPECT_TRUE(*run_a.rbegin() < *run_b.begin() || *run_b.rbegin() < *run_a.begin())
      << "runs a and b share ids (a 1 in 2340 hash coincidence would need other run ids here)";
}

TEST(StaticDiscovery, TheXmlDescribesEachEndpointOnceWithItsQos) {
  const BusOptions options = static_bus(12, "x", "world");
  (void)participant_qos(options, "probe");  // loads the profiles
  const std::string xml =
      static_edp_xml(static_endpoint_table(options), "part&<x>", static_endpoint_qos);
  std::size_t endpoints = 0;
  for (std::size_t at = xml.find("<userId>"); at != std::string::npos;
       at = xml.find("<userId>", at + 1))
    ++endpoints;
  EXPECT_EQ(endpoints, 2 * kTwoRobotRunTopics)
      << "every topic is written and read by someone in this run";
  EXPECT_NE(xml.find("<topicName>vantage/clock</topicName>\n      "
                     "<topicDataType>vantage_msgs::Clock</topicDataType>\n"
                     "      <topicKind>NO_KEY</topicKind>"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<partitionQos>part&amp;&lt;x&gt;</partitionQos>"), std::string::npos)
      << "escaped";
  EXPECT_NE(xml.find("<durabilityQos>TRANSIENT_LOCAL_DURABILITY_QOS</durabilityQos>"),
            std::string::npos);
  EXPECT_EQ(static_table_fingerprint(xml), static_table_fingerprint(xml));
  EXPECT_NE(static_table_fingerprint(xml), static_table_fingerprint(xml + " "));
}

/// The first clock that reaches `bus` within `timeout` (skipping other samples).
std::optional<ClockMsg> next_clock(Bus& bus, std::chrono::milliseconds timeout) {
  std::optional<Event> got;
  while ((got = next_message(bus, timeout)) && !std::holds_alternative<ClockMsg>(*got)) {
  }
  if (!got) return std::nullopt;
  return std::get<ClockMsg>(*got);
}

/// Both worlds publish a clock: the agent gets its own world's (k = 3) and nothing else.
void expect_only_its_own_clock(Bus& world, Bus& agent, Bus& other_world) {
  other_world.publish(ClockMsg{.k = 7, .finished = false, .live_robots = {"r1"}});
  world.publish(ClockMsg{.k = 3, .finished = false, .live_robots = {"r1"}});
  const std::optional<ClockMsg> clock = next_clock(agent, 5s);
  ASSERT_TRUE(clock) << "the run's own agent gets the clock";
  EXPECT_EQ(clock->k, 3);
  EXPECT_FALSE(next_message(agent, 1s)) << "the other run's clock crossed into this run";
}

TEST(StaticDiscovery, BusesOfTheRunExchangeSamplesAndOtherRunsDoNotMatch) {
  Bus world(static_bus(12, "x", "world"));
  Bus agent(static_bus(12, "x", "agent/r1"));
  Bus other_world(static_bus(12, "y", "world"));
  ASSERT_TRUE(world.wait_for_peer("agent/r1", 10s));
  ASSERT_TRUE(agent.wait_for_writers(Topic::clock, 1, 10s)) << "matched with its world";
  expect_only_its_own_clock(world, agent, other_world);
  EXPECT_EQ(agent.matched_writers(Topic::clock), 1U) << "runs x and y have id ranges of their own";
  EXPECT_EQ(world.discovery_problem(), "");
  EXPECT_EQ(agent.discovery_problem(), "");
}

TEST(StaticDiscovery, IsRefusedWithTheSharedMemoryTransport) {
  // Fast DDS 2.9's static endpoint discovery crashes over shared memory (16 robots, every
  // run): the Bus refuses the combination by name; dynamic discovery over it still works.
  std::string xml = read_text(source_path("deploy/profiles/localhost.xml"));
  const std::string udp_begin = "<transport_descriptor>", udp_end = "</transport_descriptor>";
  const std::size_t from = xml.find(udp_begin), to = xml.find(udp_end);
  ASSERT_NE(from, std::string::npos);
  xml.replace(
      from, to + udp_end.size() - from,
      "<transport_descriptor><transport_id>vantage_udpv4_loopback</transport_id><type>SHM</type>"
      "</transport_descriptor>");
  const std::string path =
      testing::TempDir() + "vantage-shm-" + std::to_string(::getpid()) + ".xml";
  {
    std::ofstream out(path);
    out << xml;
  }
  BusOptions options = static_bus(12, "x", "world");
  options.profile_file = path;
  try {
    Bus bus(options);
    ADD_FAILURE() << "static discovery over shared memory was not refused";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("shared-memory transport"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("--discovery dynamic"), std::string::npos)
        << error.what();
  }
  BusOptions dynamic = bus_options(12, "shm-dynamic");
  dynamic.profile_file = path;
  EXPECT_NO_THROW(Bus bus(dynamic));
  std::remove(path.c_str());
}

TEST(StaticDiscovery, ARunSharingTheIdsOfAnotherStillGetsNoneOfItsSamples) {
  // A run id whose ids coincide with run x's (the hash picks one of 2340 ranges): its
  // endpoints match run x's across the partitions, and the Bus drops their samples.
  const BusOptions x = static_bus(14, "x", "world");
  auto first_id = [](const BusOptions& options) {
    return static_user_id(Topic::clock, "", EndpointKind::writer, options.known_robot_ids,
                          options.topic_layout, options.run_id);
  };
  std::string twin;
  for (int i = 0; twin.empty() && i < 100000; ++i) {
    const std::string candidate = "twin" + std::to_string(i);
    if (first_id(static_bus(14, candidate, "world")) == first_id(x)) twin = candidate;
  }
  ASSERT_FALSE(twin.empty()) << "no run id sharing run x's ids";
  Bus world(x);
  Bus agent(static_bus(14, "x", "agent/r1"));
  Bus other_world(static_bus(14, twin, "world"));
  ASSERT_TRUE(agent.wait_for_writers(Topic::clock, 2, 10s))
      << "its world and the twin run's, matched by id";
  expect_only_its_own_clock(world, agent, other_world);
}

TEST(StaticDiscovery, AnEndpointOutsideTheTableIsRefused) {
  BusOptions options = static_bus(13, "x", "planner");
  try {
    Bus planner(options);
    planner.publish(ClockMsg{
        .k = 1, .finished = false, .live_robots = {"r1"}});  // the world's topic, not the planner's
    FAIL() << "publishing outside the table went through";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what())
                  .find("gives 'planner@" + options.run_id + "' no writer of that topic"),
              std::string::npos)
        << error.what();
  }
  options.participant_name = "viewer";
  try {
    Bus viewer(options);
    FAIL() << "a participant outside the table was created";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what())
                  .find("'viewer@" + options.run_id + "' is not one of the run's participants"),
              std::string::npos)
        << error.what();
  }
}

TEST(StaticDiscovery, ARunMixingStaticAndDynamicIsReportedOnBothSides) {
  Bus world(static_bus(15, "x", "world"));
  BusOptions dynamic_options = static_bus(15, "x", "agent/r1");
  dynamic_options.endpoint_discovery = EndpointDiscovery::dynamic;
  Bus agent(dynamic_options);
  ASSERT_TRUE(eventually(
      [&] { return !world.discovery_problem().empty() && !agent.discovery_problem().empty(); },
      10s));
  EXPECT_NE(world.discovery_problem().find("participant 'agent/r1' of run '" + world.run_id() +
                                           "' uses dynamic endpoint discovery"),
            std::string::npos)
      << world.discovery_problem();
  EXPECT_NE(agent.discovery_problem().find("participant 'world' of run '" + world.run_id() +
                                           "' uses static endpoint discovery"),
            std::string::npos)
      << agent.discovery_problem();
}

TEST(StaticDiscovery, TheSettingChoosesAndSecurityStaysDynamic) {
  // The setting is the entry point's VANTAGE_DDS_DISCOVERY (common/runner reads it).
  EXPECT_EQ(process_endpoint_discovery(false, "", ""), EndpointDiscovery::dynamic);
  EXPECT_EQ(process_endpoint_discovery(false, "", "static"), EndpointDiscovery::static_table);
  EXPECT_EQ(process_endpoint_discovery(false, "dynamic", "static"), EndpointDiscovery::dynamic);
  EXPECT_THROW((void)process_endpoint_discovery(true, "", "static"), std::invalid_argument);
  try {
    (void)process_endpoint_discovery(false, "", "statik");
    ADD_FAILURE() << "a bad value was taken";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what())
                  .find("VANTAGE_DDS_DISCOVERY: expected static or dynamic, got 'statik'"),
              std::string::npos)
        << error.what();
  }
}

/// Whether this process can bind UDP 127.0.0.1:port (without SO_REUSEADDR).
bool bindable(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  ::close(fd);
  return ok;
}

TEST(BusPorts, AParticipantBindsThePortsTheLauncherProbes) {
  const int domain = domain_for(11);
  if (vantage::cli::domain_in_use(domain))
    GTEST_SKIP() << "domain " << domain << " is in use on this machine";
  {
    Bus bus(run_bus(11, "ports", "world"));
    EXPECT_TRUE(vantage::cli::domain_in_use(domain));
    // Its participant id is this process's count of participants so far (each process of a
    // run has one, so 0 there); whichever it is, both of its ports follow the RTPS mapping.
    int id = -1;
    for (int p = 0; p < vantage::cli::kParticipantIdsPerDomain && id < 0; ++p)
      if (!bindable(vantage::cli::metatraffic_unicast_port(domain, p))) id = p;
    ASSERT_GE(id, 0) << "no discovery port of participant ids 0..31 is bound";
    EXPECT_FALSE(bindable(vantage::cli::user_unicast_port(domain, id))) << "participant id " << id;
  }
  EXPECT_FALSE(vantage::cli::domain_in_use(domain))
      << "a participant that is gone frees its domain";
}

// -------------------------------------------------------------------- helper modes

int hold_bus(int domain, const std::string& partition, const std::string& name) {
  BusOptions options;
  options.domain = domain;
  options.partition = partition;
  options.participant_name = name;
  Bus bus(options);
  std::this_thread::sleep_for(30s);  // the test kills us long before
  return 0;
}

int load_profile(const std::string& file) {
  ProfileSource source{false, file, file};
  load_profiles(source);
  fdds::DomainParticipantQos qos;
  if (fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
          kParticipantProfile, qos) != ReturnCode::RETCODE_OK) {
    return 2;
  }
  return qos.transport().use_builtin_transports ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  // Tests choose their profiles themselves.
  ::unsetenv("VANTAGE_DDS_PROFILE");
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "--hold-bus" && argc == 5) return hold_bus(std::atoi(argv[2]), argv[3], argv[4]);
    if (mode == "--load-profile" && argc == 3) return load_profile(argv[2]);
  } catch (const std::exception& error) {
    std::cerr << mode << ": " << error.what() << "\n";
    return 1;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
