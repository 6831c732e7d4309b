#include "vantage/model/noise.hpp"

#include <cmath>
#include <numbers>

namespace vantage {

std::uint64_t stable_hash(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace {

/// Uniform in (0, 1]: 53 random bits, never 0 (log(0) in Box-Muller).
double uniform_open0(std::uint64_t& state) {
  return (static_cast<double>(splitmix64(state) >> 11) + 1.0) * 0x1.0p-53;
}

}  // namespace

double standard_normal(std::uint64_t seed, const std::string& robot_id, int k,
                       const std::string& target_id) {
  std::uint64_t state = seed;
  state ^= stable_hash(robot_id) + 0x9E3779B97F4A7C15ull + (state << 6) + (state >> 2);
  state ^= stable_hash(target_id) + 0x9E3779B97F4A7C15ull + (state << 6) + (state >> 2);
  state ^= static_cast<std::uint64_t>(static_cast<std::int64_t>(k)) * 0xD1B54A32D192ED03ull;
  const double u1 = uniform_open0(state);
  const double u2 = uniform_open0(state);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace vantage
