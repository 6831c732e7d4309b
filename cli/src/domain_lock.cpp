#include "vantage/cli/domain_lock.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "vantage/protocol/messages.hpp"

namespace vantage::cli {

namespace {

/// Whether binding 127.0.0.1:port fails because the port is taken. A socket bound by Fast
/// DDS to 127.0.0.1 or to any address makes this bind fail (no SO_REUSEADDR here).
bool port_taken(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool taken = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 &&
                     errno == EADDRINUSE;
  ::close(fd);
  return taken;
}

}  // namespace

bool domain_in_use(int domain) {
  for (int p = 0; p < kParticipantIdsPerDomain; ++p)
    if (port_taken(metatraffic_unicast_port(domain, p)) || port_taken(user_unicast_port(domain, p)))
      return true;
  return false;
}

std::optional<DomainLock> DomainLock::try_lock(int domain, const std::string& dir) {
  const std::string path = dir + "/vantage-domain-" + std::to_string(domain) + ".lock";
  // Read-only is enough for flock, and works on a lock file another user created.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0)
    throw std::runtime_error("cannot open the domain lock file " + path + ": " +
                             std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return std::nullopt;
  }
  return DomainLock(domain, path, fd);
}

DomainLock::DomainLock(DomainLock&& other) noexcept
    : domain_(other.domain_), path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)) {}

DomainLock& DomainLock::operator=(DomainLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    domain_ = other.domain_;
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

DomainLock::~DomainLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

std::vector<int> domain_search_order(unsigned seed) {
  constexpr int first = 20, count = 40;
  std::vector<int> order;
  for (int i = 0; i < count; ++i)
    order.push_back(first + static_cast<int>((seed + static_cast<unsigned>(i)) % count));
  for (int d = 0; d <= kMaxDomainId; ++d)
    if (d < first || d >= first + count) order.push_back(d);
  return order;
}

std::optional<DomainLock> lock_free_domain(unsigned seed, const std::string& dir) {
  for (const int domain : domain_search_order(seed)) {
    std::optional<DomainLock> lock = DomainLock::try_lock(domain, dir);
    // Ports after the lock: a launcher that holds the lock may not have started its
    // processes yet, and one that has, holds the lock.
    if (lock && !domain_in_use(domain)) return lock;
  }
  return std::nullopt;
}

}  // namespace vantage::cli
