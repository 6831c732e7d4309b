#pragma once
// vantage::dds::Bus: one DDS participant per process, the Vantage topics, and one inbound
// event queue of validated core messages. No DDS headers here (pimpl): including this
// header costs nothing like the ~4 s of the Fast DDS headers.
//
// Network: by default the participant is LOCALHOST ONLY (deploy/profiles/localhost.xml,
// embedded into the library at build time): UDPv4 on 127.0.0.1, no built-in transports,
// no multicast. Another profile file (e.g. deploy/profiles/udp-multihost.xml for real
// multi-host runs) is opt-in, through BusOptions::profile_file (the processes fill it from
// --dds-profile or VANTAGE_DDS_PROFILE; the library reads no environment variable).
//
// Security: BusOptions::security turns on DDS Security for the participant, and
// TopicLayout::per_robot gives every sender topics of its own (docs/protocol.md, "Security").
//
// Typical node:
//
//   vantage::dds::Bus bus({.domain = 7, .participant_name = "agent/r1",
//                          .subscriptions = {Topic::clock, Topic::truth, Topic::plan},
//                          .publications = {Topic::robot_description, Topic::observations,
//                                           Topic::done}});
//   bus.wait_for_readers(Topic::observations, 1, 5s);   // planner is up
//   bus.publish(spec);
//   Event event;
//   while (bus.wait(event, 100ms)) { std::visit(handler, event); }
//
// Threads: publish, subscribe, advertise, wait and the accessors may be called from any
// thread. Samples arrive on Fast DDS threads and are validated, converted and queued there.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vantage/model/status.hpp"
#include "vantage/model/types.hpp"
#include "vantage/protocol/log.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/reject.hpp"
#include "vantage/protocol/run_id.hpp"
#include "vantage/protocol/validate.hpp"

