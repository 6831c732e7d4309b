// The Foxglove WebSocket server of the live view (docs/view.md, "Live view"). C++17: the
// one file that includes websocketpp 0.8.2, which does not compile as C++20.
#include "vantage/view/live_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace vantage::view {

namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::uint8_t kMessageData = 0x01;  // binary opcode of a message (foxglove.websocket.v1)

struct Client {
  std::string peer;
  std::map<std::uint32_t, std::size_t> subscriptions;  // subscription id -> channel index
  std::uint64_t sent = 0, dropped = 0;
};

}  // namespace

struct LiveServer::Impl {
  std::vector<LiveChannel> channels;
  LiveServerOptions options;
  Server server;
  std::thread thread;
  mutable std::mutex mutex;  // clients, and the counts of clients gone
  std::map<Handle, Client, std::owner_less<Handle>> clients;
  std::vector<LiveClientCount> gone;
  std::uint16_t port = 0;

  void log(LogLevel level, const std::string& text) const {
    options.logger.log(level, "view: " + text);
  }

  std::string advertise() const {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t i = 0; i < channels.size(); ++i)
      list.push_back({{"id", i + 1},
                      {"topic", channels[i].topic},
                      {"encoding", "json"},
                      {"schemaName", channels[i].schema_name},
                      {"schema", channels[i].schema},
                      {"schemaEncoding", "jsonschema"}});
    return nlohmann::json{{"op", "advertise"}, {"channels", list}}.dump();
  }

  void on_open(Handle h) {
    websocketpp::lib::error_code ec;
    auto con = server.get_con_from_hdl(h, ec);
    if (ec) return;
    const std::string peer = con->get_remote_endpoint();
    {
      std::lock_guard<std::mutex> lock(mutex);
      clients[h].peer = peer;
    }
    const nlohmann::json info = {{"op", "serverInfo"},
                                 {"name", "vantage"},
                                 {"capabilities", nlohmann::json::array()},
                                 {"supportedEncodings", {"json"}},
                                 {"metadata", nlohmann::json::object()},
                                 {"sessionId", std::to_string(port)}};
    server.send(h, info.dump(), websocketpp::frame::opcode::text, ec);
    if (!ec) server.send(h, advertise(), websocketpp::frame::opcode::text, ec);
    log(LogLevel::info, "client " + peer + " connected");
  }

  void on_close(Handle h) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = clients.find(h);
    if (it == clients.end()) return;
    log(LogLevel::info, "client " + it->second.peer + " left: " + std::to_string(it->second.sent) +
                            " messages sent, " + std::to_string(it->second.dropped) + " dropped");
    gone.push_back({it->second.peer, it->second.sent, it->second.dropped});
    clients.erase(it);
  }

  // Client operations: subscribe and unsubscribe; anything else is refused with a status
  // message (the server has no capabilities beyond them).
  void on_message(Handle h, const Server::message_ptr& message) {
    nlohmann::json op;
    try {
      op = nlohmann::json::parse(message->get_payload());
    } catch (const nlohmann::json::exception&) {
      return status(h, "not a JSON operation");
    }
    std::lock_guard<std::mutex> lock(mutex);
    auto it = clients.find(h);
    if (it == clients.end() || !op.is_object()) return;
    const std::string name = op.value("op", "");
    try {
      if (name == "subscribe") {
        for (const auto& s : op.at("subscriptions")) {
          const auto channel = s.at("channelId").get<std::uint64_t>();
          if (channel < 1 || channel > channels.size()) continue;
          it->second.subscriptions[s.at("id").get<std::uint32_t>()] = channel - 1;
        }
      } else if (name == "unsubscribe") {
        for (const auto& id : op.at("subscriptionIds"))
          it->second.subscriptions.erase(id.get<std::uint32_t>());
      }
    } catch (const nlohmann::json::exception&) {
      // A malformed operation changes nothing (validated like every input, docs/view.md).
    }
  }

  void status(Handle h, const std::string& text) {
    websocketpp::lib::error_code ec;
    server.send(h, nlohmann::json{{"op", "status"}, {"level", 1}, {"message", text}}.dump(),
                websocketpp::frame::opcode::text, ec);
  }
};

LiveServer::LiveServer(std::vector<LiveChannel> channels, const LiveServerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.channels = std::move(channels);
  s.options = options;
  s.server.clear_access_channels(websocketpp::log::alevel::all);
  s.server.clear_error_channels(websocketpp::log::elevel::all);
  s.server.init_asio();
  // Connections of a run before linger in TIME_WAIT; a listener still there refuses all the same.
  s.server.set_reuse_addr(true);
  // Only clients that speak foxglove.websocket.v1 (the Foxglove/Lichtblick apps, the
  // @foxglove/ws-protocol client).
  s.server.set_validate_handler([this](Handle h) {
    auto con = impl_->server.get_con_from_hdl(h);
    for (const std::string& p : con->get_requested_subprotocols())
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    return false;
  });
  s.server.set_open_handler([this](Handle h) { impl_->on_open(h); });
  s.server.set_close_handler([this](Handle h) { impl_->on_close(h); });
  s.server.set_fail_handler([this](Handle h) { impl_->on_close(h); });
  s.server.set_message_handler(
      [this](Handle h, Server::message_ptr m) { impl_->on_message(h, m); });
  // A small kernel send buffer: what a stuck client cannot take waits in its own queue,
  // which is bounded, instead of in the kernel's (docs/view.md).
  s.server.set_tcp_post_init_handler([this](Handle h) {
    websocketpp::lib::error_code ec;
    auto con = impl_->server.get_con_from_hdl(h, ec);
    if (ec) return;
    asio::error_code ignored;
    con->get_socket().set_option(asio::socket_base::send_buffer_size(64 * 1024), ignored);
  });
  websocketpp::lib::error_code ec;
  const asio::ip::address address = asio::ip::make_address(s.options.address, ec);
  if (ec)
    throw std::invalid_argument("view: --view-address '" + s.options.address +
                                "' is not an IP address");
  s.server.listen(asio::ip::tcp::endpoint(address, s.options.port), ec);
  if (ec)
    throw std::invalid_argument("view: cannot listen on " + s.options.address + ":" +
                                std::to_string(s.options.port) + ": " + ec.message());
  s.server.start_accept(ec);
  if (ec)
    throw std::invalid_argument("view: cannot accept on port " + std::to_string(s.options.port) +
                                ": " + ec.message());
  asio::error_code local_ec;
  s.port = s.server.get_local_endpoint(local_ec).port();
  s.thread = std::thread([this] { impl_->server.run(); });
}

