#pragma once
// DDS Security material of a mission (docs/protocol.md, "Security"; deploy/README.md):
// `vantage certs` and what `vantage run --secure` does before it starts the processes. Both
// call deploy/security/make-certs.sh, which holds the openssl steps and the permissions.

#include <iosfwd>
#include <string>

#include "vantage/model/types.hpp"

namespace vantage::cli {

/// The make-certs.sh this build uses: $VANTAGE_MAKE_CERTS if set and non-empty, else the
/// source tree's deploy/security/make-certs.sh (compiled in). Throws std::runtime_error
/// naming the path when it is not there.
[[nodiscard]] std::string make_certs_script();

/// Makes (or brings up to date: make-certs.sh is idempotent) the CA, one identity per
/// process of `scenario` (its robots, its planner.mode) and their signed permissions in
/// `directory`. make-certs.sh prints what it did on stdout. Throws std::invalid_argument
/// when the script refuses its input (e.g. a robot id a certificate subject cannot hold),
/// std::runtime_error when it fails otherwise.
void make_certificates(const Scenario& scenario, const std::string& directory);

/// `vantage certs --list`: the identities of `scenario` and, per host, the files of
/// `directory` that host needs (what to copy where).
void print_identities(std::ostream& out, const Scenario& scenario, const std::string& directory);

}  // namespace vantage::cli
