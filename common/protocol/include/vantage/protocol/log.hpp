#pragma once
// The logging interface of the core and of node logic. No logging library here: the
// executables (common/app) install a sink that writes through spdlog, with the process name
// and the level on each line; tests and in-process code may pass none (messages dropped)
// or their own.

#include <cstdint>
#include <string_view>

namespace vantage {

/// Severity, lowest first. `off` is only a threshold (nothing is logged at it).
enum class LogLevel : std::uint8_t { trace, debug, info, warn, error, off };

/// Where log messages go. Implementations filter by level and must be safe to call from
/// any thread (the DDS layer logs from its listener threads).
class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void write(LogLevel level, std::string_view message) = 0;
};

/// A handle to a sink, or to none: then every message is dropped. Cheap to copy; the sink
/// must outlive every handle to it.
class Logger {
 public:
  Logger() = default;
  explicit Logger(LogSink& sink) : sink_(&sink) {}
  void log(LogLevel level, std::string_view message) const {
    if (sink_ != nullptr) sink_->write(level, message);
  }
  void debug(std::string_view message) const { log(LogLevel::debug, message); }
  void info(std::string_view message) const { log(LogLevel::info, message); }
  void warn(std::string_view message) const { log(LogLevel::warn, message); }
  void error(std::string_view message) const { log(LogLevel::error, message); }

 private:
  LogSink* sink_ = nullptr;
};

}  // namespace vantage
