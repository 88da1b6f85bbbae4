#!/usr/bin/env node
// Reads a run folder's run.mcap with the official @mcap/core readers and
// checks it against the folder's trajectory.csv and obstacles.csv:
//  - the indexed reader accepts the summary (its CRC included) and finds
//    every channel of the live server, each with its schema;
//  - the data section's CRC (DataEnd) equals the CRC-32 of the bytes before
//    it, and the streaming reader, validating every chunk's CRC, reads as
//    many messages per channel as the summary's statistics count;
//  - /ugv/true_pose and /ugv/plant have one message per trajectory.csv row,
//    logged at the row's slot time, equal to its values bit for bit;
//  - the scene's obstacle/<id> entities are obstacles.csv's obstacles moved
//    to each slot at constant velocity.
// Usage: check_mcap.js RUN_DIR [EXPECTED_TOPICS_FILE]. Exit 0 on success, 1 naming the first failure.
"use strict";
const fs = require("fs");
const path = require("path");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");
const zstd = require("@foxglove/wasm-zstd");
const { readCsv, obstaclesAt, check, fail } = require("./run_files.js");

const TOPICS = [
  "/ugv/true_pose", "/ugv/estimated_pose", "/tf", "/ugv/scene", "/ugv/plant", "/ugv/controller",
  "/ugv/link/s2c", "/ugv/link/c2a", "/ugv/actuator",
];

async function main() {
  const dir = process.argv[2];
  if (!dir) fail("usage: check_mcap.js RUN_DIR");
  await zstd.isLoaded;
  const decompressHandlers = { zstd: (buffer, size) => zstd.decompress(buffer, Number(size)) };
  const bytes = fs.readFileSync(path.join(dir, "run.mcap"));
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  check(reader.statistics != undefined, "the summary has statistics");
  check(reader.chunkIndexes.length > 1, `the file is chunked (${reader.chunkIndexes.length} chunks)`);
  const topics = [...reader.channelsById.values()].map((c) => c.topic).sort();
  check(JSON.stringify(topics) === JSON.stringify([...TOPICS].sort()), `channels ${topics}`);
  for (const channel of reader.channelsById.values()) {
    const schema = reader.schemasById.get(channel.schemaId);
    check(schema && schema.encoding === "jsonschema" && channel.messageEncoding === "json", `${channel.topic}: JSON with a JSON Schema`);
    JSON.parse(new TextDecoder().decode(schema.data));
  }
  // DataEnd is the 13 bytes before the summary; its CRC covers everything before it.
  const dataEnd = Number(reader.footer.summaryStart) - 13;
  check(bytes[dataEnd] === 0x0f, "a DataEnd record ends the data section");
  check(reader.dataSectionCrc === crc32(bytes.subarray(0, dataEnd)), "the data section's CRC");

  // Every record, chunk CRCs validated.
  const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  stream.append(bytes);
  const counts = new Map();
  let record;
  while ((record = stream.nextRecord())) {
    if (record.type === "Message") counts.set(record.channelId, (counts.get(record.channelId) ?? 0n) + 1n);
  }
  check(stream.done(), "the streaming reader reached the end magic");
  for (const [id, count] of reader.statistics.channelMessageCounts) {
    check(counts.get(id) === count, `${reader.channelsById.get(id).topic}: ${counts.get(id)} messages streamed, ${count} in the statistics`);
  }

  const rows = readCsv(path.join(dir, "trajectory.csv"));
  const obstacles = readCsv(path.join(dir, "obstacles.csv"));
  const tsNs = BigInt(Math.round(Number(rows[1].t_s) * 1e9));
  const byTopic = { "/ugv/true_pose": [], "/ugv/plant": [], "/ugv/scene": [], "/ugv/estimated_pose": [] };
  const idOf = new Map([...reader.channelsById.values()].map((c) => [c.id, c.topic]));
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const topic = idOf.get(m.channelId);
    if (byTopic[topic]) byTopic[topic].push({ logTime: m.logTime, data: JSON.parse(new TextDecoder().decode(m.data)) });
  }
  check(byTopic["/ugv/true_pose"].length === rows.length, `/ugv/true_pose: ${byTopic["/ugv/true_pose"].length} messages, trajectory.csv ${rows.length} rows`);
  check(byTopic["/ugv/plant"].length === rows.length, "/ugv/plant: one message per row");
  rows.forEach((row, i) => {
    const k = BigInt(row.slot);
    const pose = byTopic["/ugv/true_pose"][i];
    const plant = byTopic["/ugv/plant"][i].data;
    const estimate = byTopic["/ugv/estimated_pose"][i].data;
    check(pose.logTime === k * tsNs, `slot ${k}: logged at its slot time`);
    check(pose.data.timestamp.sec * 1e9 + pose.data.timestamp.nsec === Number(k * tsNs), `slot ${k}: stamped with its slot time`);
    check(pose.data.pose.position.x === Number(row.x) && pose.data.pose.position.y === Number(row.y), `slot ${k}: true position`);
    const q = pose.data.pose.orientation;
    check(Math.abs(Math.atan2(q.z, q.w) * 2 - Number(row.theta)) < 1e-12, `slot ${k}: true heading`);
    for (const key of ["slot", "x", "y", "theta", "ref_x", "ref_y", "ref_theta", "v", "omega"]) {
      check(plant[key] === Number(row[key]), `slot ${k}: /ugv/plant ${key} ${plant[key]} against ${row[key]}`);
    }
    check(estimate.pose.position.x === Number(row.est_x) && estimate.pose.position.y === Number(row.est_y), `slot ${k}: estimate`);
  });
  const scenes = byTopic["/ugv/scene"].filter((s) => s.data.entities.some((e) => e.id.startsWith("obstacle/")));
  check(scenes.length === rows.length, "one obstacle scene per slot");
  scenes.forEach((scene, i) => {
    const k = Number(rows[i].slot);
    for (const o of obstaclesAt(obstacles, k, Number(rows[1].t_s))) {
      const e = scene.data.entities.find((x) => x.id === `obstacle/${o.id}`);
      check(e !== undefined, `slot ${k}: obstacle ${o.id} in the scene`);
      const c = e.cylinders[0];
      check(Math.abs(c.pose.position.x - o.x) < 1e-9 && Math.abs(c.pose.position.y - o.y) < 1e-9 &&
            c.size.x === 2 * o.radius, `slot ${k}: obstacle ${o.id} at (${c.pose.position.x}, ${c.pose.position.y}), obstacles.csv (${o.x}, ${o.y})`);
    }
  });
  console.log(`run.mcap: ${bytes.length} bytes, ${reader.chunkIndexes.length} chunks, ${reader.statistics.messageCount} messages, ` +
              `${rows.length} slots equal to trajectory.csv`);
}

main().catch((e) => fail(e.stack || String(e)));
