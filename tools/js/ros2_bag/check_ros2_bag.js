#!/usr/bin/env node
// Reads a bus.mcap as a ROS 2 tool would, with Foxglove's own ROS 2 libraries: @mcap/core
// reads the file (CRCs checked), @foxglove/rosmsg parses each ros2msg schema and
// @foxglove/rosmsg2-serialization decodes every message. Checks the bag's ROS 2 form (profile,
// schema and message encodings, QoS and rosbag2 metadata) and, given the episode's
// trajectories.csv, that every robot position of every tick there is what the bag's
// WorldState of that tick says.
//
//   node check_ros2_bag.js BUS.mcap [TRAJECTORIES.csv]
//
// Exits 0 and prints one "ok" line when everything holds, 1 with every problem otherwise,
// 2 on bad usage or missing libraries (run tools/setup, which runs npm ci here).
"use strict";

const fs = require("fs");
const path = require("path");

let McapStreamReader, parse, MessageReader;
try {
  ({ McapStreamReader } = require("@mcap/core"));
  ({ parse } = require("@foxglove/rosmsg"));
  ({ MessageReader } = require("@foxglove/rosmsg2-serialization"));
} catch (e) {
  console.error(
    `check_ros2_bag: Foxglove's libraries are not installed in ${path.join(__dirname, "node_modules")} ` +
      `(run tools/setup, which runs npm ci there): ${e.message}`,
  );
  process.exit(2);
}

const [mcapPath, csvPath] = process.argv.slice(2);
if (!mcapPath) {
  console.error("usage: check_ros2_bag.js BUS.mcap [TRAJECTORIES.csv]");
  process.exit(2);
}

const problems = [];
const problem = (what) => {
  if (problems.length < 50) problems.push(what);
};

// Every record of the file, in order (chunks opened).
function readRecords(file) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(new Uint8Array(fs.readFileSync(file)));
  const records = [];
  for (let r; (r = reader.nextRecord()) !== undefined; ) records.push(r);
  if (!reader.done()) problem(`${file}: not a complete MCAP file (${reader.bytesRemaining()} bytes left)`);
  return records;
}

const records = readRecords(mcapPath);
const header = records.find((r) => r.type === "Header");
if (!header || header.profile !== "ros2") {
  problem(`Header profile is '${header ? header.profile : "(no Header)"}', not 'ros2'`);
}

const schemas = new Map();
const channels = new Map();
const metadata = [];
const messages = [];
for (const r of records) {
  if (r.type === "Schema") schemas.set(r.id, r);
  else if (r.type === "Channel") channels.set(r.id, r);
  else if (r.type === "Metadata") metadata.push(r);
  else if (r.type === "Message") messages.push(r);
}

// One reader per channel, from its schema alone.
const readers = new Map();
for (const [id, ch] of channels) {
  const schema = schemas.get(ch.schemaId);
  if (!schema) {
    problem(`channel ${ch.topic} has no schema`);
    continue;
  }
  if (schema.encoding !== "ros2msg") problem(`${ch.topic}: schema encoding '${schema.encoding}', not 'ros2msg'`);
  if (!/^[A-Za-z0-9_]+\/msg\/[A-Za-z0-9_]+$/.test(schema.name)) {
    problem(`${ch.topic}: schema name '${schema.name}' is not pkg/msg/Type`);
  }
  if (ch.messageEncoding !== "cdr") problem(`${ch.topic}: message encoding '${ch.messageEncoding}', not 'cdr'`);
  if (!ch.topic.startsWith("/")) problem(`${ch.topic}: not a ROS 2 topic name`);
  const qos = ch.metadata.get("offered_qos_profiles");
  if (!qos || !/^- history: keep_(last|all)\n/.test(qos) || !/\n {2}reliability: (reliable|best_effort)\n/.test(qos)) {
    problem(`${ch.topic}: offered_qos_profiles missing or not rosbag2's form: ${JSON.stringify(qos)}`);
  }
  try {
    const definitions = parse(new TextDecoder().decode(schema.data), { ros2: true });
    readers.set(id, new MessageReader(definitions));
  } catch (e) {
    problem(`${ch.topic}: schema ${schema.name} does not parse: ${e.message}`);
  }
}

