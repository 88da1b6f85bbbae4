// A live server of the Foxglove WebSocket protocol (subprotocol
// foxglove.websocket.v1, github.com/foxglove/ws-protocol docs/spec.md) over
// websocketpp: it advertises the channels of foxglove/channels.hpp with
// their JSON Schemas, and sends each message published to the clients
// subscribed to its channel (binary opcode 0x01: subscription id, log time
// in ns, the JSON text).
//
// Bad clients never hurt the caller: publish() only hands a batch to the
// server's own thread and returns; a client that does not read loses the
// batches that come while more than Options::send_buffer_limit is queued to
// it (counted per client and in Stats::messages_dropped, warned about once
// per client), as foxglove_bridge does, while a client that reads gets
// every message, however large a batch; malformed or unknown requests get a
// status message and are counted; incoming messages, subscriptions per
// client and clients are capped, so no client can grow the server's memory
// without bound. Not copyable; the destructor closes every connection
// behind what is queued to it, and waits up to a second for the clients to
// read it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "foxglove/encode.hpp"

namespace ugv {

/// "[HOST:]PORT" (host an IPv4 address, default 127.0.0.1; port 0..65535,
/// 0 = any free port); nullopt if malformed.
struct HostPort {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8765;
};
std::optional<HostPort> parseHostPort(const std::string& text);

class FoxgloveServer {
 public:
  static constexpr std::size_t kDefaultSendBufferLimit = 2u << 20;
  struct Options {
    HostPort address;
    std::string name = "ugv_monitor";  ///< serverInfo's name
    /// Bytes queued to one client beyond which the batches that come are
    /// dropped for it; its queue stays under this plus one batch.
    std::size_t send_buffer_limit = kDefaultSendBufferLimit;
    int max_clients = 32;            ///< further connections are refused
    int max_subscriptions = 256;     ///< per client; further subscribes get an error
    std::size_t max_request_bytes = 64u << 10;  ///< a longer client message closes its connection
    /// Batches handed over but not yet sent; beyond it publish() drops (and counts) the batch.
    std::size_t max_pending_batches = 4096;
  };

  struct Stats {
    long clients = 0;              ///< connected now
    long connections = 0;          ///< accepted so far
    long refused = 0;              ///< connections refused (no foxglove.websocket.v1, too many clients)
    long messages_published = 0;   ///< handed to publish()
    long messages_sent = 0;
    long messages_dropped = 0;     ///< for clients over their send buffer limit, or batches beyond max_pending_batches
    long bad_requests = 0;         ///< malformed JSON, unknown ops, unknown channels or subscriptions, binary frames
  };

  /// Listens on options.address and serves from a thread of its own;
  /// throws std::runtime_error naming the address if it cannot listen.
  explicit FoxgloveServer(Options options);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// The port listened on (the one chosen when options.address.port is 0).
  std::uint16_t port() const;
  /// Sends `messages` to their subscribers; thread-safe, never blocks on a client.
  void publish(std::vector<FoxgloveMessage> messages);
  Stats stats() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ugv
