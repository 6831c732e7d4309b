// DDS Security and the per-robot topic layout of vantage::dds::Bus (docs/protocol.md,
// "Security"): real participants on loopback, built-in localhost-only profile. Each test has
// its own domain, 219..225, used by no other test (VANTAGE_TEST_SECURITY_DOMAIN_BASE moves
// them), and its own partition. The certificates are made once for the suite by
// deploy/security/make-certs.sh (centralised, robots r1 and r2) in a temporary directory.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "disposal_filter.hpp"
#include "vantage/dds/bus.hpp"
#include "vantage/dds/convert.hpp"
#include "vantage/dds/qos.hpp"

#ifndef VANTAGE_SOURCE_DIR
#error "VANTAGE_SOURCE_DIR must name the source tree"
#endif

namespace {

using namespace std::chrono_literals;
using namespace vantage;
using namespace vantage::dds;
namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

int domain_for(int index) {
  int base = 219;
  if (const char* env = std::getenv("VANTAGE_TEST_SECURITY_DOMAIN_BASE");
      env != nullptr && *env != '\0') {
    base = std::atoi(env);
  }
  return (base + index) % (kMaxDomainId + 1);
}

std::string current_test_name() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

BusOptions bus_options(int index, const std::string& name) {
  BusOptions options;
  options.domain = domain_for(index);
  options.participant_name = name + "-" + std::to_string(::getpid());
  options.partition =
      "vantage-security-test-" + std::to_string(::getpid()) + "-" + current_test_name();
  options.known_robot_ids = {"r1", "r2"};
  options.known_target_ids = {"t1", "t2"};
  return options;
}

ObservationsMsg observations_of(const std::string& robot, int k) {
  return ObservationsMsg{
      .robot_id = robot, .k = k, .pose = Pose{1.0, 2.0, 0.5}, .bearings = {{"t1", 0.25}}};
}

/// The observations the Bus delivers within `timeout` (stops early once `count` arrived).
std::vector<ObservationsMsg> received_observations(Bus& bus, std::size_t count,
                                                   std::chrono::milliseconds timeout) {
  std::vector<ObservationsMsg> got;
  const auto end = std::chrono::steady_clock::now() + timeout;
  Event event;
  while (got.size() < count && std::chrono::steady_clock::now() < end) {
    if (!bus.wait(event, 50ms)) continue;
    if (const auto* obs = std::get_if<ObservationsMsg>(&event)) got.push_back(*obs);
  }
  return got;
}

class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Refused entities are part of these tests; Fast DDS would print each on stdout.
    fdds::Log::ClearConsumers();
    directory_ = new std::string((std::filesystem::temp_directory_path() /
                                  ("vantage-security-test-" + std::to_string(::getpid())))
                                     .string());
    const std::string command = std::string("bash ") + VANTAGE_SOURCE_DIR +
                                "/deploy/security/make-certs.sh --out " + *directory_ +
                                " r1 r2 >/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*directory_);
    delete directory_;
  }
  static const std::string& directory() { return *directory_; }

  static BusOptions secured(int index, const std::string& identity) {
    BusOptions options = bus_options(index, identity);
    options.security = security_files_in(directory(), identity);
    options.topic_layout = TopicLayout::per_robot;
    return options;
  }

 private:
  static inline std::string* directory_ = nullptr;
};

/// An RTPS message holding one DATA of the SPDP writer: with `disposal` an inline status info
/// that disposes, else a payload (PL_CDR_LE) with the participant GUID and, with `token`, an
/// identity token.
std::vector<std::uint8_t> spdp_message(bool token, bool disposal = false) {
  std::vector<std::uint8_t> m = {'R', 'T', 'P', 'S', 2, 3, 1, 15};
  for (int i = 0; i < 12; ++i) m.push_back(static_cast<std::uint8_t>(0xa0 + i));  // GUID prefix
  std::vector<std::uint8_t> body = {0, 0,    16, 0, 0, 1, 0, 0xc7, 0, 1,
                                    0, 0xc2, 0,  0, 0, 0, 1, 0,    0, 0};  // ids, writerSN 1
  if (disposal) {
    body.insert(body.end(), {0x71, 0, 4, 0, 0, 0, 0, 3, 1, 0, 0, 0});  // status info, sentinel
  } else {
    body.insert(body.end(), {0, 3, 0, 0});                               // PL_CDR_LE
    body.insert(body.end(), {0x50, 0, 16, 0});                           // PID_PARTICIPANT_GUID
    for (int i = 0; i < 16; ++i) body.push_back(0xa0);                   // (its value)
    if (token) body.insert(body.end(), {0x01, 0x10, 4, 0, 0, 0, 0, 0});  // PID_IDENTITY_TOKEN
    body.insert(body.end(), {1, 0, 0, 0});                               // PID_SENTINEL
  }
  const std::uint8_t flags = disposal ? 0x03 : 0x05;  // E and Q, or E and D
  m.insert(m.end(), {0x15, flags, static_cast<std::uint8_t>(body.size()), 0});
  m.insert(m.end(), body.begin(), body.end());
  return m;
}

