// The server against websocketpp's own client, as a Foxglove client speaks to it.
#include "herding_live/foxglove_server.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include "herding_testing/poll_until.hpp"

namespace herding_live {
namespace {

using json = nlohmann::json;
using Client = websocketpp::client<websocketpp::config::asio_client>;

// One connection, everything it received kept; waits are on its condition variable.
class TestClient {
 public:
  explicit TestClient(std::uint16_t port, bool speak_protocol = true) {
    client_.clear_access_channels(websocketpp::log::alevel::all);
    client_.clear_error_channels(websocketpp::log::elevel::all);
    client_.init_asio();
    client_.set_open_handler([this](websocketpp::connection_hdl h) {
      note([&] {
        open_ = true;
        hdl_ = h;
      });
    });
    client_.set_fail_handler(
        [this](websocketpp::connection_hdl) { note([&] { failed_ = true; }); });
    client_.set_close_handler(
        [this](websocketpp::connection_hdl) { note([&] { closed_ = true; }); });
    client_.set_message_handler([this](websocketpp::connection_hdl, Client::message_ptr m) {
      note([&] {
        if (m->get_opcode() == websocketpp::frame::opcode::text) {
          texts_.push_back(json::parse(m->get_payload()));
        } else {
          binaries_.push_back(m->get_payload());
        }
      });
    });
    websocketpp::lib::error_code ec;
    auto con = client_.get_connection("ws://127.0.0.1:" + std::to_string(port), ec);
    if (speak_protocol) con->add_subprotocol("foxglove.websocket.v1");
    client_.connect(con);
    thread_ = std::thread([this] { client_.run(); });
  }
  ~TestClient() {
    client_.stop();
    thread_.join();
  }

  bool wait(const std::function<bool()>& done, double timeout_s = 10) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), done);
  }
  // The first text message with this op (waits for it).
  json op(const std::string& name) {
    json found;
    wait([&] {
      for (const json& t : texts_)
        if (t.value("op", "") == name) return found = t, true;
      return false;
    });
    return found;
  }
  // How many text messages with this op came, the last in *last (under wait()'s lock).
  std::size_t ops(const std::string& name, json* last) const {
    std::size_t n = 0;
    for (const json& t : texts_)
      if (t.value("op", "") == name) ++n, *last = t;
    return n;
  }
  void send(const json& message) {
    client_.send(hdl_, message.dump(), websocketpp::frame::opcode::text);
  }
  std::vector<std::string> binaries() {
    std::lock_guard<std::mutex> lock(mutex_);
    return binaries_;
  }
  std::size_t binary_count() const { return binaries_.size(); }  // under wait()'s lock
  bool open_ = false, failed_ = false, closed_ = false;

 private:
  void note(const std::function<void()>& change) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      change();
    }
    changed_.notify_all();
  }
  Client client_;
  std::thread thread_;
  websocketpp::connection_hdl hdl_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<json> texts_;
  std::vector<std::string> binaries_;
};

std::uint64_t le(const std::string& s, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t(std::uint8_t(s[at + i])) << (8 * i);
  return v;
}

ChannelSpec spec(const std::string& topic, bool latched = false) {
  return {topic, "cdr", "pkg::msg::T", "omgidl", "module pkg { struct T { long x; }; };", latched};
}

// Tests that a client is told the server's name and time capability, then every channel with
// its encoding and schema, and one added later as it is added.
TEST(FoxgloveServer, AnnouncesItselfAndItsChannels) {
  FoxgloveServer server({});
  const auto a = server.add_channel(spec("/a"));
  TestClient client(server.port());
  const json info = client.op("serverInfo");
  EXPECT_EQ(info["name"], "herding");
  EXPECT_EQ(info["capabilities"], json::array({"time"}));
  const json advert = client.op("advertise");
  ASSERT_EQ(advert["channels"].size(), 1u) << advert;
  EXPECT_EQ(advert["channels"][0]["id"], a);
  EXPECT_EQ(advert["channels"][0]["topic"], "/a");
  EXPECT_EQ(advert["channels"][0]["encoding"], "cdr");
  EXPECT_EQ(advert["channels"][0]["schemaEncoding"], "omgidl");
  EXPECT_EQ(advert["channels"][0]["schemaName"], "pkg::msg::T");
  const auto b = server.add_channel(spec("/b"));
  json later;
  ASSERT_TRUE(client.wait([&] { return client.ops("advertise", &later) == 2; }));
  EXPECT_EQ(later["channels"][0]["id"], b);
  EXPECT_EQ(later["channels"][0]["topic"], "/b");
}

