// vantage_test_injector: a hostile participant for the robustness tests
// (tests/integration/robustness.cmake, bad_samples.sh).
//
// It joins a Vantage domain with the built-in LOCALHOST-ONLY participant QoS of vantage_dds
// (the same participant_qos() every Vantage process uses, checked with
// check_localhost_only()) and, until the duration is over or it gets SIGINT/SIGTERM,
// repeatedly writes BAD samples with the raw Fast DDS API (bypassing Bus::publish's
// checks) on the observations, plan and done topics:
//
//   * non-finite numbers: a NaN bearing, an infinite pose, a NaN omega, an infinite heading
//   * unknown ids: robot "intruder", target "t9"
//   * malformed ids: oversized robot ids (100 characters) and target ids (100 and 5000
//     characters), an id with a control character, an empty target id
//   * steps no run reaches: robot r1 at k = 100000 (future), k = -4 (negative)
//   * out of range and duplicates: |bearing| > pi, the same target twice in one sample
//   * an oversized bearing sequence (kMaxSequenceLength + 1 elements)
//   * with --samples long-keys or all: robot ids (the topics' KEY) of 256 and 5000
//     characters, longer than the 255 that Fast DDS 2.9's generated key buffer holds. The
//     writer side needs LenientKeyType below to send them at all; a receiver must still
//     reject them like any oversized id (Run.OversizedKeysRejected).
//
// Writers use the topics' own profiles (reliable, transient-local), so readers that join
// later also receive the samples written before they matched.
//
// It NEVER writes a well-formed sample of a mission robot at a step a run can be at: every
// sample below is either rejected by the receivers' validation (non-finite, bad id, unknown
// id, negative step, out of range, oversize, duplicate) or names k = 100000, a step no
// test scenario reaches (the tests run missions of at most a few hundred steps; the Ctrl-C
// test's long mission is interrupted after seconds). check_burst() verifies this at start.
// Spoofing valid data is not what these tests are about.
//
//   vantage_test_injector --domain D [--run-id ID] [--duration SECONDS] [--period-ms MS]
//                         [--name NAME] [--samples normal|long-keys|all]      (default: all)
//
// --run-id: write in that run's partition (vantage/protocol/run_id.hpp), as the run's own
// processes do; without it, in the default partition, which no Vantage process uses.
//
// Prints "injector: N samples written" on stdout at the end; exit 0, 1 on DDS errors,
// 2 on bad arguments.

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <vantagePubSubTypes.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "vantage/dds/bus.hpp"
#include "vantage/dds/convert.hpp"
#include "vantage/dds/qos.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/run_id.hpp"
#include "vantage/protocol/validate.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using vantage::dds::Topic;

/// The future step of the "r1 at k = 100000" samples.
constexpr int kFutureStep = 100000;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

struct Args {
  int domain = -1;
  double duration = 60.0;
  int period_ms = 200;
  std::string name = "injector";
  std::string run_id;
  std::string samples = "all";
};

[[noreturn]] void usage(const std::string& problem) {
  std::cerr << "vantage_test_injector: " << problem << "\n"
            << "usage: vantage_test_injector --domain D [--run-id ID] [--duration SECONDS] "
               "[--period-ms MS] "
               "[--name NAME] [--samples normal|long-keys|all]\n";
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(flag + ": missing value");
      return argv[++i];
    };
    try {
      if (flag == "--domain")
        a.domain = std::stoi(value());
      else if (flag == "--duration")
        a.duration = std::stod(value());
      else if (flag == "--period-ms")
        a.period_ms = std::stoi(value());
      else if (flag == "--name")
        a.name = value();
      else if (flag == "--run-id")
        a.run_id = value();
      else if (flag == "--samples")
        a.samples = value();
      else if (flag == "--help" || flag == "-h")
        usage("help");
      else
        usage("unknown flag '" + flag + "'");
    } catch (const std::logic_error&) {
      usage(flag + ": not a number");
    }
  }
  if (a.domain < 0 || a.domain > vantage::kMaxDomainId)
    usage("--domain: required, 0.." + std::to_string(vantage::kMaxDomainId));
  if (!(a.duration > 0.0)) usage("--duration: must be > 0");
  if (a.period_ms < 1) usage("--period-ms: must be >= 1");
  if (a.name.empty()) usage("--name: must not be empty");
  if (!a.run_id.empty())
    if (const std::string problem = vantage::run_id_problem(a.run_id); !problem.empty())
      usage("--run-id: " + problem);
  if (a.samples != "normal" && a.samples != "long-keys" && a.samples != "all")
    usage("--samples: normal, long-keys or all");
  return a;
}

