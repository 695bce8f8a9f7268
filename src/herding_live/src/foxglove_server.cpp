#include "herding_live/foxglove_server.hpp"

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace herding_live {

namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
using json = nlohmann::json;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
// Binary opcodes of server messages (the protocol's "Message Data" and "Time").
constexpr std::uint8_t kMessageData = 0x01;
constexpr std::uint8_t kTime = 0x02;
// Status levels.
constexpr int kWarning = 1;
constexpr int kError = 2;

void put_le(std::string* out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

json advertisement(FoxgloveServer::ChannelId id, const ChannelSpec& c) {
  return {{"id", id},
          {"topic", c.topic},
          {"encoding", c.encoding},
          {"schemaName", c.schema_name},
          {"schema", c.schema},
          {"schemaEncoding", c.schema_encoding}};
}

}  // namespace

struct FoxgloveServer::Impl {
  struct Client {
    std::map<std::uint32_t, ChannelId> subscriptions;  // subscription id -> channel
  };
  struct Latched {
    std::uint64_t log_time_ns = 0;
    std::shared_ptr<const std::string> payload;
  };

  FoxgloveServerOptions options;
  Server server;
  std::thread io_thread;
  std::uint16_t port = 0;

  // Only on the I/O thread.
  std::map<Handle, Client, std::owner_less<Handle>> clients;

  mutable std::mutex mutex;  // everything below
  std::condition_variable closed;
  std::map<ChannelId, ChannelSpec> channels;
  std::map<ChannelId, std::size_t> subscribers;
  std::map<ChannelId, Latched> latched;
  ServerStats stats;
  ChannelId next_channel = 1;
  bool stopping = false, stopped = false;

  void send_text(Handle h, const json& message) {
    websocketpp::lib::error_code ec;
    server.send(h, message.dump(), websocketpp::frame::opcode::text, ec);
  }

  void status(Handle h, int level, const std::string& text) {
    send_text(h, {{"op", "status"}, {"level", level}, {"message", text}});
  }

  // A message to one subscription, unless that client is too far behind.
  void send_data(Handle h, std::uint32_t subscription, std::uint64_t log_time_ns,
                 const std::string& payload) {
    websocketpp::lib::error_code ec;
    auto con = server.get_con_from_hdl(h, ec);
    if (ec) return;
    if (con->get_buffered_amount() > options.max_buffered_bytes) {
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.messages_dropped;
      return;
    }
    std::string frame;
    frame.reserve(13 + payload.size());
    frame.push_back(static_cast<char>(kMessageData));
    put_le(&frame, subscription, 4);
    put_le(&frame, log_time_ns, 8);
    frame += payload;
    con->send(frame, websocketpp::frame::opcode::binary);
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.messages_sent;
  }

  void on_open(Handle h) {
    clients.emplace(h, Client{});
    json adverts = json::array();
    {
      std::lock_guard<std::mutex> lock(mutex);
      stats.clients = clients.size();
      for (const auto& [id, c] : channels) adverts.push_back(advertisement(id, c));
    }
    send_text(h, {{"op", "serverInfo"},
                  {"name", options.name},
                  {"capabilities", {"time"}},
                  {"supportedEncodings", json::array()},
                  {"metadata", json::object()},
                  {"sessionId",
                   std::to_string(std::chrono::system_clock::now().time_since_epoch().count())}});
    if (!adverts.empty()) send_text(h, {{"op", "advertise"}, {"channels", adverts}});
  }

  void on_close(Handle h) {
    auto it = clients.find(h);
    if (it == clients.end()) return;
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [sub, channel] : it->second.subscriptions) --subscribers[channel];
    clients.erase(it);
    stats.clients = clients.size();
    if (stopping && clients.empty()) closed.notify_all();
  }

  void subscribe(Handle h, Client& client, const json& request) {
    for (const json& s : request.at("subscriptions")) {
      const auto sub = s.at("id").get<std::uint32_t>();
      const auto channel = s.at("channelId").get<ChannelId>();
      std::optional<Latched> last;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (channels.count(channel) == 0) {
          status(h, kError, "subscribe: no channel " + std::to_string(channel));
          continue;
        }
        if (client.subscriptions.count(sub) != 0) {
          status(h, kError, "subscribe: subscription id " + std::to_string(sub) + " in use");
          continue;
        }
        client.subscriptions[sub] = channel;
        ++subscribers[channel];
        if (auto l = latched.find(channel); l != latched.end()) last = l->second;
      }
      if (last) send_data(h, sub, last->log_time_ns, *last->payload);
    }
  }

  void unsubscribe(Client& client, const json& request) {
    for (const json& id : request.at("subscriptionIds")) {
      auto it = client.subscriptions.find(id.get<std::uint32_t>());
      if (it == client.subscriptions.end()) continue;
      std::lock_guard<std::mutex> lock(mutex);
      --subscribers[it->second];
      client.subscriptions.erase(it);
    }
  }

  void on_message(Handle h, const Server::message_ptr& message) {
    auto it = clients.find(h);
    if (it == clients.end()) return;
    if (message->get_opcode() != websocketpp::frame::opcode::text) {
      status(h, kError, "binary client messages need clientPublish, which this server lacks");
      return;
    }
    try {
      const json request = json::parse(message->get_payload());
      const std::string op = request.at("op").get<std::string>();
      if (op == "subscribe") {
        subscribe(h, it->second, request);
      } else if (op == "unsubscribe") {
        unsubscribe(it->second, request);
      } else {
        status(h, kWarning, "unsupported operation: " + op);
      }
    } catch (const std::exception& e) {
      status(h, kError, std::string("bad request: ") + e.what());
    }
  }

  // A new channel: on the I/O thread, to every client connected.
  void advertise(ChannelId id, const ChannelSpec& c) {
    const json message = {{"op", "advertise"}, {"channels", json::array({advertisement(id, c)})}};
    for (const auto& [h, client] : clients) send_text(h, message);
  }

  void deliver(ChannelId channel, std::uint64_t log_time_ns,
               const std::shared_ptr<const std::string>& payload) {
    for (const auto& [h, client] : clients) {
      for (const auto& [sub, ch] : client.subscriptions)
        if (ch == channel) send_data(h, sub, log_time_ns, *payload);
    }
  }

  void time(std::uint64_t time_ns) {
    std::string frame(1, static_cast<char>(kTime));
    put_le(&frame, time_ns, 8);
    websocketpp::lib::error_code ec;
    for (const auto& [h, client] : clients)
      server.send(h, frame, websocketpp::frame::opcode::binary, ec);
  }
};