LiveServer::~LiveServer() {
  Impl& s = *impl_;
  websocketpp::lib::error_code ec;
  s.server.stop_listening(ec);
  std::vector<Handle> open;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    for (const auto& [h, c] : s.clients) open.push_back(h);
  }
  for (const Handle& h : open)
    s.server.close(h, websocketpp::close::status::going_away, "the run ended", ec);
  // Closing waits for the peers' answers; one that does not answer (stuck) is cut soon.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      if (s.clients.empty()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  s.server.stop();
  if (s.thread.joinable()) s.thread.join();
  std::lock_guard<std::mutex> lock(s.mutex);
  for (const auto& [h, c] : s.clients) s.gone.push_back({c.peer, c.sent, c.dropped});
  for (const auto& c : s.gone)
    s.log(c.dropped > 0 ? LogLevel::warn : LogLevel::info,
          "client " + c.peer + ": " + std::to_string(c.sent) + " messages sent, " +
              std::to_string(c.dropped) + " dropped" +
              (c.dropped > 0 ? " (it did not keep up)" : ""));
}

void LiveServer::publish(std::size_t channel, std::uint64_t log_time, const std::string& data) {
  Impl& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  for (auto& [h, c] : s.clients) {
    for (const auto& [id, subscribed] : c.subscriptions) {
      if (subscribed != channel) continue;
      websocketpp::lib::error_code ec;
      auto con = s.server.get_con_from_hdl(h, ec);
      if (ec) continue;
      if (con->get_buffered_amount() + data.size() > s.options.queue_bytes) {
        ++c.dropped;
        continue;
      }
      std::string frame(1 + 4 + 8 + data.size(), '\0');
      frame[0] = static_cast<char>(kMessageData);
      for (int i = 0; i < 4; ++i) frame[1 + i] = static_cast<char>((id >> (8 * i)) & 0xFFU);
      for (int i = 0; i < 8; ++i) frame[5 + i] = static_cast<char>((log_time >> (8 * i)) & 0xFFU);
      frame.replace(13, data.size(), data);
      // send() only queues the frame (the server's thread writes it): it does not wait.
      con->send(frame, websocketpp::frame::opcode::binary);
      ++c.sent;
    }
  }
}

void LiveServer::drain(int timeout_ms) {
  Impl& s = *impl_;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < deadline) {
    std::size_t waiting = 0;
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      for (const auto& [h, c] : s.clients) {
        if (c.dropped > 0) continue;  // it did not keep up: waiting for it would slow the run's end
        websocketpp::lib::error_code ec;
        auto con = s.server.get_con_from_hdl(h, ec);
        if (!ec) waiting += con->get_buffered_amount();
      }
    }
    if (waiting == 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool LiveServer::wait_for_clients(std::size_t clients, int timeout_ms) {
  Impl& s = *impl_;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (true) {
    std::size_t ready = 0;
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      for (const auto& [h, c] : s.clients)
        ready += c.subscriptions.size() >= s.channels.size() ? 1 : 0;
    }
    if (ready >= clients) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::uint16_t LiveServer::port() const { return impl_->port; }

std::vector<LiveClientCount> LiveServer::counts() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<LiveClientCount> out = impl_->gone;
  for (const auto& [h, c] : impl_->clients) out.push_back({c.peer, c.sent, c.dropped});
  return out;
}

std::string live_view_port_problem(const std::string& address, int port) {
  if (port < 0 || port > 65535) return "--view " + std::to_string(port) + " is not a port";
  if (port == 0) return {};
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, address.c_str(), &at.sin_addr) != 1)
    return "--view-address '" + address + "' is not an IPv4 address";
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return std::string("cannot open a socket: ") + std::strerror(errno);
  // As the server: a listener refuses, a closed run's TIME_WAIT does not.
  const int reuse = 1;
  (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &reuse, sizeof reuse);
  const int bound = ::bind(fd, reinterpret_cast<const sockaddr*>(&at), sizeof at);
  const int error = errno;
  ::close(fd);
  if (bound == 0) return {};
  return "the live view cannot listen on " + address + ":" + std::to_string(port) + ": " +
         std::strerror(error) + " (another --view on that port? choose another with --view PORT)";
}

std::string live_view_url(const std::string& address, std::uint16_t port) {
  const std::string ws = "ws://" + address + ":" + std::to_string(port);
  return ws +
         " (in Foxglove or Lichtblick: open a Foxglove WebSocket connection to it, e.g. "
         "https://app.foxglove.dev/?ds=foxglove-websocket&ds.url=" +
         ws + ")";
}

}  // namespace vantage::view
