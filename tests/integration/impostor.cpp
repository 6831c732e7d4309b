// vantage_test_impostor: a participant WITHOUT certificates that poses as one of a secured
// run's processes by copying what that process announces in the clear, for the security
// tests (tests/integration/security.cmake, impostor.sh; docs/protocol.md, "Security").
//
// It announces the victim's participant name ("world@<run id>") and its GUID prefix:
//
//   * --copy identity: the prefix's first six bytes are the ones PKI-DH derives from the
//     victim identity's certificate subject (public: vantage::dds::authenticated_guid_prefix),
//     the rest random. It needs nothing from the run, so it can start before the victim.
//   * --copy full: it first listens (a scout participant, no certificates either) for the
//     victim's participant announcement, then takes over its whole GUID prefix and its
//     announced properties (the incarnation), so that it is the victim's exact namesake:
//     same name, same GUID, same incarnation. Its announcements and its departure (a dispose
//     of that GUID when it leaves) are what the victim's own would be, but unauthenticated.
//
// It leaves the domain (deleting its participant: a dispose of its GUID) on SIGTERM or after
// --duration seconds.
//
//   vantage_test_impostor --domain D --run-id ID --name NAME --identity IDENTITY
//                         [--copy identity|full] [--duration S]
//
// Prints "impostor: participant 'NAME@ID' with GUID prefix P (copied: ...)" once it is on the
// domain, and "impostor: leaving" at the end. Exit 0; 1 on DDS errors (or no victim seen within
// --duration with --copy full); 2 on bad arguments.

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "vantage/app/command_line.hpp"
#include "vantage/dds/bus.hpp"
#include "vantage/dds/qos.hpp"
#include "vantage/protocol/run_id.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

struct Args {
  int domain = -1;
  std::string run_id;
  std::string name;
  std::string identity;
  std::string copy = "identity";
  double duration = 120.0;
};

std::optional<int> parse(int argc, char** argv, Args& a) {
  CLI::App cli{"Vantage test impostor: an unauthenticated namesake of a secured run's process"};
  cli.add_option("--domain", a.domain, "DDS domain")
      ->required()
      ->check(CLI::Range(0, vantage::kMaxDomainId));
  cli.add_option("--run-id", a.run_id, "Run of the victim")->required();
  cli.add_option("--name", a.name, "Participant name of the victim (world, planner, agent/r1)")
      ->required();
  cli.add_option("--identity", a.identity, "The victim's identity (world, planner, agent.r1)")
      ->required();
  cli.add_option("--copy", a.copy,
                 "identity: the identity's prefix bytes; full: the victim's whole prefix")
      ->check(CLI::IsMember({"identity", "full"}));
  cli.add_option("--duration", a.duration, "Seconds on the domain at most")
      ->check(CLI::PositiveNumber);
  return vantage::app::parse_command_line(cli, argc, argv);
}

std::string hex(const rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}

/// What the victim announces, as the scout hears it.
struct Announcement {
  rtps::GuidPrefix_t prefix;
  std::vector<std::pair<std::string, std::string>> properties;
};

/// Listens for the participant announcing `announced` with the identity's prefix bytes.
class Scout final : public fdds::DomainParticipantListener {
 public:
  Scout(std::string announced, std::array<unsigned char, 6> identity_bytes)
      : announced_(std::move(announced)), identity_bytes_(identity_bytes) {}

  void on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    if (info.info.m_participantName.to_string() != announced_) return;
    const rtps::GuidPrefix_t prefix = info.info.m_guid.guidPrefix;
    if (!std::equal(identity_bytes_.begin(), identity_bytes_.end(), prefix.value)) return;
    Announcement seen{prefix, {}};
    for (const auto& property : info.info.m_properties)
      seen.properties.emplace_back(property.first(), property.second());
    std::lock_guard lock(mutex_);
    if (!found_) found_ = std::move(seen);
    cv_.notify_all();
  }

  std::optional<Announcement> wait(std::chrono::steady_clock::time_point until) {
    std::unique_lock lock(mutex_);
    while (!found_ && !g_stop && std::chrono::steady_clock::now() < until)
      cv_.wait_for(lock, std::chrono::milliseconds(50));
    return found_;
  }

 private:
  std::string announced_;
  std::array<unsigned char, 6> identity_bytes_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Announcement> found_;
};

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (const auto exit = parse(argc, argv, args)) return *exit;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  try {
    ::unsetenv("VANTAGE_DDS_PROFILE");  // the built-in localhost-only profile, always
    fdds::Log::ClearConsumers();
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(args.duration));
    vantage::dds::BusOptions options;
    options.domain = args.domain;
    const std::string announced = vantage::announced_participant_name(args.name, args.run_id);
    const std::array<unsigned char, 6> identity_bytes =
        vantage::dds::authenticated_guid_prefix(args.identity);
    auto* factory = fdds::DomainParticipantFactory::get_instance();

    rtps::GuidPrefix_t prefix;
    std::vector<std::pair<std::string, std::string>> properties;
    if (args.copy == "full") {
      Scout scout(announced, identity_bytes);
      fdds::DomainParticipant* scout_participant = factory->create_participant(
          args.domain, vantage::dds::participant_qos(options, "impostor-scout"), &scout);
      if (scout_participant == nullptr)
        throw std::runtime_error("cannot create the scout participant");
      const std::optional<Announcement> victim = scout.wait(end);
      factory->delete_participant(scout_participant);
      if (!victim) {
        std::cerr << "impostor: no '" << announced << "' seen" << std::endl;
        return 1;
      }
      prefix = victim->prefix;
      properties = victim->properties;
    } else {
      std::random_device random;
      for (std::size_t i = 0; i < prefix.size; ++i)
        prefix.value[i] =
            i < identity_bytes.size() ? identity_bytes[i] : static_cast<rtps::octet>(random());
    }

    fdds::DomainParticipantQos qos = vantage::dds::participant_qos(options, announced);
    qos.wire_protocol().prefix = prefix;
    for (const auto& [key, value] : properties)
      qos.properties().properties().emplace_back(key, value, true);
    fdds::DomainParticipant* participant = factory->create_participant(args.domain, qos);
    if (participant == nullptr) throw std::runtime_error("cannot create the impostor participant");
    std::cout << "impostor: participant '" << announced << "' with GUID prefix "
              << hex(participant->guid().guidPrefix) << " (copied: "
              << (args.copy == "full" ? "the whole prefix and properties of the one announced"
                                      : "the prefix bytes of identity " + args.identity)
              << "), without certificates" << std::endl;
    while (!g_stop && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::cout << "impostor: leaving" << std::endl;
    participant->delete_contained_entities();
    factory->delete_participant(participant);
  } catch (const std::exception& e) {
    std::cerr << "impostor: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
