#pragma once
// The live view (docs/view.md, "Live view"): a Foxglove WebSocket server
// (foxglove.websocket.v1: serverInfo, advertise, subscribe/unsubscribe, binary message
// data) that serves the view's channels as the run writes its lines. Bound to 127.0.0.1
// unless told otherwise (the house rule: no traffic leaves the machine by default). Several
// clients at once; publish() never waits for a client: each client has a bounded send
// queue, and what does not fit is dropped and counted, so a slow or stuck client never
// slows the run. This header is C++17 and C++20 alike (the server's source is C++17:
// websocketpp 0.8.2 does not compile as C++20).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vantage/protocol/log.hpp"

namespace vantage::view {

struct LiveChannel {
  std::string topic, schema_name, schema;  ///< as ViewChannel
};

struct LiveServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8765;  ///< 0: any free port (port() tells which)
  /// Bytes a client may have waiting to be sent before its messages are dropped.
  std::size_t queue_bytes = std::size_t{4} << 20;
  Logger logger;
};

struct LiveClientCount {
  std::string peer;  ///< "127.0.0.1:53422"
  std::uint64_t sent = 0, dropped = 0;
};

class LiveServer {
 public:
  /// Listens at once; throws std::invalid_argument naming the address and port when it
  /// cannot (in use, not an address of this machine).
  LiveServer(std::vector<LiveChannel> channels, const LiveServerOptions& options);
  /// Closes every connection and logs each client's sent and dropped messages.
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  /// Sends the message to every client subscribed to `channel` (index into the channels),
  /// or drops it for a client whose queue is full. Never blocks on a client.
  void publish(std::size_t channel, std::uint64_t log_time, const std::string& data);
  /// Waits (up to `timeout_ms`) until the queue of every client that kept up (none of its
  /// messages dropped) is empty or its connection gone, so that the last line reaches them
  /// before the process ends.
  void drain(int timeout_ms);
  /// Waits (up to `timeout_ms`) until `clients` clients have subscribed to every channel;
  /// whether they did.
  bool wait_for_clients(std::size_t clients, int timeout_ms);

  [[nodiscard]] std::uint16_t port() const;
  [[nodiscard]] std::vector<LiveClientCount> counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Why a live view could not listen on `address` (IPv4) and `port`, checked by binding it
/// as the server would: "" when it can (or port 0, any free one), else e.g. "--view-address
/// 'x' is not an IPv4 address" or "the live view cannot listen on 127.0.0.1:8765: Address
/// already in use (another --view on that port? choose another with --view PORT)". So a
/// process refuses a taken port before it starts anything (docs/view.md).
[[nodiscard]] std::string live_view_port_problem(const std::string& address, int port);

/// "ws://ADDRESS:PORT", and the Foxglove/Lichtblick web app's address that opens it.
[[nodiscard]] std::string live_view_url(const std::string& address, std::uint16_t port);

}  // namespace vantage::view