TEST(TransportFilter, DropsAnnouncementsWithoutAnIdentityTokenOnly) {
  // docs/protocol.md, "Security": an impostor without certificates that copies a GUID must
  // never be the announcement Fast DDS creates its record of the GUID from.
  const auto unsecured = spdp_message(false);
  const auto secured = spdp_message(true);
  const auto disposal = spdp_message(false, true);
  EXPECT_TRUE(is_unsecured_announcement(unsecured.data(), unsecured.size()));
  EXPECT_FALSE(is_unsecured_announcement(secured.data(), secured.size()));
  EXPECT_FALSE(is_unsecured_announcement(disposal.data(), disposal.size()));
  auto protected_message = unsecured;
  protected_message[20] = 0x33;  // SRTPS_PREFIX: not an announcement in the clear
  EXPECT_FALSE(is_unsecured_announcement(protected_message.data(), protected_message.size()));
  EXPECT_FALSE(is_unsecured_announcement(unsecured.data(), 30));  // cut short: not parsed
  // The disposal is one of an authenticated participant only when its prefix is known.
  AuthenticatedPrefixes authenticated;
  EXPECT_FALSE(is_unprotected_disposal_of(disposal.data(), disposal.size(), authenticated));
  AuthenticatedPrefixes::Prefix prefix{};
  std::copy(disposal.begin() + 8, disposal.begin() + 20, prefix.begin());
  authenticated.add(prefix);
  EXPECT_TRUE(is_unprotected_disposal_of(disposal.data(), disposal.size(), authenticated));
  EXPECT_FALSE(is_unprotected_disposal_of(secured.data(), secured.size(), authenticated));
}

TEST(SecurityFilesTest, LayoutOfMakeCertsAndEnabled) {
  EXPECT_FALSE(SecurityFiles{}.enabled());
  const SecurityFiles files = security_files_in("certs", "agent.r1");
  EXPECT_TRUE(files.enabled());
  EXPECT_EQ(files.identity_ca, "certs/ca.pem");
  EXPECT_EQ(files.permissions_ca, "certs/ca.pem");
  EXPECT_EQ(files.identity_certificate, "certs/agent.r1.pem");
  EXPECT_EQ(files.private_key, "certs/agent.r1.key");
  EXPECT_EQ(files.governance, "certs/governance.p7s");
  EXPECT_EQ(files.permissions, "certs/agent.r1.permissions.p7s");
  EXPECT_EQ(topic_name(Topic::observations, "r1"), "vantage/observations/r1");
  EXPECT_EQ(topic_name(Topic::targets, ""), "vantage/targets");
  EXPECT_FALSE(has_sender_topics(Topic::clock));
  EXPECT_FALSE(has_sender_topics(Topic::truth));
  EXPECT_TRUE(has_sender_topics(Topic::targets));
}

TEST_F(Security, EveryMissingFileIsNamed) {
  const SecurityFiles complete = security_files_in(directory(), "world");
  EXPECT_TRUE(complete.validate().ok()) << complete.validate().message();
  const std::vector<std::pair<std::string SecurityFiles::*, std::string>> files = {
      {&SecurityFiles::identity_ca, "identity CA certificate"},
      {&SecurityFiles::identity_certificate, "identity certificate"},
      {&SecurityFiles::private_key, "private key"},
      {&SecurityFiles::permissions_ca, "permissions CA certificate"},
      {&SecurityFiles::governance, "governance document"},
      {&SecurityFiles::permissions, "permissions document"},
  };
  for (const auto& [member, what] : files) {
    BusOptions options = bus_options(0, "missing");
    options.security = complete;
    options.security.*member = directory() + "/nowhere.pem";
    try {
      Bus bus(options);
      ADD_FAILURE() << "a Bus started without its " << what;
    } catch (const std::runtime_error& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(what + " '" + directory() + "/nowhere.pem' does not exist"),
                std::string::npos)
          << message;
    }
    options.security.*member = "";
    EXPECT_THROW(Bus{options}, std::runtime_error) << what << " empty";
  }
}

