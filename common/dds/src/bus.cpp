#include "vantage/dds/bus.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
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
#include <utility>

#include "disposal_filter.hpp"
#include "peer_table.hpp"
#include "vantage/dds/convert.hpp"
#include "vantage/dds/qos.hpp"
#include "vantage/dds/static_discovery.hpp"
#include "vantage/protocol/run_id.hpp"

namespace vantage::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

/// A secured writer's heartbeat period at least (Bus::Impl::writer_of says why).
const eprosima::fastrtps::Duration_t kSecuredHeartbeatPeriod(0, 20'000'000);

std::size_t index(Topic topic) { return static_cast<std::size_t>(topic); }

/// The participant property that carries a process's incarnation (BusOptions::incarnation).
constexpr const char* kIncarnationProperty = "vantage.incarnation";

std::uint64_t parse_incarnation(const std::string& text) {
  try {
    std::size_t used = 0;
    const unsigned long long value = std::stoull(text, &used);
    return used == text.size() ? value : 0;
  } catch (const std::exception&) {
    return 0;  // a foreign or malformed property: an unknown incarnation
  }
}

std::string guid_text(const rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}

std::string default_participant_name() { return "vantage-" + std::to_string(::getpid()); }

std::string announced_name(const BusOptions& options) {
  const std::string name =
      options.participant_name.empty() ? default_participant_name() : options.participant_name;
  return options.run_id.empty() ? name : announced_participant_name(name, options.run_id);
}

BusOptions with_run_partition(BusOptions options) {
  if (options.partition.empty() && !options.run_id.empty())
    options.partition = run_partition(options.run_id);
  return options;
}

/// The id a sample names as its sender, "" if it names none.
std::string_view sender_id(const RobotSpec& m) { return m.id; }
std::string_view sender_id(const ObservationsMsg& m) { return m.robot_id; }
std::string_view sender_id(const PlanMsg& m) { return m.robot_id; }
std::string_view sender_id(const TargetsMsg& m) { return m.source; }
std::string_view sender_id(const ClockMsg& /*m*/) { return {}; }
std::string_view sender_id(const TruthMsg& /*m*/) { return {}; }
std::string_view sender_id(const DoneMsg& m) { return m.robot_id; }
// The proposal topics are per recipient: the robot a proposal is for is its topic's.
std::string_view sender_id(const ProposalMsg& m) { return m.to_robot_id; }

}  // namespace

const char* to_string(Topic topic) {
  switch (topic) {
    case Topic::robot_description:
      return "robot_description";
    case Topic::observations:
      return "observations";
    case Topic::plan:
      return "plan";
    case Topic::targets:
      return "targets";
    case Topic::clock:
      return "clock";
    case Topic::truth:
      return "truth";
    case Topic::done:
      return "done";
    case Topic::proposal:
      return "proposal";
  }
  return "?";
}

std::string topic_name(Topic topic) { return std::string("vantage/") + to_string(topic); }

std::string topic_name(Topic topic, std::string_view sender) {
  std::string name = topic_name(topic);
  if (!sender.empty()) name.append("/").append(sender);
  return name;
}

bool has_sender_topics(Topic topic) { return topic != Topic::clock && topic != Topic::truth; }

TopicLayout process_topic_layout(bool secure, const std::string& value) {
  if (value.empty()) return secure ? TopicLayout::per_robot : TopicLayout::shared;
  if (value == "per-robot") return TopicLayout::per_robot;
  if (value == "shared" && !secure) return TopicLayout::shared;
  throw std::invalid_argument(
      "VANTAGE_TOPIC_LAYOUT: expected per-robot" + std::string(secure ? "" : " or shared") +
      (secure ? " (secured runs use per-robot topics: the permissions grant no other)" : "") +
      ", got '" + value + "'");
}

