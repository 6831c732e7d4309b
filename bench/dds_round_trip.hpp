#pragma once
// The floor under vantage_bench_dds's latencies: the round trip of a small sample between two
// processes over the same Fast DDS library, with the same profile (the built-in localhost-only
// one) and the same QoS (the clock topic's) as Vantage's own samples, but with none of
// Vantage's code on the path (no Bus, no validation, no node). bench/README.md says how the
// bench prints each latency as a multiple of it.

#include <chrono>
#include <filesystem>
#include <vector>

namespace vantage::bench {

/// The echo side: a participant on `domain` that writes every ping it takes back as a pong,
/// until a ping with k < 0 or `idle` without one. Returns the process's exit code (0 after
/// the final ping, 1 on a DDS failure or the idle timeout, with a message on stderr).
int run_pong(int domain, std::chrono::milliseconds idle);

/// Starts `self` with `pong_flag` and the domain (the echo side in its own process), waits for
/// both pairs of endpoints to match, sends `warmup` pings unmeasured, then `count` measured
/// ones, one at a time: each round trip is ping written -> its pong taken, in milliseconds.
/// Throws std::runtime_error on a DDS failure, a pong missing for 5 s or an echo process that
/// does not exit 0.
std::vector<double> measure_round_trips(const std::filesystem::path& self, const char* pong_flag,
                                        int domain, int count, int warmup);

}  // namespace vantage::bench
