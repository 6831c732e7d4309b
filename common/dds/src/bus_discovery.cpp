#include "bus_impl.hpp"

namespace vantage::dds {

namespace {

std::uint64_t parse_incarnation(const std::string& text) {
  try {
    std::size_t used = 0;
    const unsigned long long value = std::stoull(text, &used);
    return used == text.size() ? value : 0;
  } catch (const std::exception&) {
    return 0;  // a foreign or malformed property: an unknown incarnation
  }
}

}  // namespace

void Bus::Impl::on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                         rtps::ParticipantDiscoveryInfo&& info) {
  using Status = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  const rtps::GuidPrefix_t prefix = info.info.m_guid.guidPrefix;
  const std::string peer = info.info.m_participantName.to_string();
  const bool discovered = info.status == Status::DISCOVERED_PARTICIPANT ||
                          info.status == Status::CHANGED_QOS_PARTICIPANT;
  if (const std::string* identity = discovered ? impersonated(peer, prefix) : nullptr) {
    if (info.status == Status::DISCOVERED_PARTICIPANT) {
      options.logger.warn("a participant announcing the name '" + printable_id(peer) +
                          "' is not authenticated as '" + *identity + "': not taken for it");
    }
    return;
  }
  if (discovered) {
    if (const std::optional<Mismatch> mismatch = discovery_mismatch(peer, info.info))
      note_discovery_mismatch(peer, *mismatch);
  }
  std::uint64_t incarnation = 0;
  if (discovered) {
    for (const auto& property : info.info.m_properties)
      if (property.first() == kIncarnationProperty)
        incarnation = parse_incarnation(property.second());
  }
  std::lock_guard lock(state_mutex);
  switch (info.status) {
    case Status::DISCOVERED_PARTICIPANT:
    case Status::CHANGED_QOS_PARTICIPANT:
      if (secured()) {
        // Announced in the clear, by whoever uses the GUID: a peer only once DDS Security
        // authenticated the GUID (onParticipantAuthentication), under the name it had then.
        announcements[prefix] = Announcement{peer, incarnation, announced_start(info.info)};
        // Every Vantage participant announces kParticipantLease: another lease for the GUID
        // is someone else's announcement, and a drop that follows may be its doing.
        if (info.info.m_leaseDuration !=
            eprosima::fastrtps::Duration_t(kParticipantLease.count() / 1e3))
          lease_changed.insert(prefix);
        else
          lease_changed.erase(prefix);
        if (authorized_prefixes.count(prefix) != 0 && !peers.contains(prefix))
          admit_locked(prefix, announcements[prefix]);
        break;
      }
      admit_locked(prefix, Announcement{peer, incarnation, announced_start(info.info)});
      // Before any of its endpoints matches (Fast DDS reports the participant first).
      if (static_discovery() && !peers.seen_as(peer))
        foreign_peers.try_emplace(prefix, ForeignPeer{peer, false});
      break;
    case Status::REMOVED_PARTICIPANT:
    case Status::DROPPED_PARTICIPANT:
      // A process that died (its lease expired, it did not leave): what a process started
      // again at once waits for (Bus::wait_for_earlier_namesakes_gone).
      if (info.status == Status::DROPPED_PARTICIPANT) {
        if (const std::string* announced = peers.announced_name(prefix))
          if (const std::optional<std::string> seen = peers.seen_as(*announced))
            ++departures[*seen];
      }
      if (secured()) {
        authorized_prefixes.erase(prefix);
        authenticated->remove(to_prefix(prefix));
        announcements.erase(prefix);
        options.logger.debug(
            "DDS " +
            std::string(info.status == Status::REMOVED_PARTICIPANT ? "removed" : "dropped") +
            " participant " + guid_text(prefix) + " '" + printable_id(peer) + "'");
        // Anyone can dispose of a GUID announced in the clear (the transport filter drops
        // such disposals of authenticated peers), or announce a shorter lease for it: such a
        // peer is lost only when it is not authenticated again within a lease. Dropped with
        // the lease it announced, it was silent for that lease: lost now.
        const bool changed = lease_changed.erase(prefix) != 0;
        if (!peers.contains(prefix)) return;
        if (info.status == Status::DROPPED_PARTICIPANT && !changed) {
          lose_locked(prefix, {});
          break;
        }
        held_losses.try_emplace(prefix, std::chrono::steady_clock::now() + kSecuredLossHold);
        return;
      }
      lose_locked(prefix, peer);
      break;
  }
  state_cv.notify_all();
}

