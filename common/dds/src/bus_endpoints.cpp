#include "bus_impl.hpp"

namespace vantage::dds {

namespace {

/// A secured writer's heartbeat period at least (Bus::Impl::writer_of says why).
const eprosima::fastrtps::Duration_t kSecuredHeartbeatPeriod(0, 20'000'000);

}  // namespace

template <class EndpointQos>
void Bus::Impl::set_static_user_id(EndpointQos& qos, const Channel& channel,
                                   EndpointKind kind) const {
  if (own_static == nullptr) return;
  const std::optional<std::int16_t> id = own_static->user_id(channel.topic, channel.sender, kind);
  if (!id) {
    throw failure(
        std::string("create the data ") + (kind == EndpointKind::writer ? "writer" : "reader") +
        " of " + topic_name(channel.topic, channel.sender) +
        ": static endpoint discovery, and the run's table gives '" + printable_id(name) + "' no " +
        (kind == EndpointKind::writer ? "writer" : "reader") + " of that topic");
  }
  qos.endpoint().user_defined_id = *id;
}

std::vector<std::string> Bus::Impl::writer_senders(Topic topic) const {
  return dds::writer_senders(topic, options.topic_layout, options.own_robot_id,
                             options.known_robot_ids);
}

std::vector<std::string> Bus::Impl::reader_senders(Topic topic) const {
  return dds::reader_senders(topic, options.topic_layout, options.own_robot_id,
                             options.known_robot_ids);
}

std::string Bus::Impl::writer_sender(Topic topic, std::string_view sender) const {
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
    throw std::invalid_argument("vantage::dds::Bus::publish: no " + std::string(to_string(topic)) +
                                " topic for sender '" + printable_id(sender) +
                                "' (per-robot topics)");
  }
  return std::string(sender);
}

Bus::Impl::Channel& Bus::Impl::ensure_channel(Topic topic, const std::string& sender) {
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

std::string Bus::Impl::access_hint() const {
  return options.security.enabled() ? " (not granted by this identity's permissions?)" : "";
}

fdds::DataWriter* Bus::Impl::writer_of(Channel& channel) {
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

void Bus::Impl::advertise(Topic topic) {
  std::lock_guard lock(entities_mutex);
  for (const std::string& sender : writer_senders(topic)) writer_of(ensure_channel(topic, sender));
}

fdds::DataWriter* Bus::Impl::writer_for(Topic topic, const std::string& sender) {
  std::lock_guard lock(entities_mutex);
  return writer_of(ensure_channel(topic, sender));
}

void Bus::Impl::subscribe(Topic topic) {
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

}  // namespace vantage::dds
