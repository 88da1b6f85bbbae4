#include "monitor/foxglove_server.hpp"

#define ASIO_STANDALONE
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <map>
#include <thread>

namespace ugv {

std::optional<HostPort> parseHostPort(const std::string& text) {
  HostPort out;
  const std::size_t colon = text.rfind(':');
  const std::string port = colon == std::string::npos ? text : text.substr(colon + 1);
  if (colon != std::string::npos) out.host = text.substr(0, colon);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  const long value = std::stol(port);
  if (value > 65535) return std::nullopt;
  out.port = static_cast<std::uint16_t>(value);
  asio::error_code ec;
  asio::ip::make_address_v4(out.host, ec);
  if (ec) return std::nullopt;
  return out;
}

namespace {

using nlohmann::json;
using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
/// How long a stopping server waits for its clients to read what is queued.
constexpr std::chrono::milliseconds kCloseGrace{1000};
constexpr std::uint8_t kMessageDataOpcode = 0x01;
enum StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

/// Channel ids as advertised: FoxgloveChannel + 1.
std::uint32_t channelId(FoxgloveChannel channel) { return static_cast<std::uint32_t>(channel) + 1; }

std::string messageData(std::uint32_t subscription, std::int64_t log_time_ns, const std::string& payload) {
  std::string frame;
  frame.reserve(13 + payload.size());
  frame.push_back(static_cast<char>(kMessageDataOpcode));
  for (int i = 0; i < 4; ++i) frame.push_back(static_cast<char>((subscription >> (8 * i)) & 0xff));
  const auto time = static_cast<std::uint64_t>(log_time_ns);
  for (int i = 0; i < 8; ++i) frame.push_back(static_cast<char>((time >> (8 * i)) & 0xff));
  return frame + payload;
}

}  // namespace

class FoxgloveServer::Impl {
 public:
  explicit Impl(Options options) : options_(std::move(options)) {
    server_.clear_access_channels(websocketpp::log::alevel::all);
    server_.clear_error_channels(websocketpp::log::elevel::all);
    server_.init_asio();
    server_.set_reuse_addr(true);
    server_.set_max_message_size(options_.max_request_bytes);
    server_.set_validate_handler([this](Hdl hdl) { return validate(hdl); });
    server_.set_open_handler([this](Hdl hdl) { open(hdl); });
    server_.set_close_handler([this](Hdl hdl) { close(hdl); });
    server_.set_fail_handler([this](Hdl hdl) { close(hdl); });
    server_.set_message_handler([this](Hdl hdl, WsServer::message_ptr message) { receive(hdl, message); });
    asio::error_code ec;
    const asio::ip::tcp::endpoint endpoint(asio::ip::make_address_v4(options_.address.host, ec), options_.address.port);
    if (!ec) server_.listen(endpoint, ec);
    if (!ec) server_.start_accept(ec);
    const std::string where = options_.address.host + ":" + std::to_string(options_.address.port);
    if (ec) throw std::runtime_error("cannot serve Foxglove on " + where + ": " + ec.message());
    port_ = server_.get_local_endpoint(ec).port();
    thread_ = std::thread([this] { run(); });
  }

