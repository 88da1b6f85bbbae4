#!/usr/bin/env node
// Bad clients against a Foxglove server (ugv_monitor --foxglove), with the
// official @foxglove/ws-protocol client and raw `ws` sockets:
//  - a socket without the subprotocol foxglove.websocket.v1 (refused);
//  - garbage: random binary frames, text that is not JSON, JSON that is
//    not an object, ops that are not strings, an oversized message (the
//    server closes that connection);
//  - unknown ops (fly, advertise, getParameters, callService);
//  - subscriptions to unknown channels (0, 999, -1, "x") and bad unsubscribes;
//  - a thousand subscribe / unsubscribe pairs, as fast as they can be sent;
//  - ten well-behaved clients at once, each subscribed to every channel;
//  - a client that subscribes to everything and then stops reading its socket.
// Once the ten and the slow client are subscribed and the thousand pairs
// sent it creates OUT.ready. It runs until SIGTERM or until every
// connection is closed, then writes to
// OUT (JSON) the status errors the bad clients got and the messages each of
// the ten received, per channel, with its port. hostile_test.sh judges it with the monitor's own counts.
// Usage: hostile_clients.js URL OUT
"use strict";
const fs = require("fs");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");

const [url, out] = process.argv.slice(2);
if (!url || !out) {
  console.error("usage: hostile_clients.js URL OUT");
  process.exit(2);
}
const SUB = FoxgloveClient.SUPPORTED_SUBPROTOCOL;
const result = { refused: false, garbage_errors: 0, oversized_closed: false, unknown_op_errors: 0,
                 unknown_channel_errors: 0, churn_pairs: 0, churn_errors: 0, ten: [], slow_subscribed: 0 };
const sockets = [];
let subscribed = 0;  // of the ten, the slow client and the churn
function ready() {
  if (++subscribed === 12) fs.writeFileSync(`${out}.ready`, "");
}

function raw(protocols) {
  const ws = new WebSocket(url, protocols);
  sockets.push(ws);
  return ws;
}
/// Counts the error statuses a raw socket gets into result[key].
function countErrors(ws, key) {
  ws.on("message", (data, binary) => {
    if (binary) return;
    const m = JSON.parse(data.toString());
    if (m.op === "status" && m.level === 2) result[key] += 1;
  });
}

// No subprotocol: the handshake fails.
const plain = raw([]);
plain.on("error", () => { result.refused = true; });
plain.on("unexpected-response", () => { result.refused = true; });

// Garbage.
const garbage = raw([SUB]);
countErrors(garbage, "garbage_errors");
garbage.on("open", () => {
  for (let i = 0; i < 20; ++i) garbage.send(Buffer.from(Array.from({ length: 64 }, () => Math.floor(Math.random() * 256))));
  for (const text of ["{not json", "[1, 2, 3]", "42", "\"op\"", "{\"op\": 7}", "{}", "\u0000\u0001", "{\"op\": null}"]) garbage.send(text);
});
const oversized = raw([SUB]);
oversized.on("open", () => oversized.send("x".repeat(1 << 20)));
oversized.on("close", () => { result.oversized_closed = true; });
oversized.on("error", () => {});

// Unknown ops and channels.
const strange = raw([SUB]);
countErrors(strange, "unknown_op_errors");
strange.on("open", () => {
  for (const op of ["fly", "advertise", "getParameters", "callService"]) strange.send(JSON.stringify({ op, id: 1 }));
});
const lost = raw([SUB]);
countErrors(lost, "unknown_channel_errors");
lost.on("open", () => {
  lost.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 0 }, { id: 2, channelId: 999 },
                                                               { id: 3, channelId: -1 }, { id: 4, channelId: "x" }] }));
  lost.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [77, "y"] }));
  lost.send(JSON.stringify({ op: "subscribe", subscriptions: "all" }));
});

// A thousand subscribe / unsubscribe pairs.
const churn = new FoxgloveClient({ ws: raw([SUB]) });
churn.on("status", (s) => { if (s.level === 2) result.churn_errors += 1; });
churn.on("advertise", (channels) => {
  for (let i = 0; i < 1000; ++i) {
    const id = churn.subscribe(channels[i % channels.length].id);
    churn.unsubscribe(id);
    result.churn_pairs += 1;
  }
  ready();
});

// Ten clients at once.
for (let i = 0; i < 10; ++i) {
  // channels: per channel id, how many messages at each log time (ns)
  // port: the client's own, by which the monitor's log names it
  const counts = { messages: 0, bytes: 0, channels: {}, port: 0 };
  result.ten.push(counts);
  const channelOf = new Map();  // subscription id -> channel id
  const ws = raw([SUB]);
  ws.on("open", () => { counts.port = ws._socket.localPort; });
  const client = new FoxgloveClient({ ws });
  client.on("advertise", (channels) => {
    channels.forEach((c) => channelOf.set(client.subscribe(c.id), c.id));
    ready();
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    counts.messages += 1;
    counts.bytes += data.byteLength;
    const perSlot = (counts.channels[channelOf.get(subscriptionId)] ??= {});
    const t = timestamp.toString();
    perSlot[t] = (perSlot[t] ?? 0) + 1;
  });
}

// A client that stops reading once subscribed.
const slow = raw([SUB]);
slow.on("message", (data, binary) => {
  if (binary) return;
  const m = JSON.parse(data.toString());
  if (m.op !== "advertise") return;
  slow.send(JSON.stringify({ op: "subscribe", subscriptions: m.channels.map((c, i) => ({ id: i, channelId: c.id })) }));
  result.slow_subscribed = m.channels.length;
  setTimeout(() => slow._socket.pause(), 50);  // nothing more is read from the socket
  ready();
});
slow.on("error", () => {});

let written = false;
function finish() {
  if (written) return;
  written = true;
  fs.writeFileSync(out, JSON.stringify(result));
  process.exit(0);
}
process.on("SIGTERM", finish);
const poll = setInterval(() => {
  if (sockets.every((ws) => ws.readyState === WebSocket.CLOSED)) {
    clearInterval(poll);
    finish();
  }
}, 200);