namespace vantage::dds {

/// The Vantage topics. DDS topic names are "vantage/<name>" (topic_name()).
enum class Topic : std::uint8_t {
  robot_description,  ///< RobotSpec, keyed by robot id, transient-local
  observations,       ///< ObservationsMsg, keyed by robot id, keep-last 64, transient-local
  plan,               ///< PlanMsg, keyed by robot id, keep-last 64, transient-local
  targets,            ///< TargetsMsg, keyed by source, transient-local
  clock,              ///< ClockMsg, no key, transient-local
  truth,              ///< TruthMsg, keyed by target id, transient-local (simulation only)
  done,               ///< DoneMsg, keyed by robot id, keep-last 64, transient-local
  proposal,  ///< ProposalMsg (coordinated mode): one topic per recipient robot in every layout
             ///< ("vantage/proposal/r2"), keep-last 64, transient-local
};
inline constexpr std::size_t kTopicCount = 8;
inline constexpr std::array<Topic, kTopicCount> kAllTopics = {Topic::robot_description,
                                                              Topic::observations,
                                                              Topic::plan,
                                                              Topic::targets,
                                                              Topic::clock,
                                                              Topic::truth,
                                                              Topic::done,
                                                              Topic::proposal};

/// "robot_description", "observations", ... (also the middle of the XML profile names
/// "vantage.<name>.writer" / "vantage.<name>.reader").
const char* to_string(Topic topic);
/// The DDS topic name: "vantage/<to_string(topic)>".
std::string topic_name(Topic topic);
/// The DDS topic of one sender in the per-robot layout (TopicLayout::per_robot):
/// "vantage/<to_string(topic)>/<sender>", e.g. "vantage/observations/r1"; `sender` empty:
/// topic_name(topic).
std::string topic_name(Topic topic, std::string_view sender);
/// Whether the topic is split per sender in the per-robot layout: every topic whose samples
/// name the robot (or source) they are of: robot_description, observations, plan, done (the
/// robot id), targets (the source). Not clock and truth (the world's alone).
bool has_sender_topics(Topic topic);

/// How the Vantage topics map to DDS topics (docs/protocol.md, "Security").
enum class TopicLayout : std::uint8_t {
  /// One DDS topic per Topic ("vantage/observations"): the plain layout.
  shared,
  /// One DDS topic per sender for the topics of has_sender_topics()
  /// ("vantage/observations/r1", "vantage/targets/planner"): with DDS Security, the
  /// permissions grant each identity only its own topics, so access control binds a
  /// sample's robot id to the authenticated identity that wrote it, and the Bus rejects a
  /// sample naming another sender than its topic's.
  per_robot,
};

/// The layout of a Vantage process: per_robot when secured (the permissions grant no other);
/// unsecured the shared layout, unless `setting` (the entry point's VANTAGE_TOPIC_LAYOUT, ""
/// when unset) is "per-robot" (to measure what the per-robot topics cost on their own,
/// bench/dds_run_times.sh). Throws std::invalid_argument naming the variable on another
/// value, or on "shared" when secured.
[[nodiscard]] TopicLayout process_topic_layout(bool secure, const std::string& setting);

/// How a participant learns the readers and writers of the others (docs/protocol.md,
/// "Endpoint discovery"). Every process of a run must use the same: a Bus meeting a
/// participant of its run that uses the other reports it (Bus::discovery_problem()).
enum class EndpointDiscovery : std::uint8_t {
  /// Fast DDS's simple endpoint discovery (SEDP): endpoints are announced over the network.
  /// Any DDS participant can join (Cyclone DDS peers, tools); under packet loss a lost SEDP
  /// message is repaired only about once a second (Fast DDS 2.9's compiled-in heartbeat).
  dynamic,
  /// Static endpoint discovery: every participant is told the readers and writers of every
  /// participant of the run (BusOptions::run_participants) and only announces, in its
  /// participant announcements, which of them exist. Nothing else is exchanged, so packet
  /// loss costs little; but only participants in the table can match, and every participant
  /// of the run must be given the same table. Not with DDS Security.
  static_table,
};
/// "dynamic" / "static".
const char* to_string(EndpointDiscovery discovery);

/// The endpoint discovery of a Vantage process: `flag` (its --discovery) when not empty,
/// else `setting` (the entry point's VANTAGE_DDS_DISCOVERY, "" when unset); "static" or
/// "dynamic"; neither given: dynamic. Throws std::invalid_argument naming the flag or the
/// variable on another value, or on "static" when secured.
[[nodiscard]] EndpointDiscovery process_endpoint_discovery(bool secure, const std::string& flag,
                                                           const std::string& setting);

/// One participant of a run as static endpoint discovery describes it: its name (without
/// the run id), the robot it speaks for (an agent's; see BusOptions::own_robot_id) and the
/// topics it writes and reads. The Bus derives its DDS topics (per-robot layout: one per
/// sender) exactly as for its own endpoints.
struct RunParticipant {
  std::string name;
  std::string own_robot_id;
  std::vector<Topic> publications;
  std::vector<Topic> subscriptions;
};

/// DDS Security (the builtin plugins of Fast DDS 2.9: PKI-DH authentication,
/// Access-Permissions, AES-GCM-GMAC encryption) for one identity: the six files of
/// deploy/security/make-certs.sh (docs/protocol.md, "Security"). Paths may be relative to
/// the working directory. All empty: no security. Set (enabled()), every one must name an
/// existing file: the Bus refuses to start otherwise, naming the missing one.
struct SecurityFiles {
  std::string identity_ca;           ///< CA certificate of the identities (ca.pem)
  std::string identity_certificate;  ///< this participant's certificate (<identity>.pem)
  std::string private_key;           ///< its private key (<identity>.key)
  std::string permissions_ca;        ///< CA that signed governance and permissions (ca.pem)
  std::string governance;            ///< the signed domain rules (governance.p7s)
  std::string permissions;           ///< this identity's signed grant (<identity>.permissions.p7s)
  /// True when any file is named.
  [[nodiscard]] bool enabled() const;
  /// Success when every file is named and exists, else an invalid_input Status saying what is
  /// wrong with the first that is not, e.g. "DDS Security: governance document
  /// 'certs/governance.p7s' does not exist".
  [[nodiscard]] Status validate() const;
};

/// The files of `identity` ("world", "planner", "agent.<robot id>") in a directory made by
/// deploy/security/make-certs.sh.
[[nodiscard]] SecurityFiles security_files_in(const std::string& directory,
                                              const std::string& identity);

/// The topic that carries message type T.
template <class T>
struct TopicOf;
template <>
struct TopicOf<RobotSpec> {
  static constexpr Topic value = Topic::robot_description;
};
template <>
struct TopicOf<ObservationsMsg> {
  static constexpr Topic value = Topic::observations;
};
template <>
struct TopicOf<PlanMsg> {
  static constexpr Topic value = Topic::plan;
};
template <>
struct TopicOf<TargetsMsg> {
  static constexpr Topic value = Topic::targets;
};
template <>
struct TopicOf<ClockMsg> {
  static constexpr Topic value = Topic::clock;
};
template <>
struct TopicOf<TruthMsg> {
  static constexpr Topic value = Topic::truth;
};
template <>
struct TopicOf<DoneMsg> {
  static constexpr Topic value = Topic::done;
};
template <>
struct TopicOf<ProposalMsg> {
  static constexpr Topic value = Topic::proposal;
};
template <class T>
inline constexpr Topic topic_of = TopicOf<T>::value;

/// A remote participant left: removed (it shut down cleanly) or dropped (its lease of 1 s
/// expired: crashed, killed or cut off). `participant_name` is its name
/// (BusOptions::participant_name of its Bus). With a run id (BusOptions::run_id) the Bus
/// emits it only for participants of the same run, by their names without the run id;
/// without one, for every remote participant of the domain, whatever its partition. Either
/// way only when the last remote participant of that name leaves (a second process of the
/// same name that comes and goes is not the loss of the first). (Defined in
/// vantage/protocol/messages.hpp.)
using vantage::PeerLost;

/// The lease every participant announces (renewed every kAnnouncementPeriod), whatever the
/// profile says: a process that dies is noticed this long after its last message
/// (docs/protocol.md, "Liveness").
inline constexpr std::chrono::milliseconds kParticipantLease{1000};
inline constexpr std::chrono::milliseconds kAnnouncementPeriod{250};

/// How long a secured Bus (BusOptions::security) waits for a remote participant that DDS
/// removed, or dropped after an announcement of its GUID changed its lease, to be
/// authenticated again before it reports its PeerLost: one lease. Participant announcements
/// and disposals are not authenticated (anyone can dispose of a GUID it read in the clear, or
/// announce a shorter lease for it), so only the absence of the authenticated peer is a loss.
/// A peer dropped with the lease every Vantage participant announces was silent for that
/// lease: it is reported at once (docs/protocol.md, "Security").
inline constexpr std::chrono::milliseconds kSecuredLossHold{1000};

/// What Bus::wait delivers (vantage/protocol/messages.hpp). Every message has passed validate()
/// before it was queued.
using vantage::Event;

struct BusOptions {
  int domain = 0;  ///< DDS domain id, 0..kMaxDomainId
  /// Fast DDS XML profile file. Empty: the built-in localhost-only profile
  /// (deploy/profiles/localhost.xml, embedded). The processes fill it from --dds-profile or
  /// VANTAGE_DDS_PROFILE (the library reads no environment variable). The file must define the
  /// profiles named in localhost.xml ("vantage.participant", "vantage.<topic>.writer",
  /// "vantage.<topic>.reader"). One process uses one profile source: a Bus asking for a file with
  /// other contents than an earlier Bus of the same process throws.
  std::string profile_file;
  /// Name announced to the other participants (and reported in their PeerLost), followed
  /// by "@<run_id>" when there is a run id. Empty: "vantage-<pid>".
  std::string participant_name;
  /// The run this participant is part of (vantage/protocol/run_id.hpp, docs/protocol.md
  /// "Runs"). Non-empty: the participant announces "<participant_name>@<run_id>", its
  /// readers and writers use the run's partition (run_partition(run_id)) unless `partition`
  /// says otherwise, and peers(), has_peer(), wait_for_peers() and PeerLost see only the
  /// participants of the same run, by their names without the run id. Empty: no run; every
  /// remote participant of the domain is seen, by the name it announced.
  std::string run_id;
  /// DDS partition of every reader and writer; empty = the run's partition, or the default
  /// partition without a run id. Buses only exchange data within the same partition (tests
  /// use this for isolation).
  std::string partition;
  /// DDS Security files; none = unsecured (see SecurityFiles).
  SecurityFiles security;
  /// With DDS Security: the identity each participant name must be authenticated as, e.g.
  /// {"agent/r1", "agent.r1"}. A peer announcing one of these names that is authenticated
  /// as another identity is not taken for it (logged, warn): its loss is never reported as
  /// that name's PeerLost, so one process cannot fake another's departure. Other names are
  /// taken as announced. Ignored without security (nothing is authenticated then).
  /// With security, whatever the name, a remote participant is a peer (peers(), has_peer(),
  /// the one-of-each check, PeerLost) only once DDS Security has authenticated its GUID, and
  /// its PeerLost comes when DDS drops it (its lease expired), or kSecuredLossHold after DDS
  /// removed it or dropped it with another lease than kParticipantLease, unless it is
  /// authenticated again meanwhile.
  std::vector<std::pair<std::string, std::string>> authenticated_names;
  /// Topic layout; per_robot needs known_robot_ids (the per-sender topics are theirs).
  TopicLayout topic_layout = TopicLayout::shared;
  /// The robot this Bus speaks for (an agent's), or empty. With the per-robot layout its
  /// writers are that robot's topics only (publishing a sample of another robot throws
  /// std::invalid_argument) and it reads only its own robot's plans. A Bus without one
  /// (world, planner) writes the topics of the ids its samples name: plans for every robot,
  /// targets of source "planner".
  std::string own_robot_id;
  /// Readers created by the constructor (more with subscribe()).
  std::vector<Topic> subscriptions;
  /// Writers created by the constructor (more with advertise() or on first publish).
  std::vector<Topic> publications;
  /// Mission ids: if non-empty, incoming samples naming other ids are rejected
  /// ("unknown robot id 'x'"), see KnownIds.
  std::vector<std::string> known_robot_ids;
  std::vector<std::string> known_target_ids;
  /// Endpoint discovery (see EndpointDiscovery). static_table needs run_participants,
  /// which must list this Bus's own participant too (its writers and readers get the user
  /// ids of the table; creating one not in the table throws).
  EndpointDiscovery endpoint_discovery = EndpointDiscovery::dynamic;
  /// Every participant of the run, for static_table (ignored when dynamic). The first is
  /// the one the run follows (the world): a Bus whose table differs from the table that
  /// participant announces reports it as discovery_problem(); another participant with
  /// another table is only warned about (it can match nobody).
  std::vector<RunParticipant> run_participants;
  /// This process's incarnation (vantage/protocol/messages.hpp, PeerLost), announced to the other
  /// participants (property `vantage.incarnation`) and reported in their PeerLost when this
  /// participant leaves; 0: the Bus draws one. Incarnation() returns it.
  std::uint64_t incarnation = 0;
  /// When this participant's process started (vantage/protocol/run_id.hpp), announced to the
  /// others (kStartKeyProperty) for wait_for_earlier_namesake(); empty: the Bus's creation.
  std::optional<StartKey> start;
  /// Where the Bus logs (each rejected sample, warn; DDS entities it could not delete,
  /// error; its participant, debug). Default: nowhere.
  Logger logger;
};

/// Incoming samples refused by validation, per topic and reason.
class RejectCounters {
 public:
  [[nodiscard]] std::uint64_t count(Topic topic, RejectReason reason) const {
    return counts_[index(topic)].count(reason);
  }
  [[nodiscard]] std::uint64_t count(Topic topic) const { return counts_[index(topic)].total(); }
  [[nodiscard]] std::uint64_t total() const { return all().total(); }
  /// Summed over the topics.
  [[nodiscard]] RejectCounts all() const;
  void add(Topic topic, RejectReason reason) { counts_[index(topic)].add(reason); }