// rosbag2's own metadata record: metadata.yaml, as `ros2 bag info` reads it.
const bag = metadata.filter((m) => m.name === "rosbag2");
if (bag.length !== 1) {
  problem(`${bag.length} 'rosbag2' Metadata records, not 1`);
} else {
  const yaml = bag[0].metadata.get("serialized_metadata") || "";
  const count = /^message_count: (\d+)$/m.exec(yaml);
  if (!/^version: 9$/m.test(yaml) || !/^storage_identifier: mcap$/m.test(yaml)) {
    problem(`rosbag2 metadata lacks version 9 / storage_identifier mcap:\n${yaml}`);
  }
  if (!count || Number(count[1]) !== messages.length) {
    problem(`rosbag2 metadata message_count ${count ? count[1] : "(none)"}, file has ${messages.length}`);
  }
  for (const ch of channels.values()) {
    if (!yaml.includes(`name: ${ch.topic}\n`)) problem(`rosbag2 metadata does not list ${ch.topic}`);
  }
}

// Every message decodes, to exactly its bytes.
const worldStates = new Map(); // tick -> [robots of each copy]
const perTopic = new Map();
for (const m of messages) {
  const ch = channels.get(m.channelId);
  const reader = readers.get(m.channelId);
  if (!ch || !reader) continue;
  const bytes = m.data;
  if (bytes.length < 4 || bytes[0] !== 0x00 || bytes[1] !== 0x01) {
    problem(`${ch.topic} message ${m.sequence}: encapsulation is not CDR_LE`);
    continue;
  }
  let decoded;
  try {
    decoded = reader.readMessage(bytes);
  } catch (e) {
    problem(`${ch.topic} message ${m.sequence}: does not decode: ${e.message}`);
    continue;
  }
  // XCDR1 writers may pad to a multiple of 4 (the encapsulation options say how much).
  const padding = bytes[3] & 0x03;
  if (reader.lastReadByteLength() !== bytes.length - padding) {
    problem(
      `${ch.topic} message ${m.sequence}: decoding used ${reader.lastReadByteLength()} of ` +
        `${bytes.length} bytes (padding ${padding}): the schema does not fit the payload`,
    );
  }
  perTopic.set(ch.topic, (perTopic.get(ch.topic) || 0) + 1);
  if (ch.topic === "/herding/world_state") {
    const tick = Number(decoded.tick);
    if (!worldStates.has(tick)) worldStates.set(tick, []);
    worldStates.get(tick).push(decoded.robots);
  }
}
if (!perTopic.get("/herding/world_state")) problem("no /herding/world_state message decoded");

// trajectories.csv: tick,time_s,id,name,role,x_m,y_m,yaw_rad,... with x and y printed to 5
// decimals, so each must be the bag's value rounded to 5 decimals (within 5e-6 of it).
let rowsChecked = 0;
if (csvPath) {
  const lines = fs.readFileSync(csvPath, "utf8").trim().split("\n");
  const columns = lines[0].split(",");
  const col = (name) => {
    const i = columns.indexOf(name);
    if (i < 0) problem(`${csvPath}: no column ${name}`);
    return i;
  };
  const [iTick, iId, iX, iY] = ["tick", "id", "x_m", "y_m"].map(col);
  for (let n = 1; n < lines.length; ++n) {
    const f = lines[n].split(",");
    const tick = Number(f[iTick]);
    const id = Number(f[iId]);
    const copies = worldStates.get(tick);
    if (!copies) {
      problem(`${csvPath} line ${n + 1}: tick ${tick} has no WorldState in the bag`);
      continue;
    }
    for (const robots of copies) {
      const r = robots.find((robot) => robot.robot_id === id);
      if (!r) {
        problem(`${csvPath} line ${n + 1}: robot ${id} not in the bag's WorldState of tick ${tick}`);
        continue;
      }
      for (const [axis, text] of [["x", f[iX]], ["y", f[iY]]]) {
        const value = r[axis];
        if (Math.abs(value - Number(text)) > 5e-6 || value.toFixed(5) !== text) {
          problem(`tick ${tick} robot ${id}: bag ${axis} ${value}, ${csvPath} says ${text}`);
        }
      }
    }
    ++rowsChecked;
  }
  if (rowsChecked === 0) problem(`${csvPath}: no rows checked`);
}

if (problems.length > 0) {
  console.error(`check_ros2_bag: ${mcapPath}:\n  ${problems.join("\n  ")}`);
  process.exit(1);
}
const topics = [...perTopic].map(([t, n]) => `${t} ${n}`).join(", ");
console.log(
  `check_ros2_bag: ok: ${messages.length} messages on ${channels.size} channels decoded (${topics}); ` +
    `${worldStates.size} ticks; ${rowsChecked} trajectory rows agree`,
);
