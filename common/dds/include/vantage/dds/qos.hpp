#pragma once
// Advanced: the Fast DDS QoS of Vantage participants and endpoints, for code that needs raw
// DDS entities (tests writing malformed samples, tools, interop checks). This header
// includes the Fast DDS headers (~4 s per translation unit): node code uses bus.hpp.

#include <array>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <string>
#include <string_view>

#include "vantage/dds/bus.hpp"
#include "vantage/dds/static_discovery.hpp"

namespace eprosima::fastdds::dds {
class Publisher;
class Subscriber;
}  // namespace eprosima::fastdds::dds

namespace vantage::dds {

/// Profile names shared by every Vantage profile file.
inline constexpr const char* kParticipantProfile = "vantage.participant";
/// "vantage.<topic>.writer" / "vantage.<topic>.reader".
[[nodiscard]] std::string writer_profile(Topic topic);
[[nodiscard]] std::string reader_profile(Topic topic);

/// The built-in default profile: the bytes of deploy/profiles/localhost.xml at build time.
[[nodiscard]] std::string_view builtin_profile_xml();

/// Which profile file a Bus with these options uses: options.profile_file, else the built-in
/// profile. (The library reads no environment variable: the entry points pass
/// VANTAGE_DDS_PROFILE in as profile_file, docs/architecture.md.)
struct ProfileSource {
  bool builtin = true;
  std::string path;         ///< the file ("" for the built-in profile)
  std::string description;  ///< path, or "built-in deploy/profiles/localhost.xml"
};
[[nodiscard]] ProfileSource resolve_profile_source(const BusOptions& options);

/// The participant property that announces BusOptions::start ("<ns>.<pid>",
/// vantage/protocol/run_id.hpp): the order of two namesakes in their discovery windows.
inline constexpr const char* kStartKeyProperty = "vantage.start";

/// Load the profiles of `source` into Fast DDS (once per process). Throws
/// std::runtime_error when the file cannot be read or parsed, lacks the participant
/// profile, or differs from the profiles an earlier call of this process loaded (Fast DDS
/// keeps one set of profiles per process, and names would clash).
void load_profiles(const ProfileSource& source);

/// The participant QoS of a Bus with these options: the profile's "vantage.participant"
/// with the participant name, and the discovery lease forced to 1 s announced every
/// 0.25 s. For the built-in profile it also checks check_localhost_only(). With
/// options.security enabled, the properties of the DDS Security builtin plugins (PKI-DH,
/// Access-Permissions, AES-GCM-GMAC) naming its files, each checked to exist. With
/// EndpointDiscovery::static_table, static EDP with the XML of the run's table (inline,
/// "data://"); options.partition must then be the partition every endpoint uses. With
/// options.start, the property kStartKeyProperty (propagated). Loads the profiles first.
/// Throws std::runtime_error (naming a missing security file).
[[nodiscard]] eprosima::fastdds::dds::DomainParticipantQos participant_qos(
    const BusOptions& options, const std::string& participant_name);

/// The first six bytes of the GUID prefix of every participant authenticated as `identity`
/// (a certificate of make-certs.sh, subject "O=Vantage, CN=<identity>"). DDS Security's
/// PKI-DH derives them from the SHA-256 of the certificate's subject name (a set first bit,
/// then 47 bits of the hash) and checks them during the handshake, so a discovered
/// participant's GUID prefix tells which identity it authenticated with.
[[nodiscard]] std::array<unsigned char, 6> authenticated_guid_prefix(const std::string& identity);

/// The static-EDP description (static_discovery.hpp) of the endpoints of `topic` and
/// `kind` from the loaded profiles: what every local endpoint of that topic is created
/// with. Throws std::runtime_error when the profile is missing or sets a QoS static
/// discovery cannot describe.
[[nodiscard]] StaticEndpointQos static_endpoint_qos(Topic topic, EndpointKind kind);

/// Throws std::runtime_error unless the QoS only ever sends to 127.0.0.1: no built-in
/// transports, only UDPv4 transports whitelisted to 127.0.0.1 (or shared memory), no
/// multicast locators, and loopback-only unicast locators and initial peers.
void check_localhost_only(const eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Writer / reader QoS of a topic from the loaded profiles. Throws std::runtime_error when
/// the profile is missing.
[[nodiscard]] eprosima::fastdds::dds::DataWriterQos writer_qos(
    eprosima::fastdds::dds::Publisher& publisher, Topic topic);
[[nodiscard]] eprosima::fastdds::dds::DataReaderQos reader_qos(
    eprosima::fastdds::dds::Subscriber& subscriber, Topic topic);

/// Type support of the topic's generated type (registered as "vantage_msgs::<Type>"), with
/// XTypes type information and type objects switched off (Cyclone DDS interop).
[[nodiscard]] eprosima::fastdds::dds::TypeSupport make_type_support(Topic topic);

}  // namespace vantage::dds
