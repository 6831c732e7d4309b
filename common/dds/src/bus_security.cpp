#include "bus_impl.hpp"

namespace vantage::dds {

const std::string* Bus::Impl::impersonated(const std::string& peer,
                                           const rtps::GuidPrefix_t& prefix) const {
  // Matched on the name within our run (participants announce `name@run id`).
  const std::optional<std::string> seen = peers.seen_as(peer);
  if (!seen) return nullptr;  // of another run, or of none: never reported anyway
  const auto it = identity_prefixes.find(*seen);
  if (it == identity_prefixes.end()) return nullptr;
  const auto& [identity, expected] = it->second;
  return std::equal(expected.begin(), expected.end(), prefix.value) ? nullptr : &identity;
}

void Bus::Impl::onParticipantAuthentication(fdds::DomainParticipant* /*participant*/,
                                            rtps::ParticipantAuthenticationInfo&& info) {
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

AuthenticatedPrefixes::Prefix Bus::Impl::to_prefix(const rtps::GuidPrefix_t& prefix) {
  AuthenticatedPrefixes::Prefix out{};
  std::copy(prefix.value, prefix.value + out.size(), out.begin());
  return out;
}

void Bus::Impl::note_dropped_disposal(const AuthenticatedPrefixes::Prefix& bytes) {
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

std::optional<std::chrono::steady_clock::time_point> Bus::Impl::release_held_losses_locked() {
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

}  // namespace vantage::dds