vantage_msgs::Observations observation(const std::string& robot, int k, double x, double y,
                                       double phi,
                                       std::vector<std::pair<std::string, double>> bearings) {
  vantage_msgs::Observations s;
  s.robot_id(robot);
  s.k(k);
  s.pose().x(x);
  s.pose().y(y);
  s.pose().phi(phi);
  for (auto& [target, bearing] : bearings) {
    vantage_msgs::BearingSample b;
    b.target_id(target);
    b.bearing(bearing);
    s.bearings().push_back(std::move(b));
  }
  return s;
}

vantage_msgs::Plan plan(const std::string& robot, int k, std::vector<double> controls,
                        double objective = 1.0) {
  vantage_msgs::Plan s;
  s.robot_id(robot);
  s.k(k);
  s.controls(std::move(controls));
  s.step_multiplier(1);
  s.objective(objective);
  s.tiebreak(0.0);
  s.seconds(0.001);
  s.source(vantage_msgs::PLAN_SOURCE_PLANNER);
  s.bound(std::numeric_limits<double>::infinity());  // no bound known: valid, so only the flaw
                                                     // injected counts
  return s;
}

vantage_msgs::Done done(const std::string& robot, int k, double omega, double x, double y,
                        double phi) {
  vantage_msgs::Done s;
  s.robot_id(robot);
  s.k(k);
  s.omega(omega);
  s.pose().x(x);
  s.pose().y(y);
  s.pose().phi(phi);
  s.plan_source(vantage_msgs::PLAN_SOURCE_PLANNER);
  s.controls({omega, 0.0, 0.0});
  return s;
}

/// `sample` with its plan source set to `source` (any wire value, valid or not).
template <class Sample>
Sample from_source(Sample sample, std::uint32_t source) {
  if constexpr (std::is_same_v<Sample, vantage_msgs::Plan>) {
    sample.source(static_cast<vantage_msgs::PlanSource>(source));
  } else {
    sample.plan_source(static_cast<vantage_msgs::PlanSource>(source));
  }
  return sample;
}

/// The bad samples of one burst, per topic. Every one is either invalid on its own or of
/// step kFutureStep (see the file comment).
struct Burst {
  std::vector<vantage_msgs::Observations> observations;
  std::vector<vantage_msgs::Plan> plans;
  std::vector<vantage_msgs::Done> dones;
  std::optional<vantage_msgs::Observations> oversize;  // every 25th burst only (about 100 kB)
};

/// Which bad samples to write (--samples).
///   normal:    every kind above, ids up to 255 characters;
///   long-keys: only samples whose KEY (robot id) is longer than 255 characters, the bound
///              Fast DDS 2.9's generated code assumes for unbounded strings: 256 and 5000;
///   all:       both.
enum class SampleSet { normal, long_keys, all };

