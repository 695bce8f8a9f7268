// A Foxglove WebSocket server (protocol "foxglove.websocket.v1"): it advertises channels, each
// with its message encoding and schema, takes clients' subscriptions and sends each
// subscriber the messages published on a channel, stamped with a log time; with the `time`
// capability it also tells clients the data's clock (here: sim time). What the channels carry
// is the caller's business: the server knows topics, schemas and bytes, nothing of herding.
//
// One I/O thread of its own serves every client; publish() may be called from any thread and
// returns at once. A client that reads too slowly loses messages (never the server's memory):
// past max_buffered_bytes queued for it, new messages to it are dropped and counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace herding_live {

struct ChannelSpec {
  std::string topic;            // e.g. "/herding/world_state"
  std::string encoding;         // message encoding: "cdr", "json", ...
  std::string schema_name;      // e.g. "herding_msgs::msg::WorldState", "foxglove.SceneUpdate"
  std::string schema_encoding;  // "omgidl", "ros2msg", "jsonschema", ...
  std::string schema;           // the schema text (text encodings only)
  // A new subscriber first gets the last message published, as a transient-local DDS reader
  // gets a latched topic's (ArenaInfo is published once, before anyone connects).
  bool latched = false;
};

struct FoxgloveServerOptions {
  std::string name = "herding";  // serverInfo's name
  std::string address = "127.0.0.1";
  std::uint16_t port = 0;                                          // 0: any free port (see port())
  std::size_t max_buffered_bytes = std::size_t{16} * 1024 * 1024;  // per client
};

struct ServerStats {
  std::uint64_t messages_sent = 0;
  std::uint64_t messages_dropped = 0;  // to clients past max_buffered_bytes
  std::size_t clients = 0;
};

class FoxgloveServer {
 public:
  using ChannelId = std::uint32_t;

  // Listens on options.address:options.port and starts serving; throws std::runtime_error
  // naming the address when it cannot listen there.
  explicit FoxgloveServer(FoxgloveServerOptions options);
  ~FoxgloveServer();  // stop()s
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  // The port it listens on (the one chosen when options.port was 0).
  std::uint16_t port() const;

  // Adds a channel and advertises it to the clients connected (and to each that connects).
  ChannelId add_channel(const ChannelSpec& channel);
  // Sends `size` bytes to every subscriber of `channel`, stamped `log_time_ns`.
  void publish(ChannelId channel, std::uint64_t log_time_ns, const void* data, std::size_t size);
  // Tells every client the data's clock is at `time_ns` (serverInfo capability "time").
  void broadcast_time(std::uint64_t time_ns);

  // Subscriptions to `channel` over all clients right now.
  std::size_t subscribers(ChannelId channel) const;
  ServerStats stats() const;

  // Closes every connection and the listening socket, joins the I/O thread. Idempotent.
  void stop();

  struct Impl;  // websocketpp's server and the clients' state (foxglove_server.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace herding_live