void Bus::Impl::admit_locked(const rtps::GuidPrefix_t& prefix, const Announcement& announced) {
  peers.admit(prefix, announced, secured());
}

void Bus::Impl::lose_locked(const rtps::GuidPrefix_t& prefix, const std::string& peer) {
  const std::optional<PeerTable::Left> left = peers.remove(prefix, peer);
  if (!left) return;  // already reported
  // The run counts on the first-started process of a name (PeerTable::oldest_of_name): a
  // later one leaving while it is there (a second one refusing to start) is no loss; the
  // first one leaving is, even when another is already there (the same program started
  // again at once, a new incarnation: docs/protocol.md, "Liveness").
  if (left->counted_on && !closing)
    queue.emplace_back(PeerLost{*left->name, left->incarnation, peers.count(*left->name)});
}

std::optional<Bus::Impl::Mismatch> Bus::Impl::discovery_mismatch(
    const std::string& peer, const rtps::ParticipantProxyData& data) const {
  const std::optional<std::string> seen = peers.seen_as(peer);
  if (!seen) return std::nullopt;
  const std::string who =
      "participant '" + printable_id(*seen) + "'" +
      (options.run_id.empty() ? "" : " of run '" + printable_id(options.run_id) + "'");
  constexpr rtps::BuiltinEndpointSet_t kSedp =
      DISC_BUILTIN_ENDPOINT_PUBLICATION_ANNOUNCER | DISC_BUILTIN_ENDPOINT_SUBSCRIPTION_ANNOUNCER;
  const bool peer_dynamic = (data.m_availableBuiltinEndpoints & kSedp) != 0;
  const bool dynamic_here = !static_discovery();
  if (peer_dynamic != dynamic_here) {
    return Mismatch{
        true, who + " uses " + (peer_dynamic ? "dynamic" : "static") + " endpoint discovery, '" +
                  printable_id(name) + "' " + to_string(options.endpoint_discovery) +
                  ": every process of a run must use the same (VANTAGE_DDS_DISCOVERY=static for "
                  "all of them, or for none)"};
  }
  if (dynamic_here) return std::nullopt;
  std::string table;
  for (const auto& property : data.m_properties)
    if (property.first() == kStaticTableProperty) table = property.second();
  if (table == own_table_fingerprint) return std::nullopt;
  const bool leader =
      !options.run_participants.empty() && *seen == options.run_participants.front().name;
  return Mismatch{leader,
                  who + " has another static endpoint table than '" + printable_id(name) +
                      "' (fingerprint " + (table.empty() ? "none" : table) + ", here " +
                      own_table_fingerprint +
                      "): started with another scenario (other robots) or from "
                      "another build" +
                      (leader ? ", so what this run sends cannot reach this process"
                              : "; not taken into the run (its endpoints do not all match here)")};
}

void Bus::Impl::note_discovery_mismatch(const std::string& peer, const Mismatch& mismatch) {
  {
    std::lock_guard lock(state_mutex);
    if (!mismatch.fatal) {
      if (!warned_mismatched.insert(peer).second) return;  // once per name
    } else {
      if (!discovery_problem.empty()) return;
      discovery_problem = mismatch.message;
      state_cv.notify_all();
    }
  }
  if (mismatch.fatal) {
    options.logger.error(mismatch.message);
  } else {
    options.logger.warn(mismatch.message);
  }
}

std::optional<StartKey> Bus::Impl::announced_start(const rtps::ParticipantProxyData& data) {
  for (const auto& property : data.m_properties)
    if (property.first() == kStartKeyProperty) return parse_start_key(property.second());
  return std::nullopt;
}

bool Bus::Impl::earlier_namesake_locked(std::string_view peer) const {
  return peers.earlier_namesake(peer, *options.start, own_prefix);
}

}  // namespace vantage::dds