// Tests that a subscriber gets each message as opcode 1, its subscription id, the log time and
// the bytes; that after unsubscribing it gets none; and that time messages are opcode 2.
TEST(FoxgloveServer, SendsSubscribedMessagesWithTheirLogTime) {
  FoxgloveServer server({});
  const auto ch = server.add_channel(spec("/a"));
  TestClient client(server.port());
  client.op("advertise");
  client.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", ch}}}}});
  ASSERT_TRUE(herding_testing::poll_until([&] { return server.subscribers(ch) == 1; }, 10));
  const std::string payload("\x00\x01\x00\x00\x2a\x00\x00\x00", 8);
  server.publish(ch, 1'680'000'000ULL, payload.data(), payload.size());
  server.broadcast_time(1'700'000'000ULL);
  ASSERT_TRUE(client.wait([&] { return client.binary_count() >= 2; }));
  const auto got = client.binaries();
  ASSERT_EQ(got[0].size(), 1 + 4 + 8 + payload.size());
  EXPECT_EQ(got[0][0], 0x01);
  EXPECT_EQ(le(got[0], 1, 4), 7u);
  EXPECT_EQ(le(got[0], 5, 8), 1'680'000'000ULL);
  EXPECT_EQ(got[0].substr(13), payload);
  ASSERT_EQ(got[1].size(), 9u);
  EXPECT_EQ(got[1][0], 0x02);
  EXPECT_EQ(le(got[1], 1, 8), 1'700'000'000ULL);
  client.send({{"op", "unsubscribe"}, {"subscriptionIds", {7}}});
  ASSERT_TRUE(herding_testing::poll_until([&] { return server.subscribers(ch) == 0; }, 10));
  server.publish(ch, 2, payload.data(), payload.size());
  server.broadcast_time(3);  // sent after the message would have been: the order is kept
  ASSERT_TRUE(client.wait([&] { return client.binary_count() >= 3; }));
  EXPECT_EQ(client.binaries()[2][0], 0x02);
}

// Tests that a latched channel's last message reaches a client that subscribes after it was
// published, and that a bad subscription gets an error status.
TEST(FoxgloveServer, LatchedChannelReplaysItsLastMessage) {
  FoxgloveServer server({});
  const auto ch = server.add_channel(spec("/arena", true));
  server.publish(ch, 5, "old", 3);
  server.publish(ch, 6, "new", 3);
  TestClient client(server.port());
  client.op("advertise");
  client.send(
      {{"op", "subscribe"},
       {"subscriptions", {{{"id", 1}, {"channelId", ch}}, {{"id", 2}, {"channelId", 99}}}}});
  ASSERT_TRUE(client.wait([&] { return client.binary_count() >= 1; }));
  EXPECT_EQ(client.binaries()[0].substr(13), "new");
  EXPECT_EQ(le(client.binaries()[0], 5, 8), 6u);
  EXPECT_EQ(client.op("status")["level"], 2);
}

// Tests that a client not asking for foxglove.websocket.v1 is refused, and that a taken port
// is an error naming the address.
TEST(FoxgloveServer, RefusesOtherProtocolsAndTakenPorts) {
  FoxgloveServer server({});
  TestClient client(server.port(), false);
  EXPECT_TRUE(client.wait([&] { return client.failed_ || client.closed_; }));
  EXPECT_FALSE(client.open_);
  FoxgloveServerOptions same;
  same.port = server.port();
  try {
    FoxgloveServer second(same);
    FAIL() << "two servers on port " << same.port;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(same.port)),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace herding_live
