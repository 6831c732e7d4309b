#include "disposal_filter.hpp"

#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/transport/ChainingTransport.h>

#include <algorithm>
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
constexpr std::uint16_t kPidSentinel = 0x0001;
constexpr std::uint16_t kPidStatusInfo = 0x0071;

std::uint16_t read16(const std::uint8_t* p, bool little) {
  return little ? static_cast<std::uint16_t>(p[0] | (p[1] << 8))
                : static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

/// Whether a DATA submessage's inline QoS holds a status info that disposes or unregisters.
bool disposes(const std::uint8_t* body, std::size_t length, bool little) {
  // extraFlags(2) octetsToInlineQos(2) readerId(4) writerId(4) writerSN(8)
  if (length < 20) return false;
  if (!std::equal(kSpdpWriter.begin(), kSpdpWriter.end(), body + 8)) return false;
  std::size_t at = 4 + read16(body + 2, little);
  while (at + 4 <= length) {
    const std::uint16_t pid = read16(body + at, little);
    const std::uint16_t size = read16(body + at + 2, little);
    if (pid == kPidSentinel || at + 4 + size > length) return false;
    if (pid == kPidStatusInfo && size >= 4) return (body[at + 4 + 3] & 0x03) != 0;
    at += 4 + size;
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
  if (size < kHeaderSize + 4 || !std::equal(message, message + 4, "RTPS")) return false;
  if (message[kHeaderSize] == kSecurePrefix) return false;  // protected: only the real one can
  AuthenticatedPrefixes::Prefix prefix{};
  std::copy(message + 8, message + kHeaderSize, prefix.begin());
  if (!authenticated.contains(prefix)) return false;
  for (std::size_t at = kHeaderSize; at + 4 <= size;) {
    const std::uint8_t id = message[at];
    const std::uint8_t flags = message[at + 1];
    const bool little = (flags & kEndiannessFlag) != 0;
    std::size_t length = read16(message + at + 2, little);
    if (length == 0) length = size - at - 4;  // the last submessage runs to the end
    if (at + 4 + length > size) return false;
    if (id == kData && (flags & kInlineQosFlag) != 0 && disposes(message + at + 4, length, little))
      return true;
    at += 4 + length;
  }
  return false;
}

std::shared_ptr<frtps::TransportDescriptorInterface> disposal_filter(
    std::shared_ptr<frtps::TransportDescriptorInterface> low_level,
    std::shared_ptr<AuthenticatedPrefixes> authenticated,
    std::function<void(const AuthenticatedPrefixes::Prefix&)> dropped) {
  return std::make_shared<DisposalFilterDescriptor>(std::move(low_level), std::move(authenticated),
                                                    std::move(dropped));
}

}  // namespace vantage::dds