RejectCounts RejectCounters::all() const {
  RejectCounts sum;
  for (const RejectCounts& counts : counts_) sum += counts;
  return sum;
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

  explicit Impl(BusOptions opts)
      : options(with_run_partition(std::move(opts))),
        known(options.known_robot_ids, options.known_target_ids),
        name(announced_name(options)),
        source(resolve_profile_source(options).description) {
    if (options.security.enabled()) {
      for (const auto& [peer, identity] : options.authenticated_names) {
        identity_prefixes.emplace(peer,
                                  std::make_pair(identity, authenticated_guid_prefix(identity)));
      }
    }
  }

  ~Impl() override { shutdown(); }

  void start() {
    if (!options.run_id.empty()) {
      if (const std::string problem = run_id_problem(options.run_id); !problem.empty())
        throw std::runtime_error("vantage::dds::Bus: run id '" + printable_id(options.run_id) +
                                 "': " + problem);
    }
    if (options.domain < 0 || options.domain > kMaxDomainId) {
      throw std::runtime_error("vantage::dds::Bus: domain " + std::to_string(options.domain) +
                               " outside 0.." + std::to_string(kMaxDomainId));
    }
    if (per_robot() && options.known_robot_ids.empty()) {
      throw std::runtime_error(
          "vantage::dds::Bus: the per-robot topic layout needs the mission's robot ids "
          "(BusOptions::known_robot_ids)");
    }
    if (!options.own_robot_id.empty() && !options.known_robot_ids.empty() &&
        !known.robot_known(options.own_robot_id)) {
      throw std::runtime_error("vantage::dds::Bus: own robot id '" +
                               printable_id(options.own_robot_id) +
                               "' is not one of the mission's robots");
    }
    if (static_discovery()) {
      try {
        static_table = static_endpoint_table(options);
      } catch (const std::invalid_argument& error) {
        throw std::runtime_error("vantage::dds::Bus: " + std::string(error.what()));
      }
      own_static = find_participant(static_table, name);
      if (own_static == nullptr) {
        throw std::runtime_error(
            "vantage::dds::Bus: static endpoint discovery: participant '" + printable_id(name) +
            "' is not one of the run's participants (BusOptions::run_participants)");
      }
    }
    if (!options.start) options.start = start_key_now();
    fdds::DomainParticipantQos qos = participant_qos(options, name);
    if (options.incarnation == 0) options.incarnation = new_incarnation();
    // Announced in discovery: a peer's PeerLost says which process of a name left.
    qos.properties().properties().emplace_back(kIncarnationProperty,
                                               std::to_string(options.incarnation), true);
    for (const auto& property : qos.properties().properties())
      if (property.name() == kStaticTableProperty) own_table_fingerprint = property.value();
    if (secured()) {
      for (auto& transport : qos.transport().user_transports)
        transport = disposal_filter(
            transport, authenticated,
            [this](const AuthenticatedPrefixes::Prefix& prefix) { note_dropped_disposal(prefix); });
    }
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    // The participant listener only handles discovery: data and matching statuses go to the
    // endpoint listeners.
    participant = factory->create_participant(options.domain, qos, this, fdds::StatusMask::none());
    if (participant == nullptr) {
      throw failure("create the DDS participant on domain " + std::to_string(options.domain) +
                    (options.security.enabled()
                         ? " (with DDS Security: are the certificate, key and permissions "
                           "of one identity, and signed by the same CA?)"
                         : "") +
                    (static_discovery()
                         ? " (with static endpoint discovery: Fast DDS refused its XML)"
                         : ""));
    }
    own_prefix = participant->guid().guidPrefix;
    options.logger.debug(
        "DDS participant '" + name + "' on domain " + std::to_string(options.domain) +
        ", profiles " + source + (options.security.enabled() ? ", DDS Security" : "") +
        (static_discovery() ? ", static endpoint discovery (table " + own_table_fingerprint + ")"
                            : ""));

    fdds::PublisherQos publisher_qos = participant->get_default_publisher_qos();
    fdds::SubscriberQos subscriber_qos = participant->get_default_subscriber_qos();
    if (!options.partition.empty()) {
      publisher_qos.partition().push_back(options.partition.c_str());
      subscriber_qos.partition().push_back(options.partition.c_str());
    }
    publisher = participant->create_publisher(publisher_qos);
    if (publisher == nullptr) throw failure("create the DDS publisher");
    subscriber = participant->create_subscriber(subscriber_qos);
    if (subscriber == nullptr) throw failure("create the DDS subscriber");

    for (Topic topic : options.publications) advertise(topic);
    for (Topic topic : options.subscriptions) subscribe(topic);
  }

  void shutdown() noexcept {
    {
      std::lock_guard lock(state_mutex);
      closing = true;
    }
    if (participant == nullptr) return;
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (participant->delete_contained_entities() != ReturnCode::RETCODE_OK) {
      options.logger.error("vantage::dds::Bus: could not delete the DDS entities of participant '" +
                           name + "'");
    }
    if (factory->delete_participant(participant) != ReturnCode::RETCODE_OK) {
      options.logger.error("vantage::dds::Bus: could not delete DDS participant '" + name + "'");
    }
    participant = nullptr;
  }

  std::runtime_error failure(const std::string& what) const {
    return std::runtime_error("vantage::dds::Bus (participant '" + name + "', domain " +
                              std::to_string(options.domain) + ", profiles " + source +
                              "): failed to " + what);
  }

  [[nodiscard]] bool per_robot() const { return options.topic_layout == TopicLayout::per_robot; }
  [[nodiscard]] bool static_discovery() const {
    return options.endpoint_discovery == EndpointDiscovery::static_table;
  }

  /// Static endpoint discovery: the user id of a local endpoint from the table (the others
  /// know it only by that id). An endpoint not in the table could never match anyone:
  /// refused. Dynamic discovery: leaves the QoS as it is.
  template <class EndpointQos>
  void set_static_user_id(EndpointQos& qos, const Channel& channel, EndpointKind kind) const {
    if (own_static == nullptr) return;
    const std::optional<std::int16_t> id = own_static->user_id(channel.topic, channel.sender, kind);
    if (!id) {
      throw failure(
          std::string("create the data ") + (kind == EndpointKind::writer ? "writer" : "reader") +
          " of " + topic_name(channel.topic, channel.sender) +
          ": static endpoint discovery, and the run's table gives '" + printable_id(name) +
          "' no " + (kind == EndpointKind::writer ? "writer" : "reader") + " of that topic");
    }
    qos.endpoint().user_defined_id = *id;
  }

  /// The senders whose topics this Bus writes for `topic` before any sample names one
  /// (advertise), and those it reads (static_discovery.hpp).
  std::vector<std::string> writer_senders(Topic topic) const {
    return dds::writer_senders(topic, options.topic_layout, options.own_robot_id,
                               options.known_robot_ids);
  }
  std::vector<std::string> reader_senders(Topic topic) const {
    return dds::reader_senders(topic, options.topic_layout, options.own_robot_id,
                               options.known_robot_ids);
  }

  /// The sender topic a sample of `sender` goes to (per-robot layout; "" when shared).
  /// Throws std::invalid_argument when this Bus may not write it.
  std::string writer_sender(Topic topic, std::string_view sender) const {
    if (topic == Topic::proposal) {  // per recipient in every layout: any other robot's
      if (sender == options.own_robot_id || !known.robot_known(sender))
        throw std::invalid_argument("vantage::dds::Bus::publish: no proposal topic of '" +
                                    printable_id(sender) + "' for the Bus of '" +
                                    printable_id(options.own_robot_id) + "'");
      return std::string(sender);
    }
    if (!per_robot() || !has_sender_topics(topic)) return {};
    if (!options.own_robot_id.empty() && sender != options.own_robot_id) {
      throw std::invalid_argument("vantage::dds::Bus::publish: the Bus of robot '" +
                                  options.own_robot_id + "' cannot publish a " + to_string(topic) +
                                  " sample of '" + printable_id(sender) + "' (per-robot topics)");
    }
    const bool known_sender =
        known.robot_known(sender) || (topic == Topic::targets && sender == kPlannerSender);
    if (!known_sender) {
      throw std::invalid_argument("vantage::dds::Bus::publish: no " +
                                  std::string(to_string(topic)) + " topic for sender '" +
                                  printable_id(sender) + "' (per-robot topics)");
    }
    return std::string(sender);
  }

  // --- entities (entities_mutex held) ---

  Channel& ensure_channel(Topic topic, const std::string& sender) {
    Slot& slot = slots[index(topic)];
    if (const auto it = slot.channels.find(sender); it != slot.channels.end()) return *it->second;
    if (!slot.registered) {
      slot.type = make_type_support(topic);
      if (slot.type.register_type(participant) != ReturnCode::RETCODE_OK) {
        throw failure("register type " + slot.type.get_type_name());
      }
      slot.registered = true;
    }
    auto channel = std::make_unique<Channel>();
    channel->impl = this;
    channel->slot = &slot;
    channel->topic = topic;
    channel->sender = sender;
    channel->writer_listener.channel = channel.get();
    channel->reader_listener.channel = channel.get();
    const std::string dds_name = topic_name(topic, sender);
    channel->dds_topic =
        participant->create_topic(dds_name, slot.type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (channel->dds_topic == nullptr) throw failure("create topic " + dds_name + access_hint());
    return *slot.channels.emplace(sender, std::move(channel)).first->second;
  }

  /// With DDS Security a refused entity is usually one the permissions do not grant.
  std::string access_hint() const {
    return options.security.enabled() ? " (not granted by this identity's permissions?)" : "";
  }

  fdds::DataWriter* writer_of(Channel& channel) {
    if (channel.writer != nullptr) return channel.writer;
    fdds::DataWriterQos qos;
    try {
      qos = writer_qos(*publisher, channel.topic);
    } catch (const std::runtime_error& error) {
      throw failure(std::string("find the writer QoS: ") + error.what());
    }
    // Secured, a reader cannot acknowledge until its pair's key exchange has completed, and
    // the profile's heartbeats to it meanwhile (2 ms then: 500 a second per writer and
    // reader) overflowed the sockets of a 16-robot start-up (docs/protocol.md, "Security").
    if (secured()) {
      auto& period = qos.reliable_writer_qos().times.heartbeatPeriod;
      period = std::max(period, kSecuredHeartbeatPeriod);
    }
    set_static_user_id(qos, channel, EndpointKind::writer);
    channel.writer = publisher->create_datawriter(channel.dds_topic, qos, &channel.writer_listener,
                                                  fdds::StatusMask::publication_matched());
    if (channel.writer == nullptr) {
      throw failure("create the data writer of " + topic_name(channel.topic, channel.sender) +
                    access_hint());
    }
    return channel.writer;
  }

  void advertise(Topic topic) {
    std::lock_guard lock(entities_mutex);
    for (const std::string& sender : writer_senders(topic))
      writer_of(ensure_channel(topic, sender));
  }

  fdds::DataWriter* writer_for(Topic topic, const std::string& sender) {
    std::lock_guard lock(entities_mutex);
    return writer_of(ensure_channel(topic, sender));
  }

  void subscribe(Topic topic) {
    std::lock_guard lock(entities_mutex);
    for (const std::string& sender : reader_senders(topic)) {
      Channel& channel = ensure_channel(topic, sender);
      if (channel.reader != nullptr) continue;
      fdds::DataReaderQos qos;
      try {
        qos = reader_qos(*subscriber, topic);
      } catch (const std::runtime_error& error) {
        throw failure(std::string("find the reader QoS: ") + error.what());
      }
      set_static_user_id(qos, channel, EndpointKind::reader);
      fdds::StatusMask mask = fdds::StatusMask::data_available();
      mask << fdds::StatusMask::subscription_matched();
      channel.reader =
          subscriber->create_datareader(channel.dds_topic, qos, &channel.reader_listener, mask);
      if (channel.reader == nullptr) {
        throw failure("create the data reader of " + topic_name(topic, sender) + access_hint());
      }
    }
  }

  // --- publishing ---

  template <class Core>
  void publish(const Core& msg) {
    constexpr Topic topic = topic_of<Core>;
    if (auto bad = validate(msg)) {
      throw std::invalid_argument("vantage::dds::Bus::publish: invalid " +
                                  std::string(to_string(topic)) + " message: " + bad->detail);
    }
    fdds::DataWriter* writer = writer_for(topic, writer_sender(topic, sender_id(msg)));
    idl_t<Core> sample = to_idl(msg);
    if (!writer->write(&sample)) throw failure("write a sample on " + topic_name(topic));
  }

  // --- receiving (Fast DDS threads) ---

  void drain(const Channel& channel, fdds::DataReader* reader) {
    switch (channel.topic) {
      case Topic::robot_description:
        return drain_as<RobotSpec>(channel, reader);
      case Topic::observations:
        return drain_as<ObservationsMsg>(channel, reader);
      case Topic::plan:
        return drain_as<PlanMsg>(channel, reader);
      case Topic::targets:
        return drain_as<TargetsMsg>(channel, reader);
      case Topic::clock:
        return drain_as<ClockMsg>(channel, reader);
      case Topic::truth:
        return drain_as<TruthMsg>(channel, reader);
      case Topic::done:
        return drain_as<DoneMsg>(channel, reader);
      case Topic::proposal:
        return drain_as<ProposalMsg>(channel, reader);
    }
  }

  template <class Core>
  void drain_as(const Channel& channel, fdds::DataReader* reader) {
    constexpr Topic topic = topic_of<Core>;
    idl_t<Core> sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;  // dispose / unregister notifications
      if (from_another_run(info)) continue;
      Core msg = from_idl(sample);
      if (auto bad = validate(msg, known)) {
        reject(topic, *bad, origin(sender_id(msg), info));
        continue;
      }
      // Per-robot layout: the permissions let only the sender's identity write its topic,
      // so a sample naming another sender is one identity speaking for another.
      if (!channel.sender.empty() && sender_id(msg) != channel.sender) {
        reject(topic,
               {RejectReason::unexpected_sender, "names '" + printable_id(sender_id(msg)) +
                                                     "' on " + topic_name(topic, channel.sender) +
                                                     ", the topic of '" + channel.sender + "'"},
               origin(sender_id(msg), info));
        continue;
      }
      std::lock_guard lock(state_mutex);
      if (closing) return;
      queue.emplace_back(std::in_place_type<Core>, std::move(msg));
      state_cv.notify_all();
    }
  }

  /// Static endpoint discovery only: whether the writer of a sample is a participant of
  /// another run on this domain. Fast DDS 2.9 describes a remote endpoint by the static XML
  /// entry of its user id, whoever announced it, so an endpoint of another run with one of
  /// our ids looks to be in this run's partition and matches: the partitions that keep runs
  /// apart with dynamic discovery do not. Runs have id ranges of their own
  /// (static_user_id), but two run ids may hash to one range; their samples are dropped
  /// here (the first of each participant logged, warn).
  bool from_another_run(const fdds::SampleInfo& info) {
    if (!static_discovery()) return false;
    const rtps::GuidPrefix_t writer = rtps::iHandle2GUID(info.publication_handle).guidPrefix;
    std::string warning;
    {
      std::lock_guard lock(state_mutex);
      const auto it = foreign_peers.find(writer);
      if (it == foreign_peers.end()) return false;
      if (it->second.warned) return true;
      it->second.warned = true;
      warning = "dropping the samples of participant '" + printable_id(it->second.name) +
                "', of another run on DDS domain " + std::to_string(options.domain) +
                " (its run id shares this run's static endpoint ids; give each run its own domain)";
    }
    options.logger.warn(warning);
    return true;
  }

  /// Who sent a sample, for the log: the id it names, else the writer's participant.
  std::string origin(std::string_view id, const fdds::SampleInfo& info) {
    if (!id.empty()) return printable_id(id);
    const rtps::GUID_t writer = rtps::iHandle2GUID(info.publication_handle);
    if (writer.guidPrefix == own_prefix) return "participant '" + name + "'";
    std::lock_guard lock(state_mutex);
    const std::string* announced = peers.announced_name(writer.guidPrefix);
    return announced == nullptr ? std::string("an unknown participant")
                                : "participant '" + *announced + "'";
  }

  void reject(Topic topic, const Rejection& rejection, const std::string& from) {
    {
      std::lock_guard lock(state_mutex);
      rejects.add(topic, rejection.reason);
    }
    // Logged outside the lock: the sink has its own, and listeners must not wait on it.
    options.logger.warn(
        rejection_line(std::string(to_string(topic)) + " sample from " + from, rejection));
  }

  /// A channel's matched count changed: keep it and the slot's sum over channels.
  void set_matched(std::size_t& counter, std::size_t& sum, int current_count) {
    std::lock_guard lock(state_mutex);
    const std::size_t now = current_count < 0 ? 0 : static_cast<std::size_t>(current_count);
    sum = sum - counter + now;
    counter = now;
    state_cv.notify_all();
  }

  /// The identity a peer announcing this name must be authenticated as, if it is one of
  /// BusOptions::authenticated_names and its GUID prefix is not that identity's; else null.
  /// (Fast DDS 2.9 reports participants it did not authenticate to the listener too.)
  [[nodiscard]] const std::string* impersonated(const std::string& peer,
                                                const rtps::GuidPrefix_t& prefix) const {
    // Matched on the name within our run (participants announce `name@run id`).
    const std::optional<std::string> seen = peers.seen_as(peer);
    if (!seen) return nullptr;  // of another run, or of none: never reported anyway
    const auto it = identity_prefixes.find(*seen);
    if (it == identity_prefixes.end()) return nullptr;
    const auto& [identity, expected] = it->second;
    return std::equal(expected.begin(), expected.end(), prefix.value) ? nullptr : &identity;
  }

  /// DDS Security reports the outcome of a remote participant's authentication by its GUID
  /// (docs/protocol.md, "Security"): only an AUTHORIZED one becomes a peer of a secured Bus.
  void onParticipantAuthentication(fdds::DomainParticipant* /*participant*/,
                                   rtps::ParticipantAuthenticationInfo&& info) override {
    const rtps::GuidPrefix_t prefix = info.guid.guidPrefix;
    const bool authorized =
        info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
    options.logger.debug("DDS Security " +
                         std::string(authorized ? "authenticated" : "did not authenticate") +
                         " participant " + guid_text(prefix));
    std::string seen_again;
    {
      std::lock_guard lock(state_mutex);
      // An UNAUTHORIZED report may be of an impostor using an authenticated peer's GUID: it
      // changes nothing for the peer authenticated under that GUID.
      if (!authorized) return;
      authorized_prefixes.insert(prefix);
      authenticated->add(to_prefix(prefix));
      if (const auto held = held_losses.find(prefix); held != held_losses.end()) {
        held_losses.erase(held);
        if (const std::string* announced = peers.announced_name(prefix)) seen_again = *announced;
      } else if (const auto it = announcements.find(prefix); it != announcements.end()) {
        admit_locked(prefix, it->second);
      }
      state_cv.notify_all();
    }
    if (!seen_again.empty())
      options.logger.info("'" + printable_id(seen_again) +
                          "' authenticated again after DDS removed it: it was not lost");
  }

  void on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const rtps::GuidPrefix_t prefix = info.info.m_guid.guidPrefix;
    const std::string peer = info.info.m_participantName.to_string();
    const bool discovered = info.status == Status::DISCOVERED_PARTICIPANT ||
                            info.status == Status::CHANGED_QOS_PARTICIPANT;
    if (const std::string* identity = discovered ? impersonated(peer, prefix) : nullptr) {
      if (info.status == Status::DISCOVERED_PARTICIPANT) {
        options.logger.warn("a participant announcing the name '" + printable_id(peer) +
                            "' is not authenticated as '" + *identity + "': not taken for it");
      }
      return;
    }
    if (discovered) {
      if (const std::optional<Mismatch> mismatch = discovery_mismatch(peer, info.info))
        note_discovery_mismatch(peer, *mismatch);
    }
    std::uint64_t incarnation = 0;
    if (discovered) {
      for (const auto& property : info.info.m_properties)
        if (property.first() == kIncarnationProperty)
          incarnation = parse_incarnation(property.second());
    }
    std::lock_guard lock(state_mutex);
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT:
      case Status::CHANGED_QOS_PARTICIPANT:
        if (secured()) {
          // Announced in the clear, by whoever uses the GUID: a peer only once DDS Security
          // authenticated the GUID (onParticipantAuthentication), under the name it had then.
          announcements[prefix] = Announcement{peer, incarnation, announced_start(info.info)};
          // Every Vantage participant announces kParticipantLease: another lease for the GUID
          // is someone else's announcement, and a drop that follows may be its doing.
          if (info.info.m_leaseDuration !=
              eprosima::fastrtps::Duration_t(kParticipantLease.count() / 1e3))
            lease_changed.insert(prefix);
          else
            lease_changed.erase(prefix);
          if (authorized_prefixes.count(prefix) != 0 && !peers.contains(prefix))
            admit_locked(prefix, announcements[prefix]);
          break;
        }
        admit_locked(prefix, Announcement{peer, incarnation, announced_start(info.info)});
        // Before any of its endpoints matches (Fast DDS reports the participant first).
        if (static_discovery() && !peers.seen_as(peer))
          foreign_peers.try_emplace(prefix, ForeignPeer{peer, false});
        break;
      case Status::REMOVED_PARTICIPANT:
      case Status::DROPPED_PARTICIPANT:
        // A process that died (its lease expired, it did not leave): what a process started
        // again at once waits for (Bus::wait_for_earlier_namesakes_gone).
        if (info.status == Status::DROPPED_PARTICIPANT) {
          if (const std::string* announced = peers.announced_name(prefix))
            if (const std::optional<std::string> seen = peers.seen_as(*announced))
              ++departures[*seen];
        }
        if (secured()) {
          authorized_prefixes.erase(prefix);
          authenticated->remove(to_prefix(prefix));
          announcements.erase(prefix);
          options.logger.debug(
              "DDS " +
              std::string(info.status == Status::REMOVED_PARTICIPANT ? "removed" : "dropped") +
              " participant " + guid_text(prefix) + " '" + printable_id(peer) + "'");
          // Anyone can dispose of a GUID announced in the clear (the transport filter drops
          // such disposals of authenticated peers), or announce a shorter lease for it: such a
          // peer is lost only when it is not authenticated again within a lease. Dropped with
          // the lease it announced, it was silent for that lease: lost now.
          const bool changed = lease_changed.erase(prefix) != 0;
          if (!peers.contains(prefix)) return;
          if (info.status == Status::DROPPED_PARTICIPANT && !changed) {
            lose_locked(prefix, {});
            break;
          }
          held_losses.try_emplace(prefix, std::chrono::steady_clock::now() + kSecuredLossHold);
          return;
        }
        lose_locked(prefix, peer);
        break;
    }
    state_cv.notify_all();
  }

  [[nodiscard]] bool secured() const { return options.security.enabled(); }

  static AuthenticatedPrefixes::Prefix to_prefix(const rtps::GuidPrefix_t& prefix) {
    AuthenticatedPrefixes::Prefix out{};
    std::copy(prefix.value, prefix.value + out.size(), out.begin());
    return out;
  }

  /// The transport filter dropped an unprotected disposal of an authenticated peer's GUID
  /// (Fast DDS thread): logged once per GUID.
  void note_dropped_disposal(const AuthenticatedPrefixes::Prefix& bytes) {
    rtps::GuidPrefix_t prefix;
    std::copy(bytes.begin(), bytes.end(), prefix.value);
    std::string peer;
    {
      std::lock_guard lock(state_mutex);
      if (!warned_disposals.insert(prefix).second) return;
      const std::string* announced = peers.announced_name(prefix);
      peer = announced == nullptr ? "?" : *announced;
    }
    // Also what a secured peer's own clean exit looks like, so no warning: a debug line.
    options.logger.debug(
        "dropped an unprotected disposal of the authenticated participant '" + printable_id(peer) +
        "' (GUID prefix " + guid_text(prefix) +
        "): its own exit, or a participant without its keys using its GUID; it is lost when its "
        "lease expires");
  }

  /// A remote participant becomes a peer (state_mutex held); a known one takes the new
  /// announcement (unsecured: a secured peer keeps what it announced when it was
  /// authenticated).
  void admit_locked(const rtps::GuidPrefix_t& prefix, const Announcement& announced) {
    peers.admit(prefix, announced, secured());
  }

  /// A peer left (state_mutex held): the PeerLost of its name if the run counted on it.
  void lose_locked(const rtps::GuidPrefix_t& prefix, const std::string& peer) {
    const std::optional<PeerTable::Left> left = peers.remove(prefix, peer);
    if (!left) return;  // already reported
    // The run counts on the first-started process of a name (PeerTable::oldest_of_name): a
    // later one leaving while it is there (a second one refusing to start) is no loss; the
    // first one leaving is, even when another is already there (the same program started
    // again at once, a new incarnation: docs/protocol.md, "Liveness").
    if (left->counted_on && !closing)
      queue.emplace_back(PeerLost{*left->name, left->incarnation, peers.count(*left->name)});
  }

  /// Secured: the held losses whose peer was not authenticated again in time become losses
  /// (state_mutex held). Returns when the next one is due.
  std::optional<std::chrono::steady_clock::time_point> release_held_losses_locked() {
    const auto now = std::chrono::steady_clock::now();
    std::optional<std::chrono::steady_clock::time_point> next;
    for (auto it = held_losses.begin(); it != held_losses.end();) {
      if (it->second <= now) {
        lose_locked(it->first, {});
        it = held_losses.erase(it);
      } else {
        if (!next || it->second < *next) next = it->second;
        ++it;
      }
    }
    return next;
  }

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
                                             const rtps::ParticipantProxyData& data) const {
    const std::optional<std::string> seen = peers.seen_as(peer);
    if (!seen) return std::nullopt;
    const std::string who =
        "participant '" + printable_id(*seen) + "'" +
        (options.run_id.empty() ? "" : " of run '" + printable_id(options.run_id) + "'");
    constexpr rtps::BuiltinEndpointSet_t kSedp =
        DISC_BUILTIN_ENDPOINT_PUBLICATION_ANNOUNCER | DISC_BUILTIN_ENDPOINT_SUBSCRIPTION_ANNOUNCER;
    const bool peer_dynamic = (data.m_availableBuiltinEndpoints & kSedp) != 0;
    const bool dynamic_here = !static_discovery();
    if (peer_dynamic != dynamic_here) {
      return Mismatch{
          true, who + " uses " + (peer_dynamic ? "dynamic" : "static") + " endpoint discovery, '" +
                    printable_id(name) + "' " + to_string(options.endpoint_discovery) +
                    ": every process of a run must use the same (VANTAGE_DDS_DISCOVERY=static for "
                    "all of them, or for none)"};
    }
    if (dynamic_here) return std::nullopt;
    std::string table;
    for (const auto& property : data.m_properties)
      if (property.first() == kStaticTableProperty) table = property.second();
    if (table == own_table_fingerprint) return std::nullopt;
    const bool leader =
        !options.run_participants.empty() && *seen == options.run_participants.front().name;
    return Mismatch{
        leader, who + " has another static endpoint table than '" + printable_id(name) +
                    "' (fingerprint " + (table.empty() ? "none" : table) + ", here " +
                    own_table_fingerprint +
                    "): started with another scenario (other robots) or from "
                    "another build" +
                    (leader ? ", so what this run sends cannot reach this process"
                            : "; not taken into the run (its endpoints do not all match here)")};
  }

  void note_discovery_mismatch(const std::string& peer, const Mismatch& mismatch) {
    {
      std::lock_guard lock(state_mutex);
      if (!mismatch.fatal) {
        if (!warned_mismatched.insert(peer).second) return;  // once per name
      } else {
        if (!discovery_problem.empty()) return;
        discovery_problem = mismatch.message;
        state_cv.notify_all();
      }
    }
    if (mismatch.fatal) {
      options.logger.error(mismatch.message);
    } else {
      options.logger.warn(mismatch.message);
    }
  }

  static std::optional<StartKey> announced_start(const rtps::ParticipantProxyData& data) {
    for (const auto& property : data.m_properties)
      if (property.first() == kStartKeyProperty) return parse_start_key(property.second());
    return std::nullopt;
  }

  /// Whether a remote participant named `peer` (of our run) started before this one (see
  /// Bus::wait_for_earlier_namesake; state_mutex held).
  bool earlier_namesake_locked(std::string_view peer) const {
    return peers.earlier_namesake(peer, *options.start, own_prefix);
  }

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

