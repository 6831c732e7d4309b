#pragma once
// Reproducible sensor noise for the simulated world.
//
// Why counter-based and not a stream (std::mt19937 drawn in order): the noise of robot r's
// bearing to target j at step k must be the same whether the run is in-process or spread
// over processes, whatever happened at other steps (a target out of view draws nothing, a
// robot may join late). So each draw is a pure function of (seed, robot id, k, target id).

#include <cstdint>
#include <string>

namespace vantage {

/// 64-bit FNV-1a of a string (stable across platforms and runs, unlike std::hash).
[[nodiscard]] std::uint64_t stable_hash(const std::string& text);

/// One step of the SplitMix64 generator: advances `state` by the golden-ratio increment and
/// returns 64 well-mixed bits. Also the stream behind the trial generator
/// (vantage/analysis/trials.hpp), which must be reproducible on every platform, unlike the
/// distributions of <random>.
[[nodiscard]] std::uint64_t splitmix64(std::uint64_t& state);

/// A standard normal draw determined by (seed, robot, k, target): SplitMix64 for two
/// uniforms, then Box-Muller.
[[nodiscard]] double standard_normal(std::uint64_t seed, const std::string& robot_id, int k,
                                     const std::string& target_id);

}  // namespace vantage
