#pragma once
// The error of a run output that could not be written (docs/failures.md): the run record
// (run.jsonl) and the plot (plot.svg). Thrown by their writers; the processes and the
// command line turn it into exit_code::output_error, so a full disk or a read-only
// directory ends the run at once, naming the file, instead of leaving a record cut short.

#include <stdexcept>
#include <string>

namespace vantage {

class OutputError : public std::runtime_error {
 public:
  /// what(): "cannot write <path>: <reason>".
  OutputError(const std::string& path, const std::string& reason)
      : std::runtime_error("cannot write " + path + ": " + reason), path_(path) {}
  [[nodiscard]] const std::string& path() const { return path_; }

  /// The reason of the last failed system call (errno), e.g. "No space left on device";
  /// `fallback` when errno says nothing.
  [[nodiscard]] static std::string last_system_error(const std::string& fallback);

 private:
  std::string path_;
};

}  // namespace vantage