Bus::Bus(BusOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  impl_->start();  // on failure ~Impl deletes whatever was created
}

Bus::~Bus() = default;

void Bus::publish(const RobotSpec& description) { impl_->publish(description); }
void Bus::publish(const ObservationsMsg& msg) { impl_->publish(msg); }
void Bus::publish(const PlanMsg& msg) { impl_->publish(msg); }
void Bus::publish(const TargetsMsg& msg) { impl_->publish(msg); }
void Bus::publish(const ClockMsg& msg) { impl_->publish(msg); }
void Bus::publish(const TruthMsg& msg) { impl_->publish(msg); }
void Bus::publish(const DoneMsg& msg) { impl_->publish(msg); }
void Bus::publish(const ProposalMsg& msg) { impl_->publish(msg); }

void Bus::subscribe(Topic topic) { impl_->subscribe(topic); }
void Bus::advertise(Topic topic) { impl_->advertise(topic); }

bool Bus::wait(Event& out, std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->state_mutex);
  if (!impl_->wait_until(lock, timeout, [this] { return !impl_->queue.empty(); })) return false;
  out = std::move(impl_->queue.front());
  impl_->queue.pop_front();
  return true;
}

std::size_t Bus::pending() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->queue.size();
}

std::size_t Bus::matched_readers(Topic topic) const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->slots[index(topic)].matched_readers;
}

