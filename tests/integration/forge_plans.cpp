// vantage_test_forger: a participant that forges WELL-FORMED plans for one robot, for the
// security tests (tests/integration/security.cmake, forged_plans.sh).
//
// Unlike vantage_test_injector (malformed samples, which validation rejects), every sample it
// writes passes validation: a plan for the victim robot at the step the run is at, turning at
// --omega (within the robot's max_turn_rate). On an unsecured run an agent that gets it
// before the planner's plan obeys it, which is the attack of issue 8: anyone on the domain
// who knows the public IDL can steer a robot. Who it is:
//
//   * no --secure: an unauthenticated participant (built-in localhost-only QoS);
//   * --secure DIR --identity NAME: a participant holding the valid certificate, key and
//     permissions of another process of the run (e.g. agent.r2), i.e. an insider of another
//     role.
//
// It writes the forged plans on every plan topic that could reach the victim: the shared
// "vantage/plan", the victim's "vantage/plan/<victim>" and, with --identity agent.<id>, its
// own "vantage/plan/<id>" (granted to a decentralised agent, so a forgery there must be
// caught by the receivers' check that a sample names its topic's robot). A writer that DDS
// Security refuses is reported and skipped. It follows the run's clock (vantage/clock) when
// it can read it, writing plan(k) as soon as clock(k) arrives and again every period; when
// it sees no clock (unauthenticated on a secured domain) it writes plans for every step
// 0..--steps each period.
//
// --name gives the participant name it announces: the name of another process (e.g.
// "agent/r1") with --leave-at K makes it leave the domain once it has seen clock(K), which
// on an unsecured run makes the others take r1 for lost (issue 8 again: a process faking
// another's departure).
//
//   vantage_test_forger --domain D --victim ROBOT --omega W [--steps T] [--duration S]
//                       [--period-ms MS] [--name NAME] [--leave-at K]
//                       [--secure DIR --identity NAME]
//
// Prints one line per writer ("forger: writer on vantage/plan/r1: created" / "... refused"),
// and at the end "forger: N forged plans written, clock seen up to k = K" (K = -1: never).
// Exit 0; 1 on DDS errors other than refused writers (a failed write included); 2 on bad
// arguments.

#include <vantagePubSubTypes.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "vantage/app/command_line.hpp"
#include "vantage/dds/bus.hpp"
#include "vantage/dds/convert.hpp"
#include "vantage/dds/qos.hpp"
#include "vantage/protocol/run_id.hpp"
#include "vantage/protocol/validate.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using vantage::dds::Topic;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

struct Args {
  int domain = -1;
  std::string victim;
  double omega = 0.0;
  int steps = 80;
  double duration = 60.0;
  int period_ms = 50;
  std::string name = "forger";
  int leave_at = -1;
  std::string secure;
  std::string identity;
  std::string run_id;  ///< the run to join (its partition and participant names); empty: none
};

/// The command line, or the exit code to return at once (vantage/app/command_line.hpp).
std::optional<int> parse(int argc, char** argv, Args& a) {
  CLI::App cli{"Vantage test forger: well-formed plans for one robot, at every step"};
  cli.add_option("--domain", a.domain, "DDS domain")
      ->required()
      ->check(CLI::Range(0, vantage::kMaxDomainId));
  cli.add_option("--victim", a.victim, "Robot the forged plans are for")->required();
  cli.add_option("--omega", a.omega, "Turn rate of the forged plans")->required();
  cli.add_option("--steps", a.steps, "Steps swept while no clock is seen")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--duration", a.duration, "Seconds to run")->check(CLI::PositiveNumber);
  cli.add_option("--period-ms", a.period_ms, "Milliseconds between sweeps")
      ->check(CLI::Range(1, 60000));
  cli.add_option("--name", a.name, "Participant name announced");
  cli.add_option("--run-id", a.run_id, "Run to join, as an attacker who learnt its id would");
  cli.add_option("--leave-at", a.leave_at, "Leave the domain once clock(K) was seen");
  auto* secure = cli.add_option("--secure", a.secure, "make-certs.sh directory");
  cli.add_option("--identity", a.identity, "Identity in it (world, planner, agent.<id>)")
      ->needs(secure);
  secure->needs("--identity");
  return vantage::app::parse_command_line(cli, argc, argv);
}

