// What the Foxglove checks read of a run folder: its CSV files, and the
// obstacles of obstacles.csv at a slot (constant velocity, as
// common/obstacle_motion.hpp moves them).
"use strict";
const fs = require("fs");

function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exit(1);
}
function check(condition, what) {
  if (!condition) fail(what);
}
/// Rows of a CSV file as objects of strings, keyed by the header.
function readCsv(file) {
  const [header, ...lines] = fs.readFileSync(file, "utf8").trim().split("\n");
  const keys = header.split(",");
  return lines.map((line) => Object.fromEntries(line.split(",").map((v, i) => [keys[i], v])));
}
function obstaclesAt(obstacles, k, tsS) {
  const t = k * tsS;
  return obstacles.map((o) => ({
    id: Number(o.id),
    x: Number(o.x) + t * Number(o.speed) * Math.cos(Number(o.heading)),
    y: Number(o.y) + t * Number(o.speed) * Math.sin(Number(o.heading)),
    radius: Number(o.radius),
  }));
}
module.exports = { fail, check, readCsv, obstaclesAt };
