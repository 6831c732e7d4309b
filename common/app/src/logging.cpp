#include "vantage/app/logging.hpp"

#include <spdlog/logger.h>
#include <spdlog/sinks/stdout_sinks.h>

#include <array>
#include <memory>
#include <mutex>
#include <utility>

namespace vantage::app {
namespace {

constexpr std::array<LogLevel, 6> kLevels = {LogLevel::trace, LogLevel::debug, LogLevel::info,
                                             LogLevel::warn,  LogLevel::error, LogLevel::off};

spdlog::level::level_enum to_spdlog(LogLevel level) {
  switch (level) {
    case LogLevel::trace:
      return spdlog::level::trace;
    case LogLevel::debug:
      return spdlog::level::debug;
    case LogLevel::info:
      return spdlog::level::info;
    case LogLevel::warn:
      return spdlog::level::warn;
    case LogLevel::error:
      return spdlog::level::err;
    case LogLevel::off:
      return spdlog::level::off;
  }
  return spdlog::level::info;
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& process, LogLevel level) {
  // stderr_sink_mt writes each formatted line with one fwrite under a mutex shared by every
  // console sink of the process, then flushes: lines of different threads never mix.
  auto logger =
      std::make_shared<spdlog::logger>(process, std::make_shared<spdlog::sinks::stderr_sink_mt>());
  logger->set_pattern("[%n] %l: %v");
  logger->set_level(to_spdlog(level));
  logger->flush_on(spdlog::level::trace);
  return logger;
}

class SpdlogSink final : public LogSink {
 public:
  SpdlogSink() : logger_(make_logger("vantage", LogLevel::info)) {}

  void reset(const std::string& process, LogLevel level) {
    auto fresh = make_logger(process, level);
    std::lock_guard lock(mutex_);
    logger_ = std::move(fresh);
    level_ = level;
  }

  void write(LogLevel level, std::string_view message) override {
    if (level == LogLevel::off) return;
    std::shared_ptr<spdlog::logger> logger;
    {
      std::lock_guard lock(mutex_);
      logger = logger_;
    }
    logger->log(to_spdlog(level), "{}", message);
  }

  LogLevel level() const {
    std::lock_guard lock(mutex_);
    return level_;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<spdlog::logger> logger_;
  LogLevel level_ = LogLevel::info;
};

SpdlogSink& sink() {
  // Never destroyed: Fast DDS's log thread and other threads may still log while static
  // objects are being destroyed at exit.
  static SpdlogSink* const instance = new SpdlogSink();
  return *instance;
}

}  // namespace

const char* to_string(LogLevel level) {
  switch (level) {
    case LogLevel::trace:
      return "trace";
    case LogLevel::debug:
      return "debug";
    case LogLevel::info:
      return "info";
    case LogLevel::warn:
      return "warn";
    case LogLevel::error:
      return "error";
    case LogLevel::off:
      return "off";
  }
  return "?";
}

std::optional<LogLevel> parse_log_level(std::string_view name) {
  for (LogLevel level : kLevels)
    if (name == to_string(level)) return level;
  return std::nullopt;
}

void setup_logging(const std::string& process, LogLevel level) { sink().reset(process, level); }

LogSink& log_sink() { return sink(); }

Logger logger() { return Logger(sink()); }

LogLevel log_level() { return sink().level(); }

void log_lines(const Logger& logger, LogLevel level, std::string_view text) {
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    if (!line.empty()) logger.log(level, line);
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
}

}  // namespace vantage::app
