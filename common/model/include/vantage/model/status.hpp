#pragma once
// The outcome of an operation that can fail, for the core and node logic: they report
// (a Status, a PlanResult, a Rejection) and only the edges (the DDS layer, the runner, the
// command line and the mains) throw.

#include <string>
#include <utility>

namespace vantage {

class [[nodiscard]] Status {
 public:
  /// Success.
  Status() = default;
  /// A failure; `message` names what failed (never empty).
  [[nodiscard]] static Status failure(std::string message) {
    Status s;
    s.ok_ = false;
    s.message_ = message.empty() ? std::string("failed") : std::move(message);
    return s;
  }
  [[nodiscard]] bool ok() const { return ok_; }
  /// "" on success.
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  bool ok_ = true;
  std::string message_;
};

}  // namespace vantage