std::size_t Bus::matched_writers(Topic topic) const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->slots[index(topic)].matched_writers;
}

bool Bus::wait_for_readers(Topic topic, std::size_t n, std::chrono::milliseconds timeout) {
  impl_->advertise(topic);
  const auto& slot = impl_->slots[index(topic)];
  return impl_->wait_until(timeout, [&] { return slot.matched_readers >= n; });
}

bool Bus::wait_for_writers(Topic topic, std::size_t n, std::chrono::milliseconds timeout) {
  impl_->subscribe(topic);
  const auto& slot = impl_->slots[index(topic)];
  return impl_->wait_until(timeout, [&] { return slot.matched_writers >= n; });
}

bool Bus::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  std::vector<fdds::DataWriter*> writers;
  {
    std::lock_guard lock(impl_->entities_mutex);
    for (const auto& slot : impl_->slots)
      for (const auto& [sender, channel] : slot.channels)
        if (channel->writer != nullptr) writers.push_back(channel->writer);
  }
  const auto until = std::chrono::steady_clock::now() + timeout;
  bool acknowledged = true;
  for (fdds::DataWriter* writer : writers) {
    const auto left = std::max(std::chrono::steady_clock::duration::zero(),
                               until - std::chrono::steady_clock::now());
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
    // A reader that leaves meanwhile is unmatched, and no longer waited for.
    acknowledged = writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
                       static_cast<std::int32_t>(ns / 1000000000),
                       static_cast<std::uint32_t>(ns % 1000000000))) == ReturnCode::RETCODE_OK &&
                   acknowledged;
  }
  return acknowledged;
}

