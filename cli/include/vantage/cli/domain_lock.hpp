#pragma once
// Choosing a DDS domain no other run on this machine uses, for `vantage run` without
// --domain (docs/protocol.md, "Runs"). No Fast DDS here: this looks at the UDP ports Fast
// DDS binds and at lock files; the launcher itself never joins a domain.
//
// A domain is taken when a participant on this machine binds one of its discovery ports
// (the RTPS default mapping, which Fast DDS uses: docs/protocol.md, "Ports"), or when
// another launcher holds its lock file, /tmp/vantage-domain-<d>.lock (flock, released when
// the launcher exits, however it exits).

#include <optional>
#include <string>
#include <vector>

namespace vantage::cli {

/// The RTPS default port mapping of Fast DDS for domain `domain` and participant id `p`.
[[nodiscard]] constexpr int metatraffic_unicast_port(int domain, int participant_id) {
  return 7400 + 250 * domain + 10 + 2 * participant_id;
}
[[nodiscard]] constexpr int user_unicast_port(int domain, int participant_id) {
  return 7400 + 250 * domain + 11 + 2 * participant_id;
}
/// Participant ids the Vantage profiles reach on one domain (maxInitialPeersRange).
inline constexpr int kParticipantIdsPerDomain = 32;

/// Whether a UDP socket on this machine holds one of the unicast ports of participant ids
/// 0 .. kParticipantIdsPerDomain-1 of `domain` on 127.0.0.1 (found by trying to bind them).
[[nodiscard]] bool domain_in_use(int domain);

/// An exclusive flock on "<dir>/vantage-domain-<domain>.lock", held while the object lives
/// (it is not passed on to child processes).
class DomainLock {
 public:
  /// Takes the lock without waiting; nothing when another process holds it. Throws
  /// std::runtime_error naming the file when it cannot be created or opened.
  [[nodiscard]] static std::optional<DomainLock> try_lock(int domain,
                                                          const std::string& dir = "/tmp");
  DomainLock(DomainLock&& other) noexcept;
  DomainLock& operator=(DomainLock&& other) noexcept;
  DomainLock(const DomainLock&) = delete;
  DomainLock& operator=(const DomainLock&) = delete;
  ~DomainLock();
  [[nodiscard]] int domain() const { return domain_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  DomainLock(int domain, std::string path, int fd)
      : domain_(domain), path_(std::move(path)), fd_(fd) {}
  int domain_ = -1;
  std::string path_;
  int fd_ = -1;
};

/// The order in which `vantage run` tries domains: 20..59 first, starting at
/// 20 + (seed mod 40), then every other domain 0..232 in order. (The tests use fixed
/// domains from 60 on, the benchmarks 200 on.)
[[nodiscard]] std::vector<int> domain_search_order(unsigned seed);

/// The first domain in domain_search_order(seed) whose lock this process gets and that is
/// not in use (domain_in_use), with its lock held; nothing when every domain is taken.
[[nodiscard]] std::optional<DomainLock> lock_free_domain(unsigned seed,
                                                         const std::string& dir = "/tmp");

}  // namespace vantage::cli