Burst make_burst(SampleSet set) {
  const std::string long_id(100, 'x');  // > kMaxIdLength (64), fits Fast DDS's key buffer
  const std::string key_256(256, 'k');  // one over the generated key buffer's 255
  const std::string huge_id(5000, 'X');
  Burst b;
  if (set != SampleSet::long_keys) {
    b.observations = {
        observation("r1", 1, 0.0, 0.0, 0.0, {{"t1", kNaN}}),           // NaN bearing
        observation("r2", 1, kInf, 15.0, 0.0, {{"t1", 0.1}}),          // infinite pose
        observation("r1", 2, 0.0, -kInf, 0.0, {}),                     // infinite pose, no bearings
        observation("intruder", 1, 1.0, 2.0, 0.5, {{"t1", 0.1}}),      // unknown robot
        observation("r1", 1, 1.0, 2.0, 0.5, {{"t9", 0.1}}),            // unknown target
        observation("r1", kFutureStep, 1.0, 2.0, 0.5, {{"t1", 0.1}}),  // future step
        observation("r2", kFutureStep, 1.0, 2.0, 0.5, {}),             // future step
        observation(long_id, 1, 1.0, 2.0, 0.5, {{"t1", 0.1}}),         // oversized robot id
        observation("r2", 1, 1.0, 2.0, 0.5, {{long_id, 0.1}}),         // oversized target id
        observation("r1", 1, 1.0, 2.0, 0.5, {{huge_id, 0.1}}),  // very oversized target id (no key)
        observation("r2", 1, 1.0, 2.0, 0.5, {{"", 0.1}}),       // empty target id
        observation("r\n1", 1, 1.0, 2.0, 0.5, {{"t1", 0.1}}),   // control character
        observation("r2", -4, 1.0, 2.0, 0.5, {{"t1", 0.1}}),    // negative step
        observation("r1", 1, 1.0, 2.0, 0.5, {{"t1", 4.0}}),     // |bearing| > pi
        observation("r2", 1, 1.0, 2.0, 0.5, {{"t1", 0.1}, {"t1", 0.2}}),  // duplicate target
    };
    b.plans = {
        plan("r1", 1, {kNaN, 0.0, 0.0}),                 // NaN omega
        plan("r2", 1, {0.0, 0.0, 0.0}, kInf),            // infinite objective
        plan("intruder", 1, {0.0, 0.0, 0.0}),            // unknown robot
        plan("r1", kFutureStep, {0.6, 0.6, 0.6}),        // future step
        plan(long_id, 1, {0.0, 0.0, 0.0}),               // oversized id
        plan("r2", -1, {0.0, 0.0, 0.0}),                 // negative step
        from_source(plan("r1", 1, {0.0, 0.0, 0.0}), 2),  // a "held" plan sample
        from_source(plan("r2", 1, {0.0, 0.0, 0.0}), 7),  // unknown plan source
    };
    b.dones = {
        done("r1", 1, kNaN, 1.0, 0.0, 0.0),                  // NaN omega
        done("r2", 1, 0.0, 1.0, 15.0, -kInf),                // infinite heading
        done("intruder", 1, 0.0, 1.0, 0.0, 0.0),             // unknown robot
        done("r1", kFutureStep, 0.0, 1.0, 0.0, 0.0),         // future step
        done(long_id, 1, 0.0, 1.0, 0.0, 0.0),                // oversized id
        from_source(done("r2", 1, 0.0, 1.0, 15.0, 0.0), 9),  // unknown plan source
    };
    vantage_msgs::Done other_control = done("r1", 1, 0.3, 1.0, 0.0, 0.0);
    other_control.controls({0.0, 0.3, 0.3});  // omega is not controls[0]
    vantage_msgs::Done no_controls = done("r2", 1, 0.0, 1.0, 15.0, 0.0);
    no_controls.controls({});  // empty controls
    b.dones.push_back(std::move(other_control));
    b.dones.push_back(std::move(no_controls));
    std::vector<std::pair<std::string, double>> many;
    for (std::size_t i = 0; i <= vantage::kMaxSequenceLength; ++i) many.emplace_back("t1", 0.0);
    b.oversize = observation("r1", 1, 1.0, 2.0, 0.5, std::move(many));  // kMaxSequenceLength + 1
  }
  if (set != SampleSet::normal) {
    b.observations.push_back(observation(key_256, 1, 1.0, 2.0, 0.5, {{"t1", 0.1}}));
    b.observations.push_back(observation(huge_id, 1, 1.0, 2.0, 0.5, {{"t1", 0.1}}));
    b.plans.push_back(plan(key_256, 1, {0.0, 0.0, 0.0}));
    b.dones.push_back(done(huge_id, 1, 0.0, 1.0, 0.0, 0.0));
  }
  return b;
}

