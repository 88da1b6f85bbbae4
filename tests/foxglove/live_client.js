#!/usr/bin/env node
// A Foxglove client of the official @foxglove/ws-protocol package: connects
// to URL, subscribes to every channel advertised, decodes every message
// (JSON, holding every property its advertised JSON Schema requires, of the
// type it names) and, when the server closes the connection or on SIGTERM,
// writes what it received to OUT (JSON): per topic the messages' log times,
// and for the scene the obstacles of each slot. check_live.js judges it.
// Usage: live_client.js URL OUT
"use strict";
const fs = require("fs");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");

const [url, out] = process.argv.slice(2);
if (!url || !out) {
  console.error("usage: live_client.js URL OUT");
  process.exit(2);
}

/// The first property `value` lacks (or holds with another type) of what `schema` requires, or null.
function nonConforming(schema, value, where) {
  const types = [].concat(schema.type);
  const is = (t) =>
    t === "null" ? value === null : t === "array" ? Array.isArray(value) : t === "integer" ? Number.isInteger(value) :
    t === "object" ? value !== null && typeof value === "object" && !Array.isArray(value) : typeof value === t;
  if (!types.some(is)) return `${where}: ${JSON.stringify(value)} is not ${types}`;
  if (is("object") && schema.required) {
    for (const key of schema.required) {
      if (!(key in value)) return `${where} lacks ${key}`;
      const bad = nonConforming(schema.properties[key], value[key], `${where}.${key}`);
      if (bad) return bad;
    }
  }
  if (Array.isArray(value) && schema.items) {
    for (let i = 0; i < value.length; ++i) {
      const bad = nonConforming(schema.items, value[i], `${where}[${i}]`);
      if (bad) return bad;
    }
  }
  return null;
}

const channels = new Map();  // subscription id -> {topic, schema}
const received = { topics: {}, scene_obstacles: [], undecodable: [], status: [] };
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
client.on("advertise", (advertised) => {
  for (const channel of advertised) {
    const id = client.subscribe(channel.id);
    channels.set(id, { topic: channel.topic, schema: JSON.parse(channel.schema) });
    received.topics[channel.topic] = [];
  }
});
client.on("status", (s) => received.status.push(s.message));
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const channel = channels.get(subscriptionId);
  let message;
  try {
    message = JSON.parse(new TextDecoder().decode(data));
  } catch (e) {
    received.undecodable.push(`${channel.topic}: ${e.message}`);
    return;
  }
  const bad = nonConforming(channel.schema, message, channel.topic);
  if (bad) received.undecodable.push(bad);
  received.topics[channel.topic].push(timestamp.toString());
  if (channel.topic === "/ugv/scene") {
    const obstacles = message.entities.filter((e) => e.id.startsWith("obstacle/"));
    if (obstacles.length > 0) {
      received.scene_obstacles.push({
        time_ns: timestamp.toString(),
        obstacles: obstacles.map((e) => ({ id: Number(e.id.slice(9)), x: e.cylinders[0].pose.position.x,
                                           y: e.cylinders[0].pose.position.y, diameter: e.cylinders[0].size.x })),
      });
    }
  }
});
let written = false;
function finish(why) {
  if (written) return;
  written = true;
  received.ended = why;
  fs.writeFileSync(out, JSON.stringify(received));
  process.exit(0);
}
client.on("close", () => finish("closed by the server"));
client.on("error", (e) => received.status.push(`error: ${e.message}`));
process.on("SIGTERM", () => finish("SIGTERM"));
