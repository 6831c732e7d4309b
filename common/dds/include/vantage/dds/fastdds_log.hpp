#pragma once
// Fast DDS's own log, routed through a vantage::LogSink, so that its lines come out like
// every other line of the process (one line per message, the process name, the level) and
// never interleave with them. No Fast DDS headers here.

#include "vantage/protocol/log.hpp"

namespace vantage::dds {

/// While it lives, Fast DDS logs through `sink` only: its default consumer (which prints
/// to stdout) is removed and one consumer forwards every entry as one message ("Fast DDS
/// <category>: <message>"), Error as error, Warning as debug, Info as trace. Fast DDS's
/// verbosity follows `level`, so it builds no entry the sink would drop. On destruction
/// the entries queued so far are consumed, then Fast DDS logs nowhere (at its default
/// verbosity). One at a time per process; `sink` must outlive it.
class FastDdsLogRoute {
 public:
  FastDdsLogRoute(LogSink& sink, LogLevel level);
  ~FastDdsLogRoute();
  FastDdsLogRoute(const FastDdsLogRoute&) = delete;
  FastDdsLogRoute& operator=(const FastDdsLogRoute&) = delete;
};

}  // namespace vantage::dds
