#pragma once
// A transport filter of secured participants: drops participant disposals that arrive
// unprotected for a participant DDS Security authenticated, and announcements of participants
// without DDS Security (docs/protocol.md, "Security").
//
// Fast DDS 2.9 sends participant announcements (SPDP) in the clear, even with RTPS
// protection, and removes a remote participant on any DATA(p) that disposes of its GUID,
// whoever sent it. An unauthenticated participant that copies an authenticated one's GUID
// prefix (announced in the clear) and leaves would so remove the real one everywhere; with
// the real one still holding its keys for the others, the two sides never authenticate
// again and the run loses that process. This filter sits between Fast DDS and its UDP
// transport and drops such disposals before Fast DDS sees them; an authenticated peer that
// really leaves is then noticed by its lease (1 s) instead.

#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/TransportDescriptorInterface.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <set>

namespace vantage::dds {

/// The GUID prefixes DDS Security authenticated, shared by a Bus and its transport filters.
class AuthenticatedPrefixes {
 public:
  using Prefix = std::array<std::uint8_t, 12>;
  void add(const Prefix& prefix) {
    std::lock_guard lock(mutex_);
    prefixes_.insert(prefix);
  }
  void remove(const Prefix& prefix) {
    std::lock_guard lock(mutex_);
    prefixes_.erase(prefix);
  }
  [[nodiscard]] bool contains(const Prefix& prefix) const {
    std::lock_guard lock(mutex_);
    return prefixes_.count(prefix) != 0;
  }

 private:
  mutable std::mutex mutex_;
  std::set<Prefix> prefixes_;
};

/// Whether an RTPS message is an unprotected participant disposal (a DATA of the SPDP
/// writer whose inline status info disposes or unregisters) by one of `authenticated`.
[[nodiscard]] bool is_unprotected_disposal_of(const std::uint8_t* message, std::size_t size,
                                              const AuthenticatedPrefixes& authenticated);

/// Whether an RTPS message holds a participant announcement (a live DATA of the SPDP writer)
/// without an identity token: a participant without DDS Security, which a secured one never
/// authenticates. Fast DDS 2.9 keeps one discovery record per GUID and starts authentication
/// only when it creates it: if such an announcement of a copied GUID arrives first, the real
/// participant's later ones only update that record and it is never authenticated (an
/// impostor copying the world's GUID at its start kept the agents from ever seeing the world).
/// A secured participant drops them (docs/protocol.md, "Security").
[[nodiscard]] bool is_unsecured_announcement(const std::uint8_t* message, std::size_t size);

/// Wraps `low_level` (a UDPv4 descriptor) in the filter: it drops the disposals above and
/// every unsecured announcement; `dropped` is called (on a Fast DDS thread) with the prefix of
/// each disposal dropped.
[[nodiscard]] std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface>
disposal_filter(std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
                std::shared_ptr<AuthenticatedPrefixes> authenticated,
                std::function<void(const AuthenticatedPrefixes::Prefix&)> dropped);

}  // namespace vantage::dds
