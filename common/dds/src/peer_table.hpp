#pragma once
// The remote participants a Bus sees, apart from its topics (docs/protocol.md, "Liveness"):
// what each announced (name, incarnation, start), the order they were discovered in, and
// which of the processes of one name the run counts on. The Bus guards it with its state
// mutex. Not part of the public API.

#include <cstdint>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/protocol/run_id.hpp"

namespace vantage::dds {

using GuidPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;

/// What a participant announced in discovery (its name, incarnation and start).
struct Announcement {
  std::string name;
  std::uint64_t incarnation = 0;
  std::optional<StartKey> start;
};

class PeerTable {
 public:
  /// `run_id`: the Bus's run (empty: none, every participant is reported by its name).
  explicit PeerTable(std::string run_id) : run_id_(std::move(run_id)) {}

  /// How the Bus reports a remote participant: by its name without the run id if it is of
  /// our run, not at all if it is of another (or of none); by the name it announced when
  /// the Bus has no run id.
  [[nodiscard]] std::optional<std::string> seen_as(const std::string& announced) const;

  /// A remote participant becomes a peer, with everything kept of it (erased together in
  /// remove); a known one takes the new announcement unless `keep_first` (secured: a peer
  /// keeps what it announced when it was authenticated).
  void admit(const GuidPrefix& prefix, const Announcement& announced, bool keep_first);

  /// The peer that left, if it was one: its name in our run (none: of another run), the
  /// incarnation it announced, and whether the run counted on it (oldest_of_name).
  struct Left {
    std::optional<std::string> name;
    std::uint64_t incarnation = 0;
    bool counted_on = false;
  };
  /// Forgets the peer `prefix` (`peer`: the name it left under; empty: the one it announced).
  [[nodiscard]] std::optional<Left> remove(const GuidPrefix& prefix, const std::string& peer);

  /// The name the peer `prefix` announced, or null.
  [[nodiscard]] const std::string* announced_name(const GuidPrefix& prefix) const;
  [[nodiscard]] bool contains(const GuidPrefix& prefix) const { return names_.count(prefix) != 0; }
  /// Names of the peers the Bus reports.
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] std::uint64_t incarnation(const GuidPrefix& prefix) const;
  /// Whether the participant `prefix` (named `peer` in our run) is the one of its name the
  /// run counts on among those present: the one that started first (their announced starts,
  /// the same order for every observer: of two started at once, the one that stays), and of
  /// equal or unknown starts (the same command started again, which repeats its start key)
  /// the one discovered first.
  [[nodiscard]] bool oldest_of_name(std::string_view peer, const GuidPrefix& prefix) const;
  /// A peer named `peer` of that incarnation (0: any) is present.
  [[nodiscard]] bool has_incarnation(std::string_view peer, std::uint64_t incarnation) const;
  /// Whether a peer named `peer` (of our run) started before the participant (`own_start`,
  /// `own_prefix`) asking (see Bus::wait_for_earlier_namesake).
  [[nodiscard]] bool earlier_namesake(std::string_view peer, const StartKey& own_start,
                                      const GuidPrefix& own_prefix) const;
  /// Peers named `peer` present.
  [[nodiscard]] int count(std::string_view peer) const;
  [[nodiscard]] bool has(std::string_view peer) const { return has_incarnation(peer, 0); }

 private:
  std::string run_id_;
  std::map<GuidPrefix, std::string> names_;              // as announced
  std::map<GuidPrefix, std::uint64_t> incarnations_;     // as announced (kIncarnationProperty)
  std::map<GuidPrefix, std::uint64_t> discovery_order_;  // of the participants present
  std::uint64_t discovered_count_ = 0;
  /// The start each of them announced (kStartKeyProperty); none: it announced none.
  std::map<GuidPrefix, std::optional<StartKey>> starts_;
};

}  // namespace vantage::dds
