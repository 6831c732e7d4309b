#pragma once
// Static endpoint discovery (EndpointDiscovery::static_table): the table of every
// participant's readers and writers that the Bus builds from BusOptions::run_participants,
// the user ids of its endpoints, and the Fast DDS static-EDP XML made from it
// (docs/protocol.md, "Endpoint discovery"). No DDS headers here.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/dds/bus.hpp"

namespace vantage::dds {

/// The sender of the planner's fused state in the per-robot layout ("vantage/targets/planner").
inline constexpr const char* kPlannerSender = "planner";

/// The senders whose topics a participant writes for `topic` (advertise): one "" in the
/// shared layout or for a topic without sender topics; per-robot: its own robot's, else the
/// planner's targets, else every robot's topic. The proposal topics are per recipient in
/// every layout: an agent writes every other robot's.
[[nodiscard]] std::vector<std::string> writer_senders(Topic topic, TopicLayout layout,
                                                      const std::string& own_robot_id,
                                                      const std::vector<std::string>& robot_ids);
/// The senders whose topics a participant reads for `topic`: "" as above; per-robot: every
/// robot's (targets: the planner's first), except that an agent reads only its own plans;
/// an agent reads only its own proposal topic, in every layout.
[[nodiscard]] std::vector<std::string> reader_senders(Topic topic, TopicLayout layout,
                                                      const std::string& own_robot_id,
                                                      const std::vector<std::string>& robot_ids);

enum class EndpointKind : std::uint8_t { writer, reader };

/// The user-defined id of an endpoint: the same in every participant of a run, from the
/// topic, the sender topic and the kind alone: 1 + offset + kind + 2·(topic + kTopicCount·slot),
/// where slot is 0 for the shared topic (sender ""), 1 for the planner's and 2 + i for robot
/// i of `robot_ids` (per-robot layout only); in the shared layout the per-recipient proposal
/// topics take the 2·|robot_ids| ids after the shared ones. One id per endpoint description, not
/// per participant, because Fast DDS 2.9 matches a remote endpoint by its user id alone, whoever
/// announces it (the participant it is listed under does not count, nor its partition). So
/// the ids of a run are a range of its own: `offset` is a multiple of the run's id count
/// (2·kTopicCount·slots, plus the proposal topics' in the shared layout) chosen by a hash of
/// `run_id`, one of 32767 / (16 + 2·robots) ranges in the shared layout (1638 with 2 robots), so
/// that two runs on one domain almost never share an id (when they do, the Bus still drops the
/// other run's samples). Throws std::invalid_argument for a sender that is no robot (nor the
/// planner), one the layout has no topic for, or more ids than Fast DDS's 16 bits hold (per-robot
/// topics of more than about 2300 robots).
[[nodiscard]] std::int16_t static_user_id(Topic topic, std::string_view sender, EndpointKind kind,
                                          const std::vector<std::string>& robot_ids,
                                          TopicLayout layout, std::string_view run_id);

struct StaticEndpoint {
  Topic topic = Topic::clock;
  std::string sender;  ///< "" for the shared topic
  EndpointKind kind = EndpointKind::writer;
  std::int16_t user_id = 0;
};

/// One participant of the table, by the name it announces ("<name>@<run id>").
struct StaticParticipant {
  std::string announced_name;
  std::vector<StaticEndpoint> endpoints;
  /// The endpoint with this user id, if any.
  [[nodiscard]] const StaticEndpoint* find(std::int16_t user_id) const;
  /// The user id of that endpoint, if it is in the table.
  [[nodiscard]] std::optional<std::int16_t> user_id(Topic topic, std::string_view sender,
                                                    EndpointKind kind) const;
};

/// The table of a Bus with these options: every run participant with the endpoints its
/// publications and subscriptions make (per options.topic_layout and known_robot_ids).
/// Throws std::invalid_argument when two participants share a name or a participant has no
/// name.
[[nodiscard]] std::vector<StaticParticipant> static_endpoint_table(const BusOptions& options);

/// The participant of `table` announcing this name, or null.
[[nodiscard]] const StaticParticipant* find_participant(const std::vector<StaticParticipant>& table,
                                                        std::string_view announced_name);

/// What the table needs of an endpoint's QoS to describe it to the others; every field is
/// what the local endpoint of that topic and kind is created with.
struct StaticEndpointQos {
  std::string type_name;   ///< e.g. "vantage_msgs::Clock"
  bool keyed = true;       ///< WITH_KEY / NO_KEY
  bool reliable = true;    ///< RELIABLE / BEST_EFFORT
  std::string durability;  ///< VOLATILE, TRANSIENT_LOCAL, TRANSIENT or PERSISTENT
  std::string liveliness;  ///< AUTOMATIC, MANUAL_BY_PARTICIPANT or MANUAL_BY_TOPIC
  std::optional<std::uint32_t> liveliness_lease_ms;  ///< none = infinite
};

/// The participant property (propagated in its announcements) holding static_table_fingerprint
/// of the XML it was given: participants of one run compare it, so that a process started
/// with another table (another scenario, another build) is noticed instead of never matching.
inline constexpr const char* kStaticTableProperty = "vantage.static_endpoint_table";
/// 16 hex digits (FNV-1a, 64 bits) of the static-EDP XML.
[[nodiscard]] std::string static_table_fingerprint(std::string_view xml);

/// The QoS of the local endpoints of one topic and kind (profiles.cpp: from the loaded
/// profiles and the topic's type support).
using StaticQosLookup = std::function<StaticEndpointQos(Topic, EndpointKind)>;

/// The Fast DDS 2.9 static-EDP XML (<staticdiscovery>) of the table: every distinct
/// endpoint of the run once (by user id), in `partition` ("" = the default partition), with
/// the QoS `qos_of` gives.
[[nodiscard]] std::string static_edp_xml(const std::vector<StaticParticipant>& table,
                                         const std::string& partition,
                                         const StaticQosLookup& qos_of);

}  // namespace vantage::dds
