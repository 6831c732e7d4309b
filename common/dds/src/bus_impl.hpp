#pragma once
// The Bus's private side, shared by its sources: bus.cpp (the participant, publishing and
// receiving), bus_endpoints.cpp (topics, writers, readers and their QoS), bus_discovery.cpp
// (the peers: discovery, losses, discovery mismatches) and bus_security.cpp (authentication
// and identities: docs/protocol.md, "Security").

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "disposal_filter.hpp"
#include "peer_table.hpp"
#include "vantage/dds/bus.hpp"
#include "vantage/dds/convert.hpp"
#include "vantage/dds/qos.hpp"
#include "vantage/dds/static_discovery.hpp"
#include "vantage/protocol/run_id.hpp"

namespace vantage::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

/// The participant property that carries a process's incarnation (BusOptions::incarnation).
inline constexpr const char* kIncarnationProperty = "vantage.incarnation";

inline std::size_t index(Topic topic) { return static_cast<std::size_t>(topic); }

inline std::string guid_text(const rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}

// Locking: `state_mutex` guards the queue, counters, peers and matched counts; it is taken
// briefly by the Fast DDS listener threads and never held across a DDS call.
// `entities_mutex` serialises entity creation and guards the channel maps (listeners reach
// their own channel by pointer and never the maps).
struct Bus::Impl final : public fdds::DomainParticipantListener {
  struct Channel;

  struct WriterListener final : public fdds::DataWriterListener {
    Channel* channel = nullptr;
    void on_publication_matched(fdds::DataWriter* /*writer*/,
                                const fdds::PublicationMatchedStatus& status) override {
      channel->impl->set_matched(channel->matched_readers, channel->slot->matched_readers,
                                 status.current_count);
    }
  };

  struct ReaderListener final : public fdds::DataReaderListener {
    Channel* channel = nullptr;
    void on_subscription_matched(fdds::DataReader* /*reader*/,
                                 const fdds::SubscriptionMatchedStatus& status) override {
      channel->impl->set_matched(channel->matched_writers, channel->slot->matched_writers,
                                 status.current_count);
    }
    void on_data_available(fdds::DataReader* reader) override {
      channel->impl->drain(*channel, reader);
    }
  };

  struct Slot;

  /// One DDS topic: the topic's only one (shared layout, sender "") or one sender's
  /// (per-robot layout, e.g. "r1" of vantage/observations/r1).
  struct Channel {
    Impl* impl = nullptr;
    Slot* slot = nullptr;
    Topic topic = Topic::clock;
    std::string sender;
    fdds::Topic* dds_topic = nullptr;
    fdds::DataWriter* writer = nullptr;
    fdds::DataReader* reader = nullptr;
    std::size_t matched_readers = 0;  // guarded by state_mutex
    std::size_t matched_writers = 0;  // guarded by state_mutex
    WriterListener writer_listener;
    ReaderListener reader_listener;
  };

  struct Slot {
    fdds::TypeSupport type;
    bool registered = false;
    std::map<std::string, std::unique_ptr<Channel>>
        channels;                     // by sender; guarded by entities_mutex
    std::size_t matched_readers = 0;  // sums over the channels, guarded by state_mutex
    std::size_t matched_writers = 0;
  };

  explicit Impl(BusOptions opts);

  ~Impl() override { shutdown(); }

  void start();

  void shutdown() noexcept;

  std::runtime_error failure(const std::string& what) const;

  [[nodiscard]] bool per_robot() const { return options.topic_layout == TopicLayout::per_robot; }
  [[nodiscard]] bool static_discovery() const {
    return options.endpoint_discovery == EndpointDiscovery::static_table;
  }

  /// Static endpoint discovery: the user id of a local endpoint from the table (the others
  /// know it only by that id). An endpoint not in the table could never match anyone:
  /// refused. Dynamic discovery: leaves the QoS as it is.
  template <class EndpointQos>
  void set_static_user_id(EndpointQos& qos, const Channel& channel, EndpointKind kind) const;