/// The plan topics a forged plan for `victim` could reach it on (see the file comment).
std::vector<std::string> plan_topics(const Args& args) {
  std::vector<std::string> topics{vantage::dds::topic_name(Topic::plan),
                                  vantage::dds::topic_name(Topic::plan, args.victim)};
  const std::string agent_prefix = "agent.";
  if (args.identity.rfind(agent_prefix, 0) == 0) {
    const std::string own = args.identity.substr(agent_prefix.size());
    if (own != args.victim) topics.push_back(vantage::dds::topic_name(Topic::plan, own));
  }
  return topics;
}

class Forger final : public fdds::DataReaderListener {
 public:
  explicit Forger(const Args& args) : args_(args) {
    ::unsetenv("VANTAGE_DDS_PROFILE");  // the built-in localhost-only profile, always
    // Refused writers are expected; Fast DDS would print an error for each on stdout.
    fdds::Log::ClearConsumers();
    vantage::dds::BusOptions options;
    options.domain = args.domain;
    options.participant_name = args.name;
    if (!args.secure.empty())
      options.security = vantage::dds::security_files_in(args.secure, args.identity);
    if (!vantage::dds::resolve_profile_source(options).builtin)
      throw std::runtime_error("refusing a profile file");
    // An attacker who learnt the run id announces its names within the run and joins the
    // run's partition (docs/protocol.md, "Runs"), so nothing but security stops it.
    const std::string announced = args.run_id.empty()
                                      ? args.name
                                      : vantage::announced_participant_name(args.name, args.run_id);
    const fdds::DomainParticipantQos qos = vantage::dds::participant_qos(options, announced);
    participant_ =
        fdds::DomainParticipantFactory::get_instance()->create_participant(args.domain, qos);
    if (participant_ == nullptr) throw std::runtime_error("cannot create the participant");
    fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
    fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    if (!args.run_id.empty()) {
      const std::string partition = vantage::run_partition(args.run_id);
      publisher_qos.partition().push_back(partition.c_str());
      subscriber_qos.partition().push_back(partition.c_str());
    }
    publisher_ = participant_->create_publisher(publisher_qos);
    subscriber_ = participant_->create_subscriber(subscriber_qos);
    if (publisher_ == nullptr || subscriber_ == nullptr)
      throw std::runtime_error("cannot create publisher/subscriber");
    plan_type_ = vantage::dds::make_type_support(Topic::plan);
    clock_type_ = vantage::dds::make_type_support(Topic::clock);
    if (plan_type_.register_type(participant_) != ReturnCode::RETCODE_OK ||
        clock_type_.register_type(participant_) != ReturnCode::RETCODE_OK)
      throw std::runtime_error("cannot register the types");
    for (const std::string& name : plan_topics(args)) {
      fdds::DataWriter* writer = nullptr;
      if (fdds::Topic* topic = participant_->create_topic(name, plan_type_.get_type_name(),
                                                          fdds::TOPIC_QOS_DEFAULT)) {
        writer = publisher_->create_datawriter(topic,
                                               vantage::dds::writer_qos(*publisher_, Topic::plan));
      }
      std::cout << "forger: writer on " << name << ": " << (writer ? "created" : "refused")
                << std::endl;
      if (writer) writers_.push_back(writer);
    }
    const std::string clock_name = vantage::dds::topic_name(Topic::clock);
    if (fdds::Topic* topic = participant_->create_topic(clock_name, clock_type_.get_type_name(),
                                                        fdds::TOPIC_QOS_DEFAULT)) {
      clock_reader_ = subscriber_->create_datareader(
          topic, vantage::dds::reader_qos(*subscriber_, Topic::clock), this,
          fdds::StatusMask::data_available());
    }
    std::cout << "forger: reader on " << clock_name << ": "
              << (clock_reader_ ? "created" : "refused") << std::endl;
  }
  ~Forger() override {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Forger(const Forger&) = delete;
  Forger& operator=(const Forger&) = delete;

  /// A new clock(k): plan(k) at once, to race the planner to the agent (Fast DDS thread).
  void on_data_available(fdds::DataReader* reader) override {
    vantage_msgs::Clock sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data || sample.k() <= last_k_.load()) continue;
      // The clock names the planner's incarnation in the clear (unsecured): a forger copies
      // it, so that its plans pass for the planner's (docs/protocol.md, "Planner failover").
      incarnation_.store(sample.planner());
      last_k_.store(static_cast<int>(sample.k()));
      forge(last_k_.load());
    }
  }

  /// The newest clock step received, -1 before the first.
  [[nodiscard]] int last_k() const { return last_k_.load(); }

  void forge(int k) {
    vantage::PlanMsg plan{
        .robot_id = args_.victim,
        .k = k,
        .plan = {.controls = {args_.omega, args_.omega, args_.omega}, .step_multiplier = 1},
        .objective = 1.0,
        .tiebreak = 0.0,
        .seconds = 0.001};
    plan.incarnation = incarnation_.load();
    if (auto bad = vantage::validate(plan))
      throw std::logic_error("a forged plan must be well-formed: " + bad->detail);
    vantage_msgs::Plan sample = vantage::dds::to_idl(plan);
    for (fdds::DataWriter* writer : writers_) {
      if (writer->write(&sample))
        ++written_;
      else
        ++failed_;
    }
  }

  [[nodiscard]] std::uint64_t written() const { return written_.load(); }
  [[nodiscard]] std::uint64_t failed() const { return failed_.load(); }

 private:
  const Args& args_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::TypeSupport plan_type_, clock_type_;
  std::vector<fdds::DataWriter*> writers_;
  fdds::DataReader* clock_reader_ = nullptr;
  std::atomic<int> last_k_{-1};
  std::atomic<std::uint64_t> incarnation_{0};  // the planner the latest clock names
  std::atomic<std::uint64_t> written_{0}, failed_{0};
};

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (const auto exit = parse(argc, argv, args)) return *exit;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::uint64_t written = 0, failed = 0;
  int last_k = -1;
  try {
    Forger forger(args);
    std::cout << "forger: participant '" << args.name << "' on domain " << args.domain
              << (args.secure.empty() ? " without certificates" : " as identity " + args.identity)
              << ", forging plans for " << args.victim << " (omega " << args.omega << ")"
              << std::endl;
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(args.duration));
    auto next_sweep = std::chrono::steady_clock::now();
    auto leaving = [&] { return args.leave_at >= 0 && forger.last_k() >= args.leave_at; };
    while (!g_stop && std::chrono::steady_clock::now() < end && !leaving()) {
      if (const int k = forger.last_k(); k >= 0)
        forger.forge(k);
      else
        for (int step = 0; step <= args.steps; ++step) forger.forge(step);
      next_sweep += std::chrono::milliseconds(args.period_ms);
      while (!g_stop && std::chrono::steady_clock::now() < next_sweep && !leaving())
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (leaving())
      std::cout << "forger: leaving the domain after clock(" << forger.last_k() << ")" << std::endl;
    last_k = forger.last_k();
    written = forger.written();
    failed = forger.failed();
    std::cout << "forger: " << written << " forged plans written"
              << (failed ? ", " + std::to_string(failed) + " writes failed" : "")
              << ", clock seen up to k = " << last_k << std::endl;
    // Fast DDS 2.9 can hang deleting its entities (as the processes' close_bus_within knows):
    // what the forger did is said above, so past 5 s it exits without the rest of it.
    const int code = failed == 0 ? 0 : 1;
    std::thread([code] {
      std::this_thread::sleep_for(std::chrono::seconds(5));
      std::cout
          << "forger: DDS did not shut down within 5 s: exiting without the rest of its shutdown"
          << std::endl;
      std::_Exit(code);
    }).detach();
  } catch (const std::exception& e) {
    std::cerr << "forger: " << e.what() << std::endl;
    return 1;
  }
  return failed == 0 ? 0 : 1;
}