bool Bus::wait_for_peers(std::size_t n, std::chrono::milliseconds timeout) {
  return impl_->wait_until(timeout, [&] { return impl_->peers.names().size() >= n; });
}

std::vector<std::string> Bus::peers() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->peers.names();
}

bool Bus::has_peer(std::string_view name) const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->peers.has(name);
}

bool Bus::wait_for_peer(std::string_view name, std::chrono::milliseconds timeout) {
  return impl_->wait_until(timeout, [&] { return impl_->peers.has(name); });
}

bool Bus::has_peer(std::string_view name, std::uint64_t incarnation) const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->peers.has_incarnation(name, incarnation);
}

bool Bus::wait_for_earlier_namesakes_gone(std::string_view name,
                                          std::chrono::milliseconds timeout) {
  // Gone means died: a participant of the name whose lease expired while we waited (one that
  // left cleanly finished its part, e.g. the run it was in ended), and no earlier one left.
  std::uint64_t before = 0;
  {
    std::lock_guard lock(impl_->state_mutex);
    if (const auto it = impl_->departures.find(std::string(name)); it != impl_->departures.end())
      before = it->second;
  }
  return impl_->wait_until(timeout, [&] {
    const auto it = impl_->departures.find(std::string(name));
    const bool someone_left = it != impl_->departures.end() && it->second > before;
    return someone_left && !impl_->earlier_namesake_locked(name);
  });
}

bool Bus::wait_for_earlier_namesake(std::string_view name, std::chrono::milliseconds timeout) {
  return impl_->wait_until(timeout, [&] { return impl_->earlier_namesake_locked(name); });
}

RejectCounters Bus::rejects() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->rejects;
}

std::string Bus::discovery_problem() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->discovery_problem;
}

const std::string& Bus::participant_name() const { return impl_->name; }
std::uint64_t Bus::incarnation() const { return impl_->options.incarnation; }
const std::string& Bus::run_id() const { return impl_->options.run_id; }
int Bus::domain() const { return impl_->options.domain; }
const std::string& Bus::profile_source() const { return impl_->source; }

}  // namespace vantage::dds
