#include "vantage/dds/bus.hpp"

#include <unistd.h>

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
#include <stdexcept>
#include <utility>

#include "vantage/core/run_id.hpp"
#include "vantage/dds/convert.hpp"
#include "vantage/dds/qos.hpp"

namespace vantage::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

std::size_t index(Topic topic) { return static_cast<std::size_t>(topic); }

std::string default_participant_name() { return "vantage-" + std::to_string(::getpid()); }

std::string announced_name(const BusOptions& options) {
  const std::string name = options.participant_name.empty() ? default_participant_name() : options.participant_name;
  return options.run_id.empty() ? name : announced_participant_name(name, options.run_id);
}

BusOptions with_run_partition(BusOptions options) {
  if (options.partition.empty() && !options.run_id.empty()) options.partition = run_partition(options.run_id);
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

}  // namespace

const char* to_string(Topic topic) {
  switch (topic) {
    case Topic::robot_description: return "robot_description";
    case Topic::observations: return "observations";
    case Topic::plan: return "plan";
    case Topic::targets: return "targets";
    case Topic::clock: return "clock";
    case Topic::truth: return "truth";
    case Topic::done: return "done";
  }
  return "?";
}

std::string topic_name(Topic topic) { return std::string("vantage/") + to_string(topic); }

RejectCounts RejectCounters::all() const {
  RejectCounts sum;
  for (const RejectCounts& counts : counts_) sum += counts;
  return sum;
}

// Locking: `state_mutex` guards the queue, counters, peers and matched counts; it is taken
// briefly by the Fast DDS listener threads and never held across a DDS call.
// `entities_mutex` serialises entity creation (never taken by listeners).
struct Bus::Impl final : public fdds::DomainParticipantListener {
  struct WriterListener final : public fdds::DataWriterListener {
    Impl* impl = nullptr;
    Topic topic = Topic::clock;
    void on_publication_matched(fdds::DataWriter* /*writer*/,
                                const fdds::PublicationMatchedStatus& status) override {
      impl->set_matched(impl->slots[index(topic)].matched_readers, status.current_count);
    }
  };

  struct ReaderListener final : public fdds::DataReaderListener {
    Impl* impl = nullptr;
    Topic topic = Topic::clock;
    void on_subscription_matched(fdds::DataReader* /*reader*/,
                                 const fdds::SubscriptionMatchedStatus& status) override {
      impl->set_matched(impl->slots[index(topic)].matched_writers, status.current_count);
    }
    void on_data_available(fdds::DataReader* reader) override { impl->drain(topic, reader); }
  };

  struct Slot {
    fdds::TypeSupport type;
    fdds::Topic* topic = nullptr;
    fdds::DataWriter* writer = nullptr;
    fdds::DataReader* reader = nullptr;
    std::size_t matched_readers = 0;  // guarded by state_mutex
    std::size_t matched_writers = 0;  // guarded by state_mutex
    WriterListener writer_listener;
    ReaderListener reader_listener;
  };

  explicit Impl(BusOptions opts)
      : options(with_run_partition(std::move(opts))),
        known(options.known_robot_ids, options.known_target_ids),
        name(announced_name(options)),
        source(resolve_profile_source(options).description) {
    for (Topic topic : kAllTopics) {
      Slot& slot = slots[index(topic)];
      slot.writer_listener.impl = this;
      slot.writer_listener.topic = topic;
      slot.reader_listener.impl = this;
      slot.reader_listener.topic = topic;
    }
  }

  ~Impl() override { shutdown(); }

