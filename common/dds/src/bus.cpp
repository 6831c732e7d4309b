#include "vantage/dds/bus.hpp"

#include <unistd.h>

#include "bus_impl.hpp"

namespace vantage::dds {

namespace {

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

Bus::Impl::Impl(BusOptions opts)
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

void Bus::Impl::start() {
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
    throw failure(
        "create the DDS participant on domain " + std::to_string(options.domain) +
        (options.security.enabled()
             ? " (with DDS Security: are the certificate, key and permissions "
               "of one identity, and signed by the same CA?)"
             : "") +
        (static_discovery() ? " (with static endpoint discovery: Fast DDS refused its XML)" : ""));
  }
  own_prefix = participant->guid().guidPrefix;
  options.logger.debug(
      "DDS participant '" + name + "' on domain " + std::to_string(options.domain) + ", profiles " +
      source + (options.security.enabled() ? ", DDS Security" : "") +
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

void Bus::Impl::shutdown() noexcept {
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

std::runtime_error Bus::Impl::failure(const std::string& what) const {
  return std::runtime_error("vantage::dds::Bus (participant '" + name + "', domain " +
                            std::to_string(options.domain) + ", profiles " + source +
                            "): failed to " + what);
}

template <class Core>
void Bus::Impl::publish(const Core& msg) {
  constexpr Topic topic = topic_of<Core>;
  if (auto bad = validate(msg)) {
    throw std::invalid_argument("vantage::dds::Bus::publish: invalid " +
                                std::string(to_string(topic)) + " message: " + bad->detail);
  }
  fdds::DataWriter* writer = writer_for(topic, writer_sender(topic, sender_id(msg)));
  idl_t<Core> sample = to_idl(msg);
  if (!writer->write(&sample)) throw failure("write a sample on " + topic_name(topic));
}

void Bus::Impl::drain(const Channel& channel, fdds::DataReader* reader) {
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
void Bus::Impl::drain_as(const Channel& channel, fdds::DataReader* reader) {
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
             {RejectReason::unexpected_sender, "names '" + printable_id(sender_id(msg)) + "' on " +
                                                   topic_name(topic, channel.sender) +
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

bool Bus::Impl::from_another_run(const fdds::SampleInfo& info) {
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

std::string Bus::Impl::origin(std::string_view id, const fdds::SampleInfo& info) {
  if (!id.empty()) return printable_id(id);
  const rtps::GUID_t writer = rtps::iHandle2GUID(info.publication_handle);
  if (writer.guidPrefix == own_prefix) return "participant '" + name + "'";
  std::lock_guard lock(state_mutex);
  const std::string* announced = peers.announced_name(writer.guidPrefix);
  return announced == nullptr ? std::string("an unknown participant")
                              : "participant '" + *announced + "'";
}

void Bus::Impl::reject(Topic topic, const Rejection& rejection, const std::string& from) {
  {
    std::lock_guard lock(state_mutex);
    rejects.add(topic, rejection.reason);
  }
  // Logged outside the lock: the sink has its own, and listeners must not wait on it.
  options.logger.warn(
      rejection_line(std::string(to_string(topic)) + " sample from " + from, rejection));
}

void Bus::Impl::set_matched(std::size_t& counter, std::size_t& sum, int current_count) {
  std::lock_guard lock(state_mutex);
  const std::size_t now = current_count < 0 ? 0 : static_cast<std::size_t>(current_count);
  sum = sum - counter + now;
  counter = now;
  state_cv.notify_all();
}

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