/// Self-check: nothing in a burst may be a well-formed sample of a mission robot at a step
/// below kFutureStep. Uses the same validation as the receivers (without known ids, so
/// "intruder"/"t9" count as well-formed here: those are exempt, being unknown ids).
void check_burst(const Burst& b) {
  auto spoof = [](const auto& core, const std::string& robot, int k) {
    const bool unknown = robot == "intruder";
    return !vantage::validate(core) && !unknown && k < kFutureStep;
  };
  for (const auto& s : b.observations) {
    auto core = vantage::dds::from_idl(s);
    bool unknown_target = false;
    for (const auto& bearing : core.bearings)
      unknown_target = unknown_target || bearing.target_id == "t9";
    if (spoof(core, core.robot_id, core.k) && !unknown_target)
      throw std::logic_error("a burst would spoof observations of '" + core.robot_id + "'");
  }
  for (const auto& s : b.plans) {
    auto core = vantage::dds::from_idl(s);
    if (spoof(core, core.robot_id, core.k))
      throw std::logic_error("a burst would spoof a plan for '" + core.robot_id + "'");
  }
  for (const auto& s : b.dones) {
    auto core = vantage::dds::from_idl(s);
    if (spoof(core, core.robot_id, core.k))
      throw std::logic_error("a burst would spoof done of '" + core.robot_id + "'");
  }
}

struct Writers {
  fdds::DomainParticipant* participant = nullptr;
  fdds::DataWriter* observations = nullptr;
  fdds::DataWriter* plan = nullptr;
  fdds::DataWriter* done = nullptr;
};

/// The generated type support of a keyed topic, except that a key too long for the
/// generated key buffer (ids over 255 characters: Fast DDS 2.9's default string bound)
/// still gets an instance handle instead of throwing out of DataWriter::write. The sample
/// itself goes out unchanged, its oversized id included. (A receiver's KEEP_LAST reader
/// history computes the key again with its own generated getKey: that is what
/// Run.OversizedKeysRejected exercises.)
template <class Base>
class LenientKeyType final : public Base {
 public:
  LenientKeyType() {
    // As vantage::dds::make_type_support: no XTypes type information.
    this->auto_fill_type_information(false);
    this->auto_fill_type_object(false);
  }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override {
    try {
      return Base::getKey(data, handle, force_md5);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      typename Base::type copy = *static_cast<typename Base::type*>(data);
      std::string stand_in = "oversized-";
      stand_in += std::to_string(copy.robot_id().size());
      copy.robot_id(stand_in);
      return Base::getKey(&copy, handle, true);
    }
  }
};

fdds::TypeSupport type_support(Topic topic) {
  switch (topic) {
    case Topic::observations:
      return fdds::TypeSupport(new LenientKeyType<vantage_msgs::ObservationsPubSubType>());
    case Topic::plan:
      return fdds::TypeSupport(new LenientKeyType<vantage_msgs::PlanPubSubType>());
    case Topic::done:
      return fdds::TypeSupport(new LenientKeyType<vantage_msgs::DonePubSubType>());
    default:
      throw std::invalid_argument("the injector writes observations, plan and done only");
  }
}

fdds::DataWriter* make_writer(fdds::DomainParticipant& participant, fdds::Publisher& publisher,
                              Topic topic) {
  fdds::TypeSupport type = type_support(topic);
  if (type.get_type_name() != vantage::dds::make_type_support(topic).get_type_name())
    throw std::logic_error("type name mismatch for " + vantage::dds::topic_name(topic));
  if (type.register_type(&participant) != ReturnCode::RETCODE_OK)
    throw std::runtime_error("cannot register the type of " + vantage::dds::topic_name(topic));
  fdds::Topic* t = participant.create_topic(vantage::dds::topic_name(topic), type.get_type_name(),
                                            fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr)
    throw std::runtime_error("cannot create topic " + vantage::dds::topic_name(topic));
  const fdds::DataWriterQos qos = vantage::dds::writer_qos(publisher, topic);
  if (qos.durability().kind != fdds::TRANSIENT_LOCAL_DURABILITY_QOS)
    throw std::runtime_error("the profile of " + vantage::dds::topic_name(topic) +
                             " is not transient-local");
  fdds::DataWriter* writer = publisher.create_datawriter(t, qos);
  if (writer == nullptr)
    throw std::runtime_error("cannot create the writer of " + vantage::dds::topic_name(topic));
  return writer;
}