  /// The senders whose topics this Bus writes for `topic` before any sample names one
  /// (advertise), and those it reads (static_discovery.hpp).
  std::vector<std::string> writer_senders(Topic topic) const;
  std::vector<std::string> reader_senders(Topic topic) const;

  /// The sender topic a sample of `sender` goes to (per-robot layout; "" when shared).
  /// Throws std::invalid_argument when this Bus may not write it.
  std::string writer_sender(Topic topic, std::string_view sender) const;

  // --- entities (entities_mutex held) ---

  Channel& ensure_channel(Topic topic, const std::string& sender);

  /// With DDS Security a refused entity is usually one the permissions do not grant.
  std::string access_hint() const;

  fdds::DataWriter* writer_of(Channel& channel);

  void advertise(Topic topic);

  fdds::DataWriter* writer_for(Topic topic, const std::string& sender);

  void subscribe(Topic topic);

  // --- publishing ---

  template <class Core>
  void publish(const Core& msg);

  // --- receiving (Fast DDS threads) ---

  void drain(const Channel& channel, fdds::DataReader* reader);

  template <class Core>
  void drain_as(const Channel& channel, fdds::DataReader* reader);

  /// Static endpoint discovery only: whether the writer of a sample is a participant of
  /// another run on this domain. Fast DDS 2.9 describes a remote endpoint by the static XML
  /// entry of its user id, whoever announced it, so an endpoint of another run with one of
  /// our ids looks to be in this run's partition and matches: the partitions that keep runs
  /// apart with dynamic discovery do not. Runs have id ranges of their own
  /// (static_user_id), but two run ids may hash to one range; their samples are dropped
  /// here (the first of each participant logged, warn).
  bool from_another_run(const fdds::SampleInfo& info);

  /// Who sent a sample, for the log: the id it names, else the writer's participant.
  std::string origin(std::string_view id, const fdds::SampleInfo& info);

  void reject(Topic topic, const Rejection& rejection, const std::string& from);

  /// A channel's matched count changed: keep it and the slot's sum over channels.
  void set_matched(std::size_t& counter, std::size_t& sum, int current_count);

  /// The identity a peer announcing this name must be authenticated as, if it is one of
  /// BusOptions::authenticated_names and its GUID prefix is not that identity's; else null.
  /// (Fast DDS 2.9 reports participants it did not authenticate to the listener too.)
  [[nodiscard]] const std::string* impersonated(const std::string& peer,
                                                const rtps::GuidPrefix_t& prefix) const;

  /// DDS Security reports the outcome of a remote participant's authentication by its GUID
  /// (docs/protocol.md, "Security"): only an AUTHORIZED one becomes a peer of a secured Bus.
  void onParticipantAuthentication(fdds::DomainParticipant* /*participant*/,
                                   rtps::ParticipantAuthenticationInfo&& info) override;

