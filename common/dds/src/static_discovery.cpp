// Static endpoint discovery: the table of the run's endpoints and its Fast DDS XML
// (docs/protocol.md, "Endpoint discovery"). Pure string work, no DDS headers: the QoS comes
// in through StaticQosLookup.

#include "vantage/dds/static_discovery.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>

#include "vantage/model/xml_text.hpp"
#include "vantage/protocol/run_id.hpp"
#include "vantage/protocol/validate.hpp"

namespace vantage::dds {

const char* to_string(EndpointDiscovery discovery) {
  return discovery == EndpointDiscovery::static_table ? "static" : "dynamic";
}

EndpointDiscovery process_endpoint_discovery(bool secure, const std::string& flag,
                                             const std::string& setting) {
  const std::string& value = !flag.empty() ? flag : setting;
  const std::string source = !flag.empty() ? "--discovery" : "VANTAGE_DDS_DISCOVERY";
  if (value.empty() || value == "dynamic") return EndpointDiscovery::dynamic;
  if (value == "static" && !secure) return EndpointDiscovery::static_table;
  if (value == "static") {
    throw std::invalid_argument(
        source + (flag.empty() ? "=" : " ") +
        "static: not with DDS Security (--secure): secured runs use dynamic endpoint "
        "discovery, whose announcements DDS Security protects");
  }
  throw std::invalid_argument(source + ": expected static or dynamic, got '" + printable_id(value) +
                              "'");
}

std::vector<std::string> writer_senders(Topic topic, TopicLayout layout,
                                        const std::string& own_robot_id,
                                        const std::vector<std::string>& robot_ids) {
  if (topic ==
      Topic::proposal) {  // per recipient in every layout: an agent writes every other robot's
    std::vector<std::string> recipients = robot_ids;
    std::erase(recipients, own_robot_id);
    return recipients;
  }
  if (layout != TopicLayout::per_robot || !has_sender_topics(topic)) return {""};
  if (!own_robot_id.empty()) return {own_robot_id};
  if (topic == Topic::targets) return {kPlannerSender};
  return robot_ids;
}

std::vector<std::string> reader_senders(Topic topic, TopicLayout layout,
                                        const std::string& own_robot_id,
                                        const std::vector<std::string>& robot_ids) {
  if (topic == Topic::proposal && !own_robot_id.empty())
    return {own_robot_id};  // its own, in every layout
  if (topic == Topic::proposal) return robot_ids;
  if (layout != TopicLayout::per_robot || !has_sender_topics(topic)) return {""};
  if (topic == Topic::plan && !own_robot_id.empty()) return {own_robot_id};
  std::vector<std::string> senders = robot_ids;
  if (topic == Topic::targets) senders.insert(senders.begin(), kPlannerSender);
  return senders;
}

namespace {

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : text) hash = (hash ^ c) * 0x100000001b3ull;
  return hash;
}

}  // namespace

std::int16_t static_user_id(Topic topic, std::string_view sender, EndpointKind kind,
                            const std::vector<std::string>& robot_ids, TopicLayout layout,
                            std::string_view run_id) {
  std::size_t slot = 0;
  if (sender == kPlannerSender) {
    slot = 1;
  } else if (!sender.empty()) {
    const auto it = std::find(robot_ids.begin(), robot_ids.end(), sender);
    if (it == robot_ids.end()) {
      throw std::invalid_argument("static endpoint discovery: no robot '" + printable_id(sender) +
                                  "' for the " + to_string(topic) + " topic of that sender");
    }
    slot = 2 + static_cast<std::size_t>(it - robot_ids.begin());
  }
  const bool per_robot = layout == TopicLayout::per_robot;
  // The shared layout has one topic per Topic, but the proposal topics are per recipient in
  // every layout: their ids follow the shared ones.
  const bool recipient_topic = !per_robot && topic == Topic::proposal;
  const std::size_t slots = per_robot ? 2 + robot_ids.size() : 1;
  if (slot >= slots && !recipient_topic) {
    throw std::invalid_argument("static endpoint discovery: the shared topic layout has no " +
                                std::string(to_string(topic)) + " topic of sender '" +
                                printable_id(sender) + "'");
  }
  if (recipient_topic && slot < 2) {
    throw std::invalid_argument("static endpoint discovery: a proposal topic is a robot's, not '" +
                                printable_id(sender) + "'s");
  }
  constexpr std::size_t kMaxId = static_cast<std::size_t>(std::numeric_limits<std::int16_t>::max());
  const std::size_t recipient_ids = per_robot ? 0 : 2 * robot_ids.size();
  const std::size_t span = 2 * kTopicCount * slots + recipient_ids;  // the ids of one run
  if (span > kMaxId) {
    throw std::invalid_argument("static endpoint discovery: per-robot topics of " +
                                std::to_string(robot_ids.size()) + " robots need " +
                                std::to_string(span) +
                                " endpoint ids, beyond Fast DDS's 32767 (use dynamic discovery)");
  }
  const std::size_t ranges = kMaxId / span;
  const std::size_t offset =
      run_id.empty() ? 0 : span * static_cast<std::size_t>(fnv1a(run_id) % ranges);
  const std::size_t kind_bit = kind == EndpointKind::reader ? 1 : 0;
  const std::size_t local =
      recipient_topic ? 2 * kTopicCount + 2 * (slot - 2) + kind_bit
                      : kind_bit + 2 * (static_cast<std::size_t>(topic) + kTopicCount * slot);
  return static_cast<std::int16_t>(1 + offset + local);
}