  void start() {
    if (!options.run_id.empty()) {
      if (const std::string problem = run_id_problem(options.run_id); !problem.empty())
        throw std::runtime_error("vantage::dds::Bus: run id '" + printable_id(options.run_id) + "': " + problem);
    }
    if (options.domain < 0 || options.domain > kMaxDomainId) {
      throw std::runtime_error("vantage::dds::Bus: domain " + std::to_string(options.domain) +
                               " outside 0.." + std::to_string(kMaxDomainId));
    }
    const fdds::DomainParticipantQos qos = participant_qos(options, name);
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    // The participant listener only handles discovery: data and matching statuses go to the
    // endpoint listeners.
    participant = factory->create_participant(options.domain, qos, this, fdds::StatusMask::none());
    if (participant == nullptr) {
      throw failure("create the DDS participant on domain " + std::to_string(options.domain));
    }
    own_prefix = participant->guid().guidPrefix;
    options.logger.debug("DDS participant '" + name + "' on domain " + std::to_string(options.domain) +
                         ", profiles " + source);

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
      options.logger.error("vantage::dds::Bus: could not delete the DDS entities of participant '" + name + "'");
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

  // --- entities (entities_mutex held) ---

  fdds::Topic* ensure_topic(Topic topic) {
    Slot& slot = slots[index(topic)];
    if (slot.topic != nullptr) return slot.topic;
    slot.type = make_type_support(topic);
    if (slot.type.register_type(participant) != ReturnCode::RETCODE_OK) {
      throw failure("register type " + slot.type.get_type_name());
    }
    slot.topic =
        participant->create_topic(topic_name(topic), slot.type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (slot.topic == nullptr) throw failure("create topic " + topic_name(topic));
    return slot.topic;
  }

  fdds::DataWriter* advertise(Topic topic) {
    std::lock_guard lock(entities_mutex);
    Slot& slot = slots[index(topic)];
    if (slot.writer != nullptr) return slot.writer;
    fdds::Topic* dds_topic = ensure_topic(topic);
    fdds::DataWriterQos qos;
    try {
      qos = writer_qos(*publisher, topic);
    } catch (const std::runtime_error& error) {
      throw failure(std::string("find the writer QoS: ") + error.what());
    }
    fdds::DataWriter* writer = publisher->create_datawriter(dds_topic, qos, &slot.writer_listener,
                                                            fdds::StatusMask::publication_matched());
    if (writer == nullptr) throw failure("create the data writer of " + topic_name(topic));
    slot.writer = writer;
    return writer;
  }

  void subscribe(Topic topic) {
    std::lock_guard lock(entities_mutex);
    Slot& slot = slots[index(topic)];
    if (slot.reader != nullptr) return;
    fdds::Topic* dds_topic = ensure_topic(topic);
    fdds::DataReaderQos qos;
    try {
      qos = reader_qos(*subscriber, topic);
    } catch (const std::runtime_error& error) {
      throw failure(std::string("find the reader QoS: ") + error.what());
    }
    fdds::StatusMask mask = fdds::StatusMask::data_available();
    mask << fdds::StatusMask::subscription_matched();
    fdds::DataReader* reader =
        subscriber->create_datareader(dds_topic, qos, &slot.reader_listener, mask);
    if (reader == nullptr) throw failure("create the data reader of " + topic_name(topic));
    slot.reader = reader;
  }

  // --- publishing ---

  template <class Core>
  void publish(const Core& msg) {
    constexpr Topic topic = topic_of<Core>;
    if (auto bad = validate(msg)) {
      throw std::invalid_argument("vantage::dds::Bus::publish: invalid " +
                                  std::string(to_string(topic)) + " message: " + bad->detail);
    }
    fdds::DataWriter* writer = advertise(topic);
    idl_t<Core> sample = to_idl(msg);
    if (!writer->write(&sample)) throw failure("write a sample on " + topic_name(topic));
  }

  // --- receiving (Fast DDS threads) ---

  void drain(Topic topic, fdds::DataReader* reader) {
    switch (topic) {
      case Topic::robot_description: return drain_as<RobotSpec>(reader);
      case Topic::observations: return drain_as<ObservationsMsg>(reader);
      case Topic::plan: return drain_as<PlanMsg>(reader);
      case Topic::targets: return drain_as<TargetsMsg>(reader);
      case Topic::clock: return drain_as<ClockMsg>(reader);
      case Topic::truth: return drain_as<TruthMsg>(reader);
      case Topic::done: return drain_as<DoneMsg>(reader);
    }
  }

  template <class Core>
  void drain_as(fdds::DataReader* reader) {
    constexpr Topic topic = topic_of<Core>;
    idl_t<Core> sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;  // dispose / unregister notifications
      Core msg = from_idl(sample);
      if (auto bad = validate(msg, known)) {
        reject(topic, *bad, origin(sender_id(msg), info));
        continue;
      }
      std::lock_guard lock(state_mutex);
      if (closing) return;
      queue.emplace_back(std::in_place_type<Core>, std::move(msg));
      state_cv.notify_all();
    }
  }

  /// Who sent a sample, for the log: the id it names, else the writer's participant.
  std::string origin(std::string_view id, const fdds::SampleInfo& info) {
    if (!id.empty()) return printable_id(id);
    const rtps::GUID_t writer = rtps::iHandle2GUID(info.publication_handle);
    if (writer.guidPrefix == own_prefix) return "participant '" + name + "'";
    std::lock_guard lock(state_mutex);
    const auto it = peer_names.find(writer.guidPrefix);
    return it == peer_names.end() ? std::string("an unknown participant")
                                  : "participant '" + it->second + "'";
  }

  void reject(Topic topic, const Rejection& rejection, const std::string& from) {
    {
      std::lock_guard lock(state_mutex);
      rejects.add(topic, rejection.reason);
    }
    // Logged outside the lock: the sink has its own, and listeners must not wait on it.
    options.logger.warn(rejection_line(std::string(to_string(topic)) + " sample from " + from, rejection));
  }

  void set_matched(std::size_t& counter, int current_count) {
    std::lock_guard lock(state_mutex);
    counter = current_count < 0 ? 0 : static_cast<std::size_t>(current_count);
    state_cv.notify_all();
  }

  void on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const rtps::GuidPrefix_t prefix = info.info.m_guid.guidPrefix;
    const std::string peer = info.info.m_participantName.to_string();
    std::lock_guard lock(state_mutex);
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT:
      case Status::CHANGED_QOS_PARTICIPANT:
        peer_names[prefix] = peer;
        break;
      case Status::REMOVED_PARTICIPANT:
      case Status::DROPPED_PARTICIPANT: {
        const auto it = peer_names.find(prefix);
        if (it == peer_names.end()) return;  // already reported
        const std::optional<std::string> lost = seen_as(peer.empty() ? it->second : peer);
        peer_names.erase(it);
        // Another process of the run under the same name (one that refused to start, say)
        // leaving is not the loss of the one still there.
        if (!lost || has_peer_locked(*lost)) break;
        if (!closing) queue.emplace_back(PeerLost{*lost});
        break;
      }
    }
    state_cv.notify_all();
  }

  /// How this Bus reports a remote participant: by its name without the run id if it is of
  /// our run, not at all if it is of another (or of none); by the name it announced when
  /// this Bus has no run id.
  std::optional<std::string> seen_as(const std::string& announced) const {
    if (options.run_id.empty()) return announced;
    ParticipantName parts = split_participant_name(announced);
    if (parts.run_id != options.run_id) return std::nullopt;
    return std::move(parts.name);
  }

  /// Names of the remote participants this Bus reports (state_mutex held).
  std::vector<std::string> peers_locked() const {
    std::vector<std::string> names;
    for (const auto& [prefix, announced] : peer_names)
      if (std::optional<std::string> seen = seen_as(announced)) names.push_back(std::move(*seen));
    return names;
  }

  bool has_peer_locked(std::string_view peer) const {
    for (const auto& [prefix, announced] : peer_names)
      if (const std::optional<std::string> seen = seen_as(announced); seen && *seen == peer) return true;
    return false;
  }

  template <class Predicate>
  bool wait_until(std::chrono::milliseconds timeout, Predicate predicate) {
    std::unique_lock lock(state_mutex);
    return state_cv.wait_for(lock, timeout, predicate);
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

  mutable std::mutex state_mutex;
  std::condition_variable state_cv;
  std::deque<Event> queue;
  RejectCounters rejects;
  std::map<rtps::GuidPrefix_t, std::string> peer_names;
  bool closing = false;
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

void Bus::subscribe(Topic topic) { impl_->subscribe(topic); }
void Bus::advertise(Topic topic) { impl_->advertise(topic); }

bool Bus::wait(Event& out, std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->state_mutex);
  if (!impl_->state_cv.wait_for(lock, timeout, [this] { return !impl_->queue.empty(); })) {
    return false;
  }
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

bool Bus::wait_for_peers(std::size_t n, std::chrono::milliseconds timeout) {
  return impl_->wait_until(timeout, [&] { return impl_->peers_locked().size() >= n; });
}

std::vector<std::string> Bus::peers() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->peers_locked();
}

bool Bus::has_peer(std::string_view name) const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->has_peer_locked(name);
}

bool Bus::wait_for_peer(std::string_view name, std::chrono::milliseconds timeout) {
  return impl_->wait_until(timeout, [&] { return impl_->has_peer_locked(name); });
}

RejectCounters Bus::rejects() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->rejects;
}

const std::string& Bus::participant_name() const { return impl_->name; }
const std::string& Bus::run_id() const { return impl_->options.run_id; }
int Bus::domain() const { return impl_->options.domain; }
const std::string& Bus::profile_source() const { return impl_->source; }

}  // namespace vantage::dds