  void on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                rtps::ParticipantDiscoveryInfo&& info) override;

  [[nodiscard]] bool secured() const { return options.security.enabled(); }

  static AuthenticatedPrefixes::Prefix to_prefix(const rtps::GuidPrefix_t& prefix);

  /// The transport filter dropped an unprotected disposal of an authenticated peer's GUID
  /// (Fast DDS thread): logged once per GUID.
  void note_dropped_disposal(const AuthenticatedPrefixes::Prefix& bytes);

  /// A remote participant becomes a peer (state_mutex held); a known one takes the new
  /// announcement (unsecured: a secured peer keeps what it announced when it was
  /// authenticated).
  void admit_locked(const rtps::GuidPrefix_t& prefix, const Announcement& announced);

  /// A peer left (state_mutex held): the PeerLost of its name if the run counted on it.
  void lose_locked(const rtps::GuidPrefix_t& prefix, const std::string& peer);

  /// Secured: the held losses whose peer was not authenticated again in time become losses
  /// (state_mutex held). Returns when the next one is due.
  std::optional<std::chrono::steady_clock::time_point> release_held_losses_locked();

  /// Why a participant of our run cannot match this one, if it cannot. Fatal when it uses
  /// the other endpoint discovery (a run of both cannot work), or when it is the run's
  /// first participant (the world) and its static endpoint table differs from ours (this
  /// process was started with another scenario or build than the run). Another participant
  /// with another table is only warned about: not all of its endpoints can match here, and
  /// the run goes on without it. Participants of other runs are none of our business.
  struct Mismatch {
    bool fatal = false;
    std::string message;
  };
  std::optional<Mismatch> discovery_mismatch(const std::string& peer,
                                             const rtps::ParticipantProxyData& data) const;

  void note_discovery_mismatch(const std::string& peer, const Mismatch& mismatch);

  static std::optional<StartKey> announced_start(const rtps::ParticipantProxyData& data);

  /// Whether a remote participant named `peer` (of our run) started before this one (see
  /// Bus::wait_for_earlier_namesake; state_mutex held).
  bool earlier_namesake_locked(std::string_view peer) const;

  /// Waits (state_mutex taken) until `ready()`, at most `timeout`; secured, the held losses
  /// that fall due meanwhile are released.
  template <class Predicate>
  bool wait_until(std::unique_lock<std::mutex>& lock, std::chrono::milliseconds timeout,
                  Predicate ready) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (true) {
      const auto next_release = release_held_losses_locked();
      if (ready()) return true;
      if (std::chrono::steady_clock::now() >= until) return false;
      state_cv.wait_until(lock, next_release ? std::min(until, *next_release) : until);
    }
  }
  template <class Predicate>
  bool wait_until(std::chrono::milliseconds timeout, Predicate ready) {
    std::unique_lock lock(state_mutex);
    return wait_until(lock, timeout, ready);
  }

  BusOptions options;
  KnownIds known;
  std::string name;
  std::string source;

  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  rtps::GuidPrefix_t own_prefix;
  std::array<Slot, kTopicCount> slots;
  std::mutex entities_mutex;
  /// Static endpoint discovery: the run's table and this participant's entry in it (null
  /// when dynamic); constant after start().
  std::vector<StaticParticipant> static_table;
  const StaticParticipant* own_static = nullptr;
  std::string own_table_fingerprint;  // what this participant announces (kStaticTableProperty)

  mutable std::mutex state_mutex;
  std::condition_variable state_cv;
  std::deque<Event> queue;
  RejectCounters rejects;
  PeerTable peers{options.run_id};  // the remote participants present
  std::map<std::string, std::uint64_t>
      departures;                 // participants of each name (of the run) whose lease expired
  std::string discovery_problem;  // the first fatal one seen, see Bus::discovery_problem()
  std::set<std::string> warned_mismatched;  // peers warned about (non-fatal mismatches)
  /// Static discovery: participants of other runs (by GUID prefix, never removed: a prefix
  /// is never reused), whose samples from_another_run() drops.
  struct ForeignPeer {
    std::string name;
    bool warned = false;
  };
  std::map<rtps::GuidPrefix_t, ForeignPeer> foreign_peers;
  bool closing = false;
  /// authenticated_names: name -> (identity, its GUID prefix); security only, constant
  /// after construction.
  std::map<std::string, std::pair<std::string, std::array<unsigned char, 6>>> identity_prefixes;
  /// Secured only (docs/protocol.md, "Security"): what each GUID last announced, the GUIDs
  /// DDS Security authenticated, and the peers DDS removed that may yet be authenticated
  /// again (until when).
  std::map<rtps::GuidPrefix_t, Announcement> announcements;
  std::set<rtps::GuidPrefix_t> authorized_prefixes;
  std::map<rtps::GuidPrefix_t, std::chrono::steady_clock::time_point> held_losses;
  /// Secured: GUIDs whose latest announcement gave another lease than kParticipantLease.
  std::set<rtps::GuidPrefix_t> lease_changed;
  std::set<rtps::GuidPrefix_t> warned_disposals;  // prefixes of dropped disposals, logged once
  /// The same authenticated GUIDs, for the transport filter (disposal_filter.hpp).
  std::shared_ptr<AuthenticatedPrefixes> authenticated = std::make_shared<AuthenticatedPrefixes>();
};

}  // namespace vantage::dds