  ~Impl() {
    asio::post(server_.get_io_service(), [this] {
      asio::error_code ec;
      server_.stop_listening(ec);
      for (auto& [hdl, client] : clients_) server_.close(hdl, websocketpp::close::status::going_away, "server stopping", ec);
    });
    // A close frame goes out behind everything already queued to its
    // client, so a client that reads gets every message published before the
    // server stopped; one that does not read is cut off after kCloseGrace.
    const auto deadline = std::chrono::steady_clock::now() + kCloseGrace;
    while (clients_now_.load() > 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    server_.stop();
    thread_.join();
  }

  std::uint16_t port() const { return port_; }

  void publish(std::vector<FoxgloveMessage> messages) {
    published_ += static_cast<long>(messages.size());
    if (pending_.load() >= static_cast<long>(options_.max_pending_batches)) {
      dropped_ += static_cast<long>(messages.size());
      return;
    }
    ++pending_;
    asio::post(server_.get_io_service(), [this, batch = std::move(messages)] {
      --pending_;
      deliver(batch);
    });
  }

  Stats stats() const {
    Stats s;
    s.clients = clients_now_.load();
    s.connections = connections_.load();
    s.refused = refused_.load();
    s.messages_published = published_.load();
    s.messages_sent = sent_.load();
    s.messages_dropped = dropped_.load();
    s.bad_requests = bad_.load();
    return s;
  }

 private:
  struct Client {
    std::string peer;
    std::map<std::uint32_t, std::uint32_t> subscriptions;  ///< subscription id -> channel id
    long dropped = 0;
  };

  void run() {
    // A handler's exception must not end the server: log it and go on.
    for (;;) {
      try {
        server_.run();
        return;
      } catch (const std::exception& e) {
        spdlog::error("foxglove server: {}", e.what());
      }
    }
  }

  bool validate(Hdl hdl) {
    WsServer::connection_ptr con = server_.get_con_from_hdl(hdl);
    if (clients_now_.load() >= options_.max_clients) {
      ++refused_;
      spdlog::warn("foxglove: refused {}: already {} clients", con->get_remote_endpoint(), options_.max_clients);
      return false;
    }
    for (const std::string& protocol : con->get_requested_subprotocols()) {
      if (protocol == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    }
    ++refused_;
    spdlog::warn("foxglove: refused {}: it did not ask for the subprotocol {}", con->get_remote_endpoint(), kSubprotocol);
    return false;
  }

  void open(Hdl hdl) {
    Client& client = clients_[hdl];
    client.peer = server_.get_con_from_hdl(hdl)->get_remote_endpoint();
    ++connections_;
    clients_now_ = static_cast<long>(clients_.size());
    spdlog::info("foxglove: client {} connected ({} now)", client.peer, clients_.size());
    sendText(hdl, json{{"op", "serverInfo"},
                       {"name", options_.name},
                       {"capabilities", json::array()},
                       {"supportedEncodings", json::array()},
                       {"metadata", json::object()},
                       {"sessionId", std::to_string(std::chrono::system_clock::now().time_since_epoch().count())}});
    json channels = json::array();
    for (const ChannelSpec& spec : foxgloveChannels()) {
      channels.push_back({{"id", channelId(spec.id)},
                          {"topic", spec.topic},
                          {"encoding", kMessageEncoding},
                          {"schemaName", spec.schema_name},
                          {"schema", spec.schema},
                          {"schemaEncoding", kSchemaEncoding}});
    }
    sendText(hdl, json{{"op", "advertise"}, {"channels", std::move(channels)}});
  }

  void close(Hdl hdl) {
    const auto it = clients_.find(hdl);
    if (it == clients_.end()) return;
    spdlog::info("foxglove: client {} left ({} of its messages dropped)", it->second.peer, it->second.dropped);
    clients_.erase(it);
    clients_now_ = static_cast<long>(clients_.size());
  }

  void sendText(Hdl hdl, const json& message) {
    asio::error_code ec;
    server_.send(hdl, message.dump(), websocketpp::frame::opcode::text, ec);
  }

  /// Counts a bad request and tells the client why.
  void refuse(Hdl hdl, const std::string& why) {
    ++bad_;
    spdlog::debug("foxglove: {}", why);
    sendText(hdl, json{{"op", "status"}, {"level", kError}, {"message", why}});
  }

  void receive(Hdl hdl, const WsServer::message_ptr& message) {
    const auto it = clients_.find(hdl);
    if (it == clients_.end()) return;
    if (message->get_opcode() != websocketpp::frame::opcode::text) {
      return refuse(hdl, "binary messages are not accepted: this server has no clientPublish capability");
    }
    const json request = json::parse(message->get_payload(), nullptr, false);
    if (request.is_discarded() || !request.is_object() || !request.contains("op") || !request["op"].is_string()) {
      return refuse(hdl, "not a JSON object with an op");
    }
    const std::string op = request["op"];
    if (op == "subscribe") return subscribe(hdl, it->second, request);
    if (op == "unsubscribe") return unsubscribe(hdl, it->second, request);
    refuse(hdl, "unsupported op " + op);
  }

  void subscribe(Hdl hdl, Client& client, const json& request) {
    if (!request.contains("subscriptions") || !request["subscriptions"].is_array()) {
      return refuse(hdl, "subscribe: no subscriptions array");
    }
    for (const json& s : request["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s["id"].is_number_unsigned() || !s.contains("channelId") ||
          !s["channelId"].is_number_unsigned()) {
        refuse(hdl, "subscribe: a subscription without an unsigned id and channelId");
        continue;
      }
      const auto id = s["id"].get<std::uint64_t>();
      const auto channel = s["channelId"].get<std::uint64_t>();
      if (channel < 1 || channel > foxgloveChannels().size()) {
        refuse(hdl, "subscribe: unknown channel " + std::to_string(channel));
      } else if (id > 0xffffffffu || client.subscriptions.count(static_cast<std::uint32_t>(id)) != 0) {
        refuse(hdl, "subscribe: subscription id " + std::to_string(id) + " is in use or out of range");
      } else if (client.subscriptions.size() >= static_cast<std::size_t>(options_.max_subscriptions)) {
        refuse(hdl, "subscribe: at most " + std::to_string(options_.max_subscriptions) + " subscriptions per client");
      } else {
        client.subscriptions[static_cast<std::uint32_t>(id)] = static_cast<std::uint32_t>(channel);
      }
    }
  }

  void unsubscribe(Hdl hdl, Client& client, const json& request) {
    if (!request.contains("subscriptionIds") || !request["subscriptionIds"].is_array()) {
      return refuse(hdl, "unsubscribe: no subscriptionIds array");
    }
    for (const json& id : request["subscriptionIds"]) {
      if (!id.is_number_unsigned() || client.subscriptions.erase(id.get<std::uint32_t>()) == 0) {
        refuse(hdl, "unsubscribe: unknown subscription " + id.dump());
      }
    }
  }

  /// Judged once per batch, on what the client has not yet read of the
  /// batches before: a batch larger than the limit (the publisher caught up
  /// after a stall) goes whole to a client that keeps up, and a client's
  /// queue never holds more than the limit plus one batch.
  void deliver(const std::vector<FoxgloveMessage>& batch) {
    for (auto& [hdl, client] : clients_) {
      asio::error_code ec;
      WsServer::connection_ptr con = server_.get_con_from_hdl(hdl, ec);
      if (ec || !con) continue;
      const bool keeps_up = con->get_buffered_amount() <= options_.send_buffer_limit;
      if (!keeps_up && client.dropped == 0) {
        spdlog::warn("foxglove: client {} does not keep up: dropping its messages while more than {} bytes are queued",
                     client.peer, options_.send_buffer_limit);
      }
      for (const FoxgloveMessage& m : batch) {
        for (const auto& [subscription, channel] : client.subscriptions) {
          if (channel != channelId(m.channel)) continue;
          if (!keeps_up) {
            ++client.dropped;
            ++dropped_;
            continue;
          }
          con->send(messageData(subscription, m.log_time_ns, m.data), websocketpp::frame::opcode::binary);
          ++sent_;
        }
      }
    }
  }

  Options options_;
  WsServer server_;
  std::uint16_t port_ = 0;
  std::thread thread_;
  std::map<Hdl, Client, std::owner_less<Hdl>> clients_;  ///< the server thread's alone
  std::atomic<long> pending_{0}, clients_now_{0}, connections_{0}, refused_{0}, published_{0}, sent_{0}, dropped_{0}, bad_{0};
};

FoxgloveServer::FoxgloveServer(Options options) : impl_(std::make_unique<Impl>(std::move(options))) {}
FoxgloveServer::~FoxgloveServer() = default;
std::uint16_t FoxgloveServer::port() const { return impl_->port(); }
void FoxgloveServer::publish(std::vector<FoxgloveMessage> messages) { impl_->publish(std::move(messages)); }
FoxgloveServer::Stats FoxgloveServer::stats() const { return impl_->stats(); }

}  // namespace ugv
