#pragma once
// The outcome of an operation that can fail, for the core and the node logic: they return a
// Status (or an Expected<T>: a value or the Status that says why there is none) and only the
// edges (file I/O, the DDS layer, the runner, the command line and the mains) throw, where
// the code becomes the documented exit code (docs/architecture.md, "The error rule").

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace vantage {

/// What kind of failure a Status is; an edge maps it to an exit code (docs/failures.md).
enum class StatusCode {
  ok,
  /// An input was refused (a scenario, a record line, a flag, generated trial options): the
  /// message names the file, key, line or flag. Exit code 2 where the input came from the user.
  invalid_input,
  /// The operation could not go on with valid input (a filter that lost its precision, a run
  /// with no robot left, a step that timed out): exit code 1.
  failed,
};

class [[nodiscard]] Status {
 public:
  /// Success.
  Status() = default;
  /// A failure; `message` names what failed (never empty).
  [[nodiscard]] static Status failure(std::string message) {
    return Status(StatusCode::failed, std::move(message));
  }
  /// A refused input; `message` names it (the file and key, the line, the flag).
  [[nodiscard]] static Status invalid_input(std::string message) {
    return Status(StatusCode::invalid_input, std::move(message));
  }
  [[nodiscard]] bool ok() const { return code_ == StatusCode::ok; }
  [[nodiscard]] StatusCode code() const { return code_; }
  /// "" on success.
  [[nodiscard]] const std::string& message() const { return message_; }
  /// The same failure with `prefix` before its message ("run.jsonl:3: " + ...).
  [[nodiscard]] Status prefixed(const std::string& prefix) const {
    return ok() ? *this : Status(code_, prefix + message_);
  }

 private:
  Status(StatusCode code, std::string message)
      : code_(code), message_(message.empty() ? std::string("failed") : std::move(message)) {}

  StatusCode code_ = StatusCode::ok;
  std::string message_;
};

/// A value, or the failure that says why there is none.
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}           // NOLINT: implicit, like std::optional
  Expected(Status failure) : status_(std::move(failure)) {  // NOLINT
    assert(!status_.ok() && "an Expected without a value holds a failure");
    if (status_.ok()) status_ = Status::failure("no value");
  }
  [[nodiscard]] bool ok() const { return value_.has_value(); }
  /// Success (a default Status) when there is a value.
  [[nodiscard]] const Status& status() const { return status_; }
  /// The value; only when ok() (else std::bad_optional_access: a bug of the caller).
  [[nodiscard]] T& value() & { return value_.value(); }
  [[nodiscard]] const T& value() const& { return value_.value(); }
  [[nodiscard]] T&& value() && { return std::move(value_.value()); }
  [[nodiscard]] T* operator->() { return &value_.value(); }
  [[nodiscard]] const T* operator->() const { return &value_.value(); }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace vantage