TEST_F(Security, GuidPrefixIsDerivedFromTheIdentity) {
  // What lets a Bus tell which identity a discovered participant authenticated as.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  BusOptions options = bus_options(1, "agent.r1");
  options.security = security_files_in(directory(), "agent.r1");
  fdds::DomainParticipant* participant = factory->create_participant(
      options.domain, participant_qos(options, options.participant_name));
  ASSERT_NE(participant, nullptr);
  const auto prefix = participant->guid().guidPrefix;
  const auto own = authenticated_guid_prefix("agent.r1");
  const auto other = authenticated_guid_prefix("agent.r2");
  EXPECT_TRUE(std::equal(own.begin(), own.end(), prefix.value));
  EXPECT_FALSE(std::equal(other.begin(), other.end(), prefix.value));
  EXPECT_EQ(factory->delete_participant(participant), ReturnCode::RETCODE_OK);
}

TEST_F(Security, SecuredBusesExchangeAndAnUnsecuredOneGetsNothing) {
  BusOptions world_options = secured(2, "world");
  world_options.subscriptions = {Topic::observations};
  Bus world(world_options);
  BusOptions outsider_options = bus_options(2, "outsider");
  outsider_options.subscriptions = {Topic::observations};
  outsider_options.topic_layout = TopicLayout::per_robot;  // the topics the secured run uses
  Bus outsider(outsider_options);
  BusOptions agent_options = secured(2, "agent.r1");
  agent_options.own_robot_id = "r1";
  agent_options.publications = {Topic::observations};
  Bus agent(agent_options);

  for (int k = 0; k < 3; ++k) agent.publish(observations_of("r1", k));
  const auto got = received_observations(world, 3, 20s);
  ASSERT_EQ(got.size(), 3U);
  EXPECT_EQ(got.back().k, 2);
  // Transient-local: had the outsider matched at any time, it would have all three by now.
  EXPECT_TRUE(received_observations(outsider, 1, 1s).empty());
  EXPECT_EQ(outsider.matched_writers(Topic::observations), 0U);
}

