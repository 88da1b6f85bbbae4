#!/usr/bin/env node
// Judges what live_client.js received during a run against the run folder:
// every channel decoded (no message failed its schema) at its expected rate
// (messages per slot over the slots the client saw: one per slot, /tf and
// /ugv/scene two, the plant's and the controller's; at least MIN_FRACTION of
// them, since best effort may lose a few, and never more), and the scene's
// obstacles at each slot equal obstacles.csv's moved to that slot.
// Usage: check_live.js RECEIVED.json RUN_DIR [MIN_FRACTION]
"use strict";
const fs = require("fs");
const path = require("path");
const { readCsv, obstaclesAt, check, fail } = require("./run_files.js");

const PER_SLOT = {
  "/ugv/true_pose": 1, "/ugv/estimated_pose": 1, "/tf": 2, "/ugv/scene": 2, "/ugv/plant": 1,
  "/ugv/controller": 1, "/ugv/link/s2c": 1, "/ugv/link/c2a": 1, "/ugv/actuator": 1,
};

const [file, dir, fraction = "0.95"] = process.argv.slice(2);
if (!file || !dir) fail("usage: check_live.js RECEIVED.json RUN_DIR [MIN_FRACTION]");
const got = JSON.parse(fs.readFileSync(file, "utf8"));
const rows = readCsv(path.join(dir, "trajectory.csv"));
const obstacles = readCsv(path.join(dir, "obstacles.csv"));
const tsS = Number(rows[1].t_s);
const tsNs = BigInt(Math.round(tsS * 1e9));
check(got.undecodable.length === 0, `undecodable messages: ${got.undecodable.slice(0, 3)}`);
check(JSON.stringify(Object.keys(got.topics).sort()) === JSON.stringify(Object.keys(PER_SLOT).sort()),
      `channels advertised: ${Object.keys(got.topics)}`);
const plantSlots = got.topics["/ugv/plant"].map((t) => BigInt(t) / tsNs);
check(plantSlots.length > 100, `only ${plantSlots.length} plant messages`);
const first = plantSlots.reduce((a, b) => (a < b ? a : b));
const last = plantSlots.reduce((a, b) => (a > b ? a : b));
const slots = Number(last - first) + 1;
for (const [topic, perSlot] of Object.entries(PER_SLOT)) {
  const n = got.topics[topic].filter((t) => BigInt(t) >= first * tsNs && BigInt(t) <= last * tsNs).length;
  const rate = n / (slots * perSlot);
  console.log(`${topic}: ${n} messages over slots ${first}..${last}: ${(rate * 100).toFixed(2)} % of ${perSlot} per slot`);
  check(rate >= Number(fraction) && rate <= 1, `${topic}: ${n} messages, expected ${perSlot} per slot of ${slots}`);
}
let compared = 0;
for (const scene of got.scene_obstacles) {
  const k = Number(BigInt(scene.time_ns) / tsNs);
  check(BigInt(scene.time_ns) % tsNs === 0n, "scenes are stamped with slot times");
  const expected = obstaclesAt(obstacles, k, tsS);
  check(scene.obstacles.length === expected.length, `slot ${k}: ${scene.obstacles.length} obstacles in the scene`);
  for (const o of expected) {
    const s = scene.obstacles.find((x) => x.id === o.id);
    check(s && Math.abs(s.x - o.x) < 1e-9 && Math.abs(s.y - o.y) < 1e-9 && s.diameter === 2 * o.radius,
          `slot ${k}: obstacle ${o.id} at ${s && [s.x, s.y]}, obstacles.csv at that slot (${o.x}, ${o.y})`);
  }
  ++compared;
}
console.log(`scene: obstacles of ${compared} slots equal to obstacles.csv; client ended: ${got.ended}`);
