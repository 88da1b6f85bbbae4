// FoxgloveServer against a real WebSocket client (websocketpp's) on
// 127.0.0.1: a client that reads gets a burst many times the send buffer
// limit whole and in order, and a server destroyed right after publishing
// still delivers every message before its close frame.
#include "monitor/foxglove_server.hpp"

#define ASIO_STANDALONE
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace ugv {
namespace {

using WsClient = websocketpp::client<websocketpp::config::asio_client>;
constexpr std::uint32_t kPlantChannelId = static_cast<std::uint32_t>(FoxgloveChannel::kPlant) + 1;

/// A client in a thread of its own, subscribed to the plant channel once it
/// is advertised; records the log times of the messages it gets.
class ReadingClient {
 public:
  explicit ReadingClient(std::uint16_t port) {
    client_.clear_access_channels(websocketpp::log::alevel::all);
    client_.clear_error_channels(websocketpp::log::elevel::all);
    client_.init_asio();
    client_.set_message_handler([this](websocketpp::connection_hdl hdl, WsClient::message_ptr m) {
      if (m->get_opcode() == websocketpp::frame::opcode::text) {
        const auto request = nlohmann::json::parse(m->get_payload());
        if (request["op"] == "advertise") {
          nlohmann::json subscribe = {{"op", "subscribe"},
                                      {"subscriptions", {{{"id", 7}, {"channelId", kPlantChannelId}}}}};
          client_.send(hdl, subscribe.dump(), websocketpp::frame::opcode::text);
          subscribed_ = true;
        }
        return;
      }
      const std::string& frame = m->get_payload();
      std::uint64_t time = 0;
      for (int i = 0; i < 8; ++i) time |= static_cast<std::uint64_t>(static_cast<unsigned char>(frame[5 + i])) << (8 * i);
      std::lock_guard<std::mutex> lock(mutex_);
      times_.push_back(static_cast<std::int64_t>(time));
    });
    client_.set_close_handler([this](websocketpp::connection_hdl) { closed_ = true; });
    websocketpp::lib::error_code ec;
    WsClient::connection_ptr con = client_.get_connection("ws://127.0.0.1:" + std::to_string(port), ec);
    con->add_subprotocol("foxglove.websocket.v1");
    client_.connect(con);
    thread_ = std::thread([this] { client_.run(); });
  }
  ~ReadingClient() {
    client_.stop();
    thread_.join();
  }
  /// Waits up to 5 s for `done`.
  template <typename Done>
  bool waitFor(Done done) const {
    for (int i = 0; i < 500 && !done(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return done();
  }
  bool subscribed() const { return subscribed_; }
  bool closed() const { return closed_; }
  std::vector<std::int64_t> times() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return times_;
  }

 private:
  WsClient client_;
  std::thread thread_;
  std::atomic<bool> subscribed_{false}, closed_{false};
  mutable std::mutex mutex_;
  std::vector<std::int64_t> times_;
};

/// `count` plant messages of `bytes` each, log times first, first + 1, ...
std::vector<FoxgloveMessage> burst(int count, std::size_t bytes, std::int64_t first) {
  std::vector<FoxgloveMessage> batch;
  for (int i = 0; i < count; ++i) batch.push_back({FoxgloveChannel::kPlant, first + i, std::string(bytes, 'x')});
  return batch;
}

/// Publishes one small message (log time -1) every 10 ms until the client
/// gets one: the subscription is taken on the server's thread.
bool probeUntilServed(FoxgloveServer& server, const ReadingClient& client) {
  return client.waitFor([&] {
    server.publish(burst(1, 10, -1));
    return !client.times().empty();
  });
}

/// The log times the client got from the burst (those from `first` on).
std::vector<std::int64_t> fromBurst(const ReadingClient& client, std::int64_t first) {
  std::vector<std::int64_t> out;
  for (std::int64_t t : client.times()) {
    if (t >= first) out.push_back(t);
  }
  return out;
}

/// first, first + 1, ..., first + count - 1
std::vector<std::int64_t> inOrder(int count, std::int64_t first) {
  std::vector<std::int64_t> out;
  for (int i = 0; i < count; ++i) out.push_back(first + i);
  return out;
}

FoxgloveServer::Options smallBuffer() {
  FoxgloveServer::Options options;
  options.address.port = 0;
  options.send_buffer_limit = 16u << 10;
  return options;
}

TEST(FoxgloveServer, ABurstBeyondTheSendBufferLimitGoesWholeToAClientThatReads) {
  FoxgloveServer server(smallBuffer());
  ReadingClient client(server.port());
  ASSERT_TRUE(client.waitFor([&] { return client.subscribed(); }));
  ASSERT_TRUE(probeUntilServed(server, client));
  server.publish(burst(400, 1000, 0));  // 400 kB at once, 25 times the limit
  ASSERT_TRUE(client.waitFor([&] { return fromBurst(client, 0).size() >= 400; }));
  EXPECT_EQ(fromBurst(client, 0), inOrder(400, 0));
  EXPECT_EQ(server.stats().messages_dropped, 0);
}

TEST(FoxgloveServer, StoppingDeliversWhatWasPublishedBeforeTheClose) {
  auto server = std::make_unique<FoxgloveServer>(smallBuffer());
  ReadingClient client(server->port());
  ASSERT_TRUE(client.waitFor([&] { return client.subscribed(); }));
  ASSERT_TRUE(probeUntilServed(*server, client));
  server->publish(burst(2000, 1000, 0));  // 2 MB, then stop at once
  server.reset();
  ASSERT_TRUE(client.waitFor([&] { return client.closed(); }));
  EXPECT_EQ(fromBurst(client, 0), inOrder(2000, 0));
}

}  // namespace
}  // namespace ugv
