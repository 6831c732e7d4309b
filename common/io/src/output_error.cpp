#include "vantage/io/output_error.hpp"

#include <cerrno>
#include <system_error>

namespace vantage {

std::string OutputError::last_system_error(const std::string& fallback) {
  const int code = errno;
  return code == 0 ? fallback : std::error_code(code, std::generic_category()).message();
}

}  // namespace vantage