 private:
  static std::size_t index(Topic topic) { return static_cast<std::size_t>(topic); }
  std::array<RejectCounts, kTopicCount> counts_{};
};

class Bus {
 public:
  /// Creates the participant (and the readers/writers listed in the options). Throws
  /// std::runtime_error naming what failed (profile file unreadable or incomplete,
  /// participant/topic/reader/writer creation, ...).
  explicit Bus(BusOptions options = {});
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  /// Publish one sample. The topic and writer are created on first use. With the shipped
  /// profiles every topic is transient-local, so a sample written before a reader matches
  /// still reaches it (with a volatile profile it would be lost). The message is validated first
  /// (without the known-id check): an invalid one throws std::invalid_argument and is not sent. A
  /// failed DDS write throws std::runtime_error.
  void publish(const RobotSpec& description);
  void publish(const ObservationsMsg& msg);
  void publish(const PlanMsg& msg);
  void publish(const TargetsMsg& msg);
  void publish(const ClockMsg& msg);
  void publish(const TruthMsg& msg);
  void publish(const DoneMsg& msg);
  void publish(const ProposalMsg& msg);

  /// Create the reader of a topic (idempotent). Samples of subscribed topics are queued,
  /// including the ones this Bus published itself. Per-robot layout: a reader per sender
  /// topic, every robot's (and the planner's targets), or only its own plans for a Bus with
  /// an own robot id.
  void subscribe(Topic topic);
  template <class T>
  void subscribe() {
    subscribe(topic_of<T>);
  }
  /// Create the writer of a topic now (idempotent), so readers can match before the first
  /// publish. Per-robot layout: the writer of its own robot's topic (own_robot_id), else of
  /// every robot's topic (targets: the planner's).
  void advertise(Topic topic);
  template <class T>
  void advertise() {
    advertise(topic_of<T>);
  }