TEST_F(Security, PermissionsRefuseWhatTheRoleMayNotWrite) {
  BusOptions options = secured(3, "agent.r1");
  options.own_robot_id = "r1";
  Bus agent(options);
  agent.publish(observations_of("r1", 0));  // its own topic: granted
  // Its own plan topic is granted (decentralised, and centralised for planner failover).
  agent.publish(PlanMsg{.robot_id = "r1",
                        .k = 0,
                        .plan = {.controls = {0.0}, .step_multiplier = 1},
                        .objective = 1.0,
                        .tiebreak = 0.0,
                        .seconds = 0.0});
  // The world's clock is not: DDS access control refuses the writer.
  try {
    agent.publish(
        ClockMsg{.k = 0, .finished = false, .live_robots = {"r1"}, .planner_plans = true});
    ADD_FAILURE() << "agent.r1 wrote a clock";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("vantage/clock (not granted"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(agent.publish(PlanMsg{.robot_id = "r2",
                                     .k = 0,
                                     .plan = {.controls = {0.0}, .step_multiplier = 1},
                                     .objective = 1.0,
                                     .tiebreak = 0.0,
                                     .seconds = 0.0}),
               std::invalid_argument);
  // Another robot's topic is refused by the Bus itself, before DDS.
  EXPECT_THROW(agent.publish(observations_of("r2", 0)), std::invalid_argument);
}

TEST(PerRobotLayout, ASampleNamingAnotherSenderThanItsTopicIsRejected) {
  // Plain per-robot layout (no security needed to test the receiving check): a raw writer
  // on r2's topic writes samples naming r1 and r2.
  BusOptions receiver_options = bus_options(4, "world");
  receiver_options.topic_layout = TopicLayout::per_robot;
  receiver_options.subscriptions = {Topic::observations};
  Bus receiver(receiver_options);

  BusOptions raw_options = bus_options(4, "raw");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(
      raw_options.domain, participant_qos(raw_options, raw_options.participant_name));
  ASSERT_NE(participant, nullptr);
  fdds::TypeSupport type = make_type_support(Topic::observations);
  ASSERT_EQ(type.register_type(participant), ReturnCode::RETCODE_OK);
  fdds::Topic* topic = participant->create_topic(topic_name(Topic::observations, "r2"),
                                                 type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  publisher_qos.partition().push_back(raw_options.partition.c_str());
  fdds::Publisher* publisher = participant->create_publisher(publisher_qos);
  ASSERT_NE(publisher, nullptr);
  fdds::DataWriter* writer =
      publisher->create_datawriter(topic, writer_qos(*publisher, Topic::observations));
  ASSERT_NE(writer, nullptr);
  auto spoofed = to_idl(observations_of("r1", 1));
  auto own = to_idl(observations_of("r2", 1));
  ASSERT_TRUE(writer->write(&spoofed));
  ASSERT_TRUE(writer->write(&own));  // transient-local: reaches the receiver once matched

  const auto got = received_observations(receiver, 1, 20s);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got.front().robot_id, "r2");
  // In order on one writer: the spoofed sample came (and was refused) first.
  EXPECT_EQ(receiver.rejects().count(Topic::observations, RejectReason::unexpected_sender), 1U);
  EXPECT_EQ(receiver.rejects().total(), 1U);
  EXPECT_EQ(participant->delete_contained_entities(), ReturnCode::RETCODE_OK);
  EXPECT_EQ(factory->delete_participant(participant), ReturnCode::RETCODE_OK);
}

TEST(PerRobotLayout, AnAgentWritesAndReadsOnlyItsOwnTopics) {
  BusOptions planner_options = bus_options(5, "planner");
  planner_options.topic_layout = TopicLayout::per_robot;
  planner_options.subscriptions = {Topic::observations};
  planner_options.publications = {Topic::plan, Topic::targets};
  Bus planner(planner_options);
  BusOptions agent_options = bus_options(5, "agent");
  agent_options.topic_layout = TopicLayout::per_robot;
  agent_options.own_robot_id = "r1";
  agent_options.subscriptions = {Topic::plan};
  agent_options.publications = {Topic::observations};
  Bus agent(agent_options);

  // The planner writes a plan topic per robot and reads every robot's observations; the
  // agent writes r1's observations and reads r1's plans only.
  ASSERT_TRUE(planner.wait_for_writers(Topic::observations, 1, 20s));
  ASSERT_TRUE(agent.wait_for_writers(Topic::plan, 1, 20s));
  planner.publish(PlanMsg{.robot_id = "r2",
                          .k = 0,
                          .plan = {.controls = {0.6}, .step_multiplier = 1},
                          .objective = 1.0,
                          .tiebreak = 0.0,
                          .seconds = 0.0});
  planner.publish(PlanMsg{.robot_id = "r1",
                          .k = 0,
                          .plan = {.controls = {0.0}, .step_multiplier = 1},
                          .objective = 1.0,
                          .tiebreak = 0.0,
                          .seconds = 0.0});
  agent.publish(observations_of("r1", 0));
  EXPECT_THROW(agent.publish(observations_of("r2", 0)), std::invalid_argument);
  EXPECT_THROW(planner.publish(PlanMsg{.robot_id = "r9",
                                       .k = 0,
                                       .plan = {.controls = {0.0}, .step_multiplier = 1},
                                       .objective = 1.0,
                                       .tiebreak = 0.0,
                                       .seconds = 0.0}),
               std::invalid_argument);

  Event event;
  std::vector<std::string> plans_for;
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (plans_for.empty() && std::chrono::steady_clock::now() < end) {
    if (agent.wait(event, 50ms))
      if (const auto* plan = std::get_if<PlanMsg>(&event)) plans_for.push_back(plan->robot_id);
  }
  while (agent.wait(event, 500ms))
    if (const auto* plan = std::get_if<PlanMsg>(&event)) plans_for.push_back(plan->robot_id);
  EXPECT_EQ(plans_for, std::vector<std::string>{"r1"});
  const auto got = received_observations(planner, 1, 20s);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got.front().robot_id, "r1");
  EXPECT_EQ(planner.rejects().total() + agent.rejects().total(), 0U);
}

TEST(PerRobotLayout, NeedsTheMissionsRobots) {
  BusOptions options = bus_options(6, "nobody");
  options.topic_layout = TopicLayout::per_robot;
  options.known_robot_ids.clear();
  EXPECT_THROW(Bus{options}, std::runtime_error);
  options.known_robot_ids = {"r1"};
  options.own_robot_id = "r7";
  EXPECT_THROW(Bus{options}, std::runtime_error);
}

}  // namespace
