#pragma once
// Run ids and the names that carry them (docs/protocol.md, "Runs"). Every process of a run
// is started with the same run id; its DDS participant announces "<name>@<run id>"
// ("world@run-4711-2f9c01ab", "agent/r1@run-4711-2f9c01ab") and its readers and writers use
// the run's partition, so that runs on one domain never exchange a sample, and the loss of
// a process of another run is never taken for one of ours.

#include <compare>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vantage {

/// The run id of processes started without --run-id: they form the run "default".
inline constexpr const char* kDefaultRunId = "default";
inline constexpr std::size_t kMaxRunIdLength = 48;

/// Why `run_id` cannot be a run id, "" when it can: 1 to kMaxRunIdLength characters, each a
/// letter, a digit, '.', '_' or '-' (so that it fits a participant name after an '@' and is
/// a DDS partition name without wildcards).
[[nodiscard]] std::string run_id_problem(std::string_view run_id);

/// A new run id, "run-<pid>-<8 random hex digits>": unique on this machine in practice.
[[nodiscard]] std::string new_run_id();

/// A new incarnation: a random non-zero 64-bit number a process draws at its start and
/// announces, so that a process started again under the same name is told apart from the
/// one before it (PeerLost, ClockMsg::planner in messages.hpp; docs/protocol.md "Liveness").
[[nodiscard]] std::uint64_t new_incarnation();

/// The DDS partition of every reader and writer of the run: "vantage-<run id>".
[[nodiscard]] std::string run_partition(std::string_view run_id);

/// The participant name a process of the run announces: "<name>@<run id>".
[[nodiscard]] std::string announced_participant_name(std::string_view name,
                                                     std::string_view run_id);

/// An announced participant name taken apart at its last '@': the process's name and its
/// run id. A name without '@' is of no run (run_id empty), e.g. a foreign participant.
struct ParticipantName {
  std::string name;
  std::string run_id;
};
[[nodiscard]] ParticipantName split_participant_name(std::string_view announced);

/// When a process of a run started: the order of two processes of one name and run that
/// meet in their discovery windows (docs/protocol.md, "Runs"). The earlier one goes on, the
/// later one refuses to start, so exactly one of them runs however close their starts were.
/// `vantage run` gives every process it starts its own key, so that of two launchers of one
/// run id all the processes of the earlier one go on. Written "<ns since the epoch>.<pid>"
/// (the pid orders starts in the same nanosecond).
struct StartKey {
  std::uint64_t ns = 0;   ///< wall clock (system_clock): comparable across hosts
  std::uint64_t pid = 0;  ///< of the process (or of its launcher)
  auto operator<=>(const StartKey&) const = default;
};

/// This process, now.
[[nodiscard]] StartKey start_key_now();
[[nodiscard]] std::string to_string(const StartKey& key);
/// The key `text` writes (to_string), nothing when it writes none.
[[nodiscard]] std::optional<StartKey> parse_start_key(std::string_view text);

}  // namespace vantage