  /// Pop the oldest event; waits up to `timeout` for one. False on timeout.
  bool wait(Event& out, std::chrono::milliseconds timeout);
  /// Events queued and not yet taken.
  [[nodiscard]] std::size_t pending() const;

  /// Readers (local ones of this participant included) matched with this Bus's writer of
  /// `topic` (per-robot layout: summed over its writers of the topic); 0 when there is no
  /// writer.
  [[nodiscard]] std::size_t matched_readers(Topic topic) const;
  /// Writers (local ones included) matched with this Bus's reader of `topic` (per-robot
  /// layout: summed over its readers of the topic); 0 when not subscribed.
  [[nodiscard]] std::size_t matched_writers(Topic topic) const;
  /// Wait until matched_readers(topic) >= n (creates the writer first). False on timeout.
  bool wait_for_readers(Topic topic, std::size_t n, std::chrono::milliseconds timeout);
  /// Wait until matched_writers(topic) >= n (creates the reader first). False on timeout.
  bool wait_for_writers(Topic topic, std::size_t n, std::chrono::milliseconds timeout);
  /// Wait until every sample this Bus wrote is acknowledged by every reader matched with its
  /// writer (a reader that leaves meanwhile is no longer waited for), at most `timeout`:
  /// before a process ends, so that its last samples have reached their readers (a deleted
  /// writer cannot repair a loss). False on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);
  /// Wait until at least n remote participants (of the run, see BusOptions::run_id) are
  /// discovered. False on timeout.
  bool wait_for_peers(std::size_t n, std::chrono::milliseconds timeout);
  /// Names of the remote participants (of the run) currently discovered.
  [[nodiscard]] std::vector<std::string> peers() const;
  /// Whether a remote participant of this name (of the run) is currently discovered.
  [[nodiscard]] bool has_peer(std::string_view name) const;
  /// Wait until has_peer(name). False on timeout.
  bool wait_for_peer(std::string_view name, std::chrono::milliseconds timeout);
  /// Whether the participant of this name and incarnation (PeerLost::incarnation; 0: any) is
  /// currently discovered.
  [[nodiscard]] bool has_peer(std::string_view name, std::uint64_t incarnation) const;
  /// Wait until no participant of this name that started before this one is left (see
  /// wait_for_earlier_namesake). False on timeout.
  bool wait_for_earlier_namesakes_gone(std::string_view name, std::chrono::milliseconds timeout);
  /// Wait until a remote participant of this name (of the run) is discovered that started
  /// before this one (BusOptions::start; equal starts: the lower GUID prefix; one that
  /// announces no start, not a Vantage process of this version, counts as earlier). False on
  /// timeout: none, or only later ones (which refuse in their own discovery window).
  bool wait_for_earlier_namesake(std::string_view name, std::chrono::milliseconds timeout);

  /// "" while discovery is consistent, else why this participant cannot take part in its
  /// run: a participant of the run uses the other endpoint discovery ("participant 'world'
  /// of run 'x' uses static endpoint discovery, 'agent/r1' dynamic: ..."), or the run's
  /// first participant announces another static endpoint table ("... has another static
  /// endpoint table than ..."). The first such problem seen (also logged, error). The
  /// process cannot go on: what it needs from that participant would never arrive.
  [[nodiscard]] std::string discovery_problem() const;

  /// Samples refused so far (each also logged, see BusOptions::logger).
  [[nodiscard]] RejectCounters rejects() const;

  /// The name announced: "<participant_name>@<run_id>", or the participant name alone.
  [[nodiscard]] const std::string& participant_name() const;
  /// This participant's incarnation (BusOptions::incarnation, or the one the Bus drew).
  [[nodiscard]] std::uint64_t incarnation() const;
  [[nodiscard]] const std::string& run_id() const;
  [[nodiscard]] int domain() const;
  /// Where the profiles came from: the file path, or "built-in deploy/profiles/localhost.xml".
  [[nodiscard]] const std::string& profile_source() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::dds