Writers open(const Args& args) {
  // Only the built-in localhost-only profile, whatever the environment says.
  ::unsetenv("VANTAGE_DDS_PROFILE");
  vantage::dds::BusOptions options;
  options.domain = args.domain;
  options.participant_name = args.name;
  const vantage::dds::ProfileSource source = vantage::dds::resolve_profile_source(options);
  if (!source.builtin)
    throw std::runtime_error("refusing a profile file: the injector is localhost-only");
  const fdds::DomainParticipantQos qos = vantage::dds::participant_qos(options, args.name);
  vantage::dds::check_localhost_only(qos);  // participant_qos checks it too; be explicit

  Writers w;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  w.participant = factory->create_participant(args.domain, qos);
  if (w.participant == nullptr) throw std::runtime_error("cannot create the participant");
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  const std::string partition =
      args.run_id.empty() ? std::string() : vantage::run_partition(args.run_id);
  if (!partition.empty()) publisher_qos.partition().push_back(partition.c_str());
  fdds::Publisher* publisher = w.participant->create_publisher(publisher_qos);
  if (publisher == nullptr) throw std::runtime_error("cannot create the publisher");
  w.observations = make_writer(*w.participant, *publisher, Topic::observations);
  w.plan = make_writer(*w.participant, *publisher, Topic::plan);
  w.done = make_writer(*w.participant, *publisher, Topic::done);
  return w;
}

void close(Writers& w) {
  if (w.participant == nullptr) return;
  w.participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(w.participant);
  w.participant = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  Writers writers;
  std::uint64_t written = 0, failed = 0;
  try {
    const SampleSet set = args.samples == "normal"      ? SampleSet::normal
                          : args.samples == "long-keys" ? SampleSet::long_keys
                                                        : SampleSet::all;
    Burst burst = make_burst(set);
    check_burst(burst);
    writers = open(args);
    std::cout << "injector: participant '" << args.name << "' on domain " << args.domain
              << " (built-in localhost-only profile), writing bad samples (" << args.samples
              << ") for " << args.duration << " s" << std::endl;
    const auto start = std::chrono::steady_clock::now();
    const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(args.duration));
    std::string first_failure;
    auto write = [&](fdds::DataWriter* writer, auto& sample) {
      bool ok = false;
      try {
        ok = writer->write(&sample);
      } catch (const std::exception& e) {
        if (first_failure.empty()) first_failure = e.what();
      }
      if (ok)
        ++written;
      else
        ++failed;
      if (!ok && failed == 1) {
        std::cerr << "injector: a write of '" << vantage::printable_id(sample.robot_id())
                  << "' at k=" << sample.k() << " failed"
                  << (first_failure.empty() ? "" : ": " + first_failure) << std::endl;
      }
    };
    for (std::uint64_t round = 0; !g_stop && std::chrono::steady_clock::now() < end; ++round) {
      for (auto& s : burst.observations) write(writers.observations, s);
      for (auto& s : burst.plans) write(writers.plan, s);
      for (auto& s : burst.dones) write(writers.done, s);
      // The ~100 kB sample rarely: the transient-local history every late joiner gets at
      // once should stay small (a burst of megabytes on loopback delays discovery).
      if (burst.oversize && round % 25 == 0) write(writers.observations, *burst.oversize);
      const auto next = start + std::chrono::milliseconds(args.period_ms) * (round + 1);
      while (!g_stop && std::chrono::steady_clock::now() < next)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } catch (const std::exception& e) {
    std::cerr << "injector: " << e.what() << std::endl;
    close(writers);
    return 1;
  }
  close(writers);
  std::cout << "injector: " << written << " samples written";
  if (failed) std::cout << ", " << failed << " writes failed";
  std::cout << std::endl;
  return 0;
}
