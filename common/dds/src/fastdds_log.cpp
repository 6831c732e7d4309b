#include "vantage/dds/fastdds_log.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <string>

namespace vantage::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

// Fast DDS warns about routine events (a reader unmatched at shutdown, data for a reader
// not created yet), so its warnings are details of the middleware: debug, and its info
// entries trace. Its errors are errors. At the default level (info) that shows what Fast
// DDS shows by default (errors only).
LogLevel level_of(fdds::Log::Kind kind) {
  switch (kind) {
    case fdds::Log::Kind::Error:
      return LogLevel::error;
    case fdds::Log::Kind::Warning:
      return LogLevel::debug;
    case fdds::Log::Kind::Info:
      return LogLevel::trace;
  }
  return LogLevel::error;
}

/// Fast DDS's verbosity that builds exactly the entries `level` keeps (Error entries are
/// always built: Fast DDS cannot switch them off, the sink drops them at `off`).
fdds::Log::Kind verbosity_for(LogLevel level) {
  if (level <= LogLevel::trace) return fdds::Log::Kind::Info;
  if (level <= LogLevel::debug) return fdds::Log::Kind::Warning;
  return fdds::Log::Kind::Error;
}

class ForwardingConsumer final : public fdds::LogConsumer {
 public:
  explicit ForwardingConsumer(LogSink& sink) : sink_(sink) {}
  // Called on Fast DDS's logging thread, one entry at a time.
  void Consume(const fdds::Log::Entry& entry) override {
    std::string line = "Fast DDS ";
    if (entry.context.category != nullptr) line += std::string(entry.context.category) + ": ";
    line += entry.message;
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' '))
      line.pop_back();
    for (char& c : line)
      if (c == '\n' || c == '\r') c = ' ';  // one message, one line
    sink_.write(level_of(entry.kind), line);
  }

 private:
  LogSink& sink_;
};

}  // namespace

FastDdsLogRoute::FastDdsLogRoute(LogSink& sink, LogLevel level) {
  fdds::Log::ClearConsumers();
  fdds::Log::RegisterConsumer(std::make_unique<ForwardingConsumer>(sink));
  fdds::Log::SetVerbosity(verbosity_for(level));
}

FastDdsLogRoute::~FastDdsLogRoute() {
  fdds::Log::Flush();
  fdds::Log::ClearConsumers();
  fdds::Log::SetVerbosity(fdds::Log::Kind::Error);  // Fast DDS's default
}

}  // namespace vantage::dds
