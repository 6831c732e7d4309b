#include "disposal_filter.hpp"

#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/transport/ChainingTransport.h>

#include <algorithm>
#include <optional>
#include <utility>

namespace vantage::dds {
namespace {

namespace frtps = eprosima::fastdds::rtps;
namespace rtps = eprosima::fastrtps::rtps;

// RTPS 2.x wire constants (OMG DDSI-RTPS 2.5, 8.3 and 9.4; DDS Security 1.1, 7.3.6).
constexpr std::size_t kHeaderSize = 20;  // "RTPS", version, vendor, GUID prefix
constexpr std::uint8_t kData = 0x15;
constexpr std::uint8_t kSecurePrefix = 0x33;  // SRTPS_PREFIX: the whole message protected
constexpr std::uint8_t kEndiannessFlag = 0x01;
constexpr std::uint8_t kInlineQosFlag = 0x02;
constexpr std::array<std::uint8_t, 4> kSpdpWriter = {0x00, 0x01, 0x00, 0xc2};
constexpr std::uint8_t kDataFlag = 0x04;  // the DATA carries a serialized payload
constexpr std::uint16_t kPidSentinel = 0x0001;
constexpr std::uint16_t kPidStatusInfo = 0x0071;
constexpr std::uint16_t kPidIdentityToken = 0x1001;  // DDS Security 1.1, 7.4.1.3
constexpr std::uint8_t kPlCdrLittle = 0x03;          // encapsulation PL_CDR_LE (else PL_CDR_BE)

std::uint16_t read16(const std::uint8_t* p, bool little) {
  return little ? static_cast<std::uint16_t>(p[0] | (p[1] << 8))
                : static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

/// Where the parameter `wanted` of the parameter list at `at` starts (its value), or nullopt;
/// `end` is set to where the list ends (after its sentinel), or to `length` if it has none.
std::optional<std::size_t> find_parameter(const std::uint8_t* body, std::size_t at,
                                          std::size_t length, bool little, std::uint16_t wanted,
                                          std::size_t& end) {
  end = length;
  while (at + 4 <= length) {
    const std::uint16_t pid = read16(body + at, little);
    const std::uint16_t size = read16(body + at + 2, little);
    if (pid == kPidSentinel) {
      end = at + 4;
      return std::nullopt;
    }
    if (at + 4 + size > length) return std::nullopt;
    if (pid == wanted) return at + 4;
    at += 4 + size;
  }
  return std::nullopt;
}

/// Whether a DATA submessage is the SPDP writer's. Its body: extraFlags(2)
/// octetsToInlineQos(2) readerId(4) writerId(4) writerSN(8).
bool of_spdp_writer(const std::uint8_t* body, std::size_t length) {
  return length >= 20 && std::equal(kSpdpWriter.begin(), kSpdpWriter.end(), body + 8);
}

/// Whether a DATA submessage's inline QoS holds a status info that disposes or unregisters.
bool disposes(const std::uint8_t* body, std::size_t length, bool little) {
  if (!of_spdp_writer(body, length)) return false;
  std::size_t end = 0;
  const auto status =
      find_parameter(body, 4 + read16(body + 2, little), length, little, kPidStatusInfo, end);
  return status && *status + 4 <= length && (body[*status + 3] & 0x03) != 0;
}

/// Whether an SPDP DATA submessage announces a participant without an identity token.
bool announces_unsecured(const std::uint8_t* body, std::size_t length, std::uint8_t flags) {
  const bool little = (flags & kEndiannessFlag) != 0;
  if (!of_spdp_writer(body, length) || (flags & kDataFlag) == 0) return false;
  std::size_t at = 4 + read16(body + 2, little);
  if ((flags & kInlineQosFlag) != 0) {
    if (disposes(body, length, little)) return false;  // a disposal, not an announcement
    std::size_t end = 0;
    (void)find_parameter(body, at, length, little, kPidSentinel, end);
    at = end;
  }
  if (at + 4 > length) return false;
  // The payload: encapsulation (2 bytes, big-endian) and options (2), then a parameter list.
  const bool payload_little = body[at + 1] == kPlCdrLittle;
  std::size_t end = 0;
  return !find_parameter(body, at + 4, length, payload_little, kPidIdentityToken, end);
}

/// Calls `visit(id, flags, body, length)` for each submessage of an unprotected RTPS message
/// until it returns true; returns whether one did.
template <class Visit>
bool any_submessage(const std::uint8_t* message, std::size_t size, Visit visit) {
  if (size < kHeaderSize + 4 || !std::equal(message, message + 4, "RTPS")) return false;
  if (message[kHeaderSize] == kSecurePrefix) return false;  // protected: only the real one can
  for (std::size_t at = kHeaderSize; at + 4 <= size;) {
    const std::uint8_t id = message[at];
    const std::uint8_t flags = message[at + 1];
    const bool little = (flags & kEndiannessFlag) != 0;
    std::size_t length = read16(message + at + 2, little);
    if (length == 0) length = size - at - 4;  // the last submessage runs to the end
    if (at + 4 + length > size) return false;
    if (visit(id, flags, message + at + 4, length)) return true;
    at += 4 + length;
  }
  return false;
}

class DisposalFilterDescriptor;

class DisposalFilter final : public frtps::ChainingTransport {
 public:
  explicit DisposalFilter(const DisposalFilterDescriptor& descriptor);

  frtps::TransportDescriptorInterface* get_configuration() override;

  bool send(rtps::SenderResource* low_sender_resource, const rtps::octet* buffer,
            std::uint32_t size, rtps::LocatorsIterator* begin, rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    return low_sender_resource->send(buffer, size, begin, end, timeout);
  }

  void receive(frtps::TransportReceiverInterface* next, const rtps::octet* buffer,
               std::uint32_t size, const rtps::Locator_t& local,
               const rtps::Locator_t& remote) override;

 private:
  std::unique_ptr<DisposalFilterDescriptor> descriptor_;
};

class DisposalFilterDescriptor final : public frtps::ChainingTransportDescriptor {
 public:
  DisposalFilterDescriptor(std::shared_ptr<frtps::TransportDescriptorInterface> low_level,
                           std::shared_ptr<AuthenticatedPrefixes> authenticated_prefixes,
                           std::function<void(const AuthenticatedPrefixes::Prefix&)> on_dropped)
      : ChainingTransportDescriptor(std::move(low_level)),
        authenticated(std::move(authenticated_prefixes)),
        dropped(std::move(on_dropped)) {}
  frtps::TransportInterface* create_transport() const override { return new DisposalFilter(*this); }

  std::shared_ptr<AuthenticatedPrefixes> authenticated;
  std::function<void(const AuthenticatedPrefixes::Prefix&)> dropped;
};

DisposalFilter::DisposalFilter(const DisposalFilterDescriptor& descriptor)
    : ChainingTransport(descriptor),
      descriptor_(std::make_unique<DisposalFilterDescriptor>(descriptor)) {}

frtps::TransportDescriptorInterface* DisposalFilter::get_configuration() {
  return descriptor_.get();
}

void DisposalFilter::receive(frtps::TransportReceiverInterface* next, const rtps::octet* buffer,
                             std::uint32_t size, const rtps::Locator_t& local,
                             const rtps::Locator_t& remote) {
  if (is_unsecured_announcement(buffer, size)) return;  // nobody a secured run authenticates
  if (is_unprotected_disposal_of(buffer, size, *descriptor_->authenticated)) {
    AuthenticatedPrefixes::Prefix prefix{};
    std::copy(buffer + 8, buffer + kHeaderSize, prefix.begin());
    if (descriptor_->dropped) descriptor_->dropped(prefix);
    return;
  }
  next->OnDataReceived(buffer, size, local, remote);
}

}  // namespace

bool is_unprotected_disposal_of(const std::uint8_t* message, std::size_t size,
                                const AuthenticatedPrefixes& authenticated) {
  if (size < kHeaderSize) return false;
  AuthenticatedPrefixes::Prefix prefix{};
  std::copy(message + 8, message + kHeaderSize, prefix.begin());
  if (!authenticated.contains(prefix)) return false;
  return any_submessage(
      message, size,
      [](std::uint8_t id, std::uint8_t flags, const std::uint8_t* body, std::size_t length) {
        return id == kData && (flags & kInlineQosFlag) != 0 &&
               disposes(body, length, (flags & kEndiannessFlag) != 0);
      });
}

bool is_unsecured_announcement(const std::uint8_t* message, std::size_t size) {
  return any_submessage(
      message, size,
      [](std::uint8_t id, std::uint8_t flags, const std::uint8_t* body, std::size_t length) {
        return id == kData && announces_unsecured(body, length, flags);
      });
}

std::shared_ptr<frtps::TransportDescriptorInterface> disposal_filter(
    std::shared_ptr<frtps::TransportDescriptorInterface> low_level,
    std::shared_ptr<AuthenticatedPrefixes> authenticated,
    std::function<void(const AuthenticatedPrefixes::Prefix&)> dropped) {
  return std::make_shared<DisposalFilterDescriptor>(std::move(low_level), std::move(authenticated),
                                                    std::move(dropped));
}

}  // namespace vantage::dds
