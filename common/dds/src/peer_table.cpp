#include "peer_table.hpp"

#include <utility>

namespace vantage::dds {

std::optional<std::string> PeerTable::seen_as(const std::string& announced) const {
  if (run_id_.empty()) return announced;
  ParticipantName parts = split_participant_name(announced);
  if (parts.run_id != run_id_) return std::nullopt;
  return std::move(parts.name);
}

void PeerTable::admit(const GuidPrefix& prefix, const Announcement& announced, bool keep_first) {
  const bool first = names_.emplace(prefix, announced.name).second;
  if (first) discovery_order_[prefix] = ++discovered_count_;
  if (!first && keep_first) return;
  names_[prefix] = announced.name;
  starts_[prefix] = announced.start;
  if (announced.incarnation != 0) incarnations_[prefix] = announced.incarnation;
}

std::optional<PeerTable::Left> PeerTable::remove(const GuidPrefix& prefix,
                                                 const std::string& peer) {
  const auto it = names_.find(prefix);
  if (it == names_.end()) return std::nullopt;  // already reported
  Left left;
  left.name = seen_as(peer.empty() ? it->second : peer);
  left.incarnation = incarnation(prefix);
  left.counted_on = left.name && oldest_of_name(*left.name, prefix);
  names_.erase(it);
  incarnations_.erase(prefix);
  discovery_order_.erase(prefix);
  starts_.erase(prefix);
  return left;
}

const std::string* PeerTable::announced_name(const GuidPrefix& prefix) const {
  const auto it = names_.find(prefix);
  return it == names_.end() ? nullptr : &it->second;
}

std::vector<std::string> PeerTable::names() const {
  std::vector<std::string> names;
  for (const auto& [prefix, announced] : names_)
    if (std::optional<std::string> seen = seen_as(announced)) names.push_back(std::move(*seen));
  return names;
}

std::uint64_t PeerTable::incarnation(const GuidPrefix& prefix) const {
  const auto it = incarnations_.find(prefix);
  return it == incarnations_.end() ? 0 : it->second;
}

bool PeerTable::oldest_of_name(std::string_view peer, const GuidPrefix& prefix) const {
  const auto mine = discovery_order_.find(prefix);
  if (mine == discovery_order_.end()) return true;
  const auto start_of = [&](const GuidPrefix& p) -> std::optional<StartKey> {
    const auto it = starts_.find(p);
    return it == starts_.end() ? std::nullopt : it->second;
  };
  const std::optional<StartKey> my_start = start_of(prefix);
  for (const auto& [other, announced] : names_) {
    if (other == prefix) continue;
    const std::optional<std::string> seen = seen_as(announced);
    if (!seen || *seen != peer) continue;
    const std::optional<StartKey> their_start = start_of(other);
    if (my_start && their_start && !(*my_start == *their_start)) {
      if (*their_start < *my_start) return false;
      continue;
    }
    const auto order = discovery_order_.find(other);
    if (order != discovery_order_.end() && order->second < mine->second) return false;
  }
  return true;
}

bool PeerTable::has_incarnation(std::string_view peer, std::uint64_t incarnation) const {
  for (const auto& [prefix, announced] : names_) {
    const std::optional<std::string> seen = seen_as(announced);
    if (seen && *seen == peer && (incarnation == 0 || this->incarnation(prefix) == incarnation))
      return true;
  }
  return false;
}

bool PeerTable::earlier_namesake(std::string_view peer, const StartKey& own_start,
                                 const GuidPrefix& own_prefix) const {
  for (const auto& [prefix, announced] : names_) {
    const std::optional<std::string> seen = seen_as(announced);
    if (!seen || *seen != peer) continue;
    const auto start = starts_.find(prefix);
    if (start == starts_.end() || !start->second) return true;
    const StartKey& theirs = *start->second;
    if (theirs < own_start || (theirs == own_start && prefix < own_prefix)) return true;
  }
  return false;
}

int PeerTable::count(std::string_view peer) const {
  int n = 0;
  for (const auto& [prefix, announced] : names_)
    if (const std::optional<std::string> seen = seen_as(announced); seen && *seen == peer) ++n;
  return n;
}

}  // namespace vantage::dds