FoxgloveServer::FoxgloveServer(FoxgloveServerOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = std::move(options);
  s.server.clear_access_channels(websocketpp::log::alevel::all);
  s.server.clear_error_channels(websocketpp::log::elevel::all);
  websocketpp::lib::error_code ec;
  s.server.init_asio(ec);
  // Only clients that speak the protocol: Foxglove asks for it by name.
  s.server.set_validate_handler([&s](Handle h) {
    auto con = s.server.get_con_from_hdl(h);
    for (const std::string& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    }
    return false;
  });
  s.server.set_open_handler([&s](Handle h) { s.on_open(h); });
  s.server.set_close_handler([&s](Handle h) { s.on_close(h); });
  s.server.set_fail_handler([&s](Handle h) { s.on_close(h); });
  s.server.set_message_handler(
      [&s](Handle h, const Server::message_ptr& m) { s.on_message(h, m); });
  s.server.set_close_handshake_timeout(500);
  s.server.set_reuse_addr(true);
  const std::string where = s.options.address + ":" + std::to_string(s.options.port);
  asio::error_code aec;
  const auto address = asio::ip::make_address(s.options.address, aec);
  if (aec) throw std::runtime_error("live view: bad address " + s.options.address);
  if (!ec) s.server.listen(asio::ip::tcp::endpoint(address, s.options.port), ec);
  if (!ec) s.server.start_accept(ec);
  if (ec) throw std::runtime_error("live view: cannot listen on " + where + ": " + ec.message());
  s.port = s.server.get_local_endpoint(aec).port();
  s.io_thread = std::thread([&s] { s.server.run(); });
}

FoxgloveServer::~FoxgloveServer() { stop(); }

std::uint16_t FoxgloveServer::port() const { return impl_->port; }

FoxgloveServer::ChannelId FoxgloveServer::add_channel(const ChannelSpec& channel) {
  Impl& s = *impl_;
  ChannelId id = 0;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    id = s.next_channel++;
    s.channels[id] = channel;
    s.subscribers[id] = 0;
    if (s.stopped) return id;
  }
  asio::post(s.server.get_io_service(), [&s, id, channel] { s.advertise(id, channel); });
  return id;
}

void FoxgloveServer::publish(ChannelId channel, std::uint64_t log_time_ns, const void* data,
                             std::size_t size) {
  Impl& s = *impl_;
  auto payload = std::make_shared<const std::string>(static_cast<const char*>(data), size);
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    const auto c = s.channels.find(channel);
    if (c == s.channels.end() || s.stopped) return;
    if (c->second.latched) s.latched[channel] = {log_time_ns, payload};
    // Nobody to send to: no copy, no wake-up of the I/O thread.
    if (s.subscribers[channel] == 0) return;
  }
  asio::post(s.server.get_io_service(),
             [&s, channel, log_time_ns, payload] { s.deliver(channel, log_time_ns, payload); });
}

void FoxgloveServer::broadcast_time(std::uint64_t time_ns) {
  Impl& s = *impl_;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (s.stopped || s.stats.clients == 0) return;
  }
  asio::post(s.server.get_io_service(), [&s, time_ns] { s.time(time_ns); });
}

std::size_t FoxgloveServer::subscribers(ChannelId channel) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto it = impl_->subscribers.find(channel);
  return it == impl_->subscribers.end() ? 0 : it->second;
}

ServerStats FoxgloveServer::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stats;
}

void FoxgloveServer::stop() {
  Impl& s = *impl_;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (s.stopped) return;
    s.stopping = true;
  }
  // Close handshakes first (a client sees a clean close), on the I/O thread; then the loop.
  asio::post(s.server.get_io_service(), [&s] {
    websocketpp::lib::error_code ec;
    s.server.stop_listening(ec);
    for (const auto& [h, client] : s.clients)
      s.server.close(h, websocketpp::close::status::going_away, "server stopping", ec);
  });
  {
    std::unique_lock<std::mutex> lock(s.mutex);
    s.closed.wait_for(lock, std::chrono::seconds(1), [&s] { return s.stats.clients == 0; });
    s.stopped = true;
  }
  s.server.stop();
  if (s.io_thread.joinable()) s.io_thread.join();
}

}  // namespace herding_live