const StaticEndpoint* StaticParticipant::find(std::int16_t id) const {
  for (const StaticEndpoint& endpoint : endpoints)
    if (endpoint.user_id == id) return &endpoint;
  return nullptr;
}

std::optional<std::int16_t> StaticParticipant::user_id(Topic topic, std::string_view sender,
                                                       EndpointKind kind) const {
  for (const StaticEndpoint& endpoint : endpoints)
    if (endpoint.topic == topic && endpoint.sender == sender && endpoint.kind == kind)
      return endpoint.user_id;
  return std::nullopt;
}

std::vector<StaticParticipant> static_endpoint_table(const BusOptions& options) {
  std::vector<StaticParticipant> table;
  for (const RunParticipant& member : options.run_participants) {
    if (member.name.empty())
      throw std::invalid_argument("static endpoint discovery: a run participant has no name");
    StaticParticipant participant;
    participant.announced_name = options.run_id.empty()
                                     ? member.name
                                     : announced_participant_name(member.name, options.run_id);
    if (find_participant(table, participant.announced_name) != nullptr) {
      throw std::invalid_argument("static endpoint discovery: participant '" +
                                  printable_id(member.name) + "' is listed twice");
    }
    auto add = [&](const std::vector<Topic>& topics, EndpointKind kind) {
      for (Topic topic : kAllTopics) {  // table order: by topic, whatever order the lists have
        if (std::find(topics.begin(), topics.end(), topic) == topics.end()) continue;
        const auto senders = kind == EndpointKind::writer
                                 ? writer_senders(topic, options.topic_layout, member.own_robot_id,
                                                  options.known_robot_ids)
                                 : reader_senders(topic, options.topic_layout, member.own_robot_id,
                                                  options.known_robot_ids);
        for (const std::string& sender : senders)
          participant.endpoints.push_back(
              {topic, sender, kind,
               static_user_id(topic, sender, kind, options.known_robot_ids, options.topic_layout,
                              options.run_id)});
      }
    };
    add(member.publications, EndpointKind::writer);
    add(member.subscriptions, EndpointKind::reader);
    table.push_back(std::move(participant));
  }
  return table;
}

const StaticParticipant* find_participant(const std::vector<StaticParticipant>& table,
                                          std::string_view announced_name) {
  for (const StaticParticipant& participant : table)
    if (participant.announced_name == announced_name) return &participant;
  return nullptr;
}

namespace {

/// One <reader> or <writer> element of the static-EDP XML (tags of Fast DDS 2.9's
/// XMLEndpointParser). No locators: the remote endpoint is then reached at its
/// participant's default locators.
std::string endpoint_xml(const StaticEndpoint& endpoint, const std::string& partition,
                         const StaticEndpointQos& qos) {
  const char* tag = endpoint.kind == EndpointKind::writer ? "writer" : "reader";
  std::string xml = std::string("    <") + tag + ">\n";
  auto element = [&xml](const char* name, const std::string& value) {
    xml += std::string("      <") + name + ">" + xml_escape(value) + "</" + name + ">\n";
  };
  element("userId", std::to_string(endpoint.user_id));
  element("topicName", topic_name(endpoint.topic, endpoint.sender));
  element("topicDataType", qos.type_name);
  element("topicKind", qos.keyed ? "WITH_KEY" : "NO_KEY");
  if (!partition.empty()) element("partitionQos", partition);
  element("reliabilityQos",
          qos.reliable ? "RELIABLE_RELIABILITY_QOS" : "BEST_EFFORT_RELIABILITY_QOS");
  element("durabilityQos", qos.durability + "_DURABILITY_QOS");
  xml += "      <livelinessQos kind=\"" + qos.liveliness + "_LIVELINESS_QOS\" leaseDuration_ms=\"" +
         (qos.liveliness_lease_ms ? std::to_string(*qos.liveliness_lease_ms) : std::string("INF")) +
         "\"/>\n";
  xml += std::string("    </") + tag + ">\n";
  return xml;
}

}  // namespace

std::string static_edp_xml(const std::vector<StaticParticipant>& table,
                           const std::string& partition, const StaticQosLookup& qos_of) {
  // Fast DDS 2.9 looks a remote endpoint up by its user id alone, whatever participant it is
  // listed under (XMLEndpointParser::lookforWriter/lookforReader), and refuses a user id
  // listed twice in one file. The ids are global to the run (static_user_id), so the XML
  // describes each endpoint of the run once, in id order, under one participant element.
  std::map<std::int16_t, const StaticEndpoint*> endpoints;
  for (const StaticParticipant& participant : table)
    for (const StaticEndpoint& endpoint : participant.endpoints)
      endpoints.emplace(endpoint.user_id, &endpoint);
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<staticdiscovery>\n  <participant>\n"
      "    <name>every endpoint of the run</name>\n";
  for (const auto& [id, endpoint] : endpoints)
    xml += endpoint_xml(*endpoint, partition, qos_of(endpoint->topic, endpoint->kind));
  xml += "  </participant>\n</staticdiscovery>\n";
  return xml;
}

std::string static_table_fingerprint(std::string_view xml) {
  std::uint64_t hash = fnv1a(xml);
  static const char* const kHex = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, hash >>= 4) out[static_cast<std::size_t>(i)] = kHex[hash & 0xf];
  return out;
}

}  // namespace vantage::dds
