#!/usr/bin/env node
// test_live_view's client: connects to `experiment_runner run --live` with Foxglove's own
// client library, subscribes to every channel, decodes each message with Foxglove's decoders
// (the schema the channel advertises: omgidl or ros2msg for CDR, JSON for the scene), and
// checks each scene against the WorldState of its tick. Ends when the episode's ENDED event
// arrives (or the server closes); prints one JSON line of what it saw; exit 0 only if all
// held. Usage: check_live_view.js ws://127.0.0.1:PORT [--bridge] [--layout LAYOUT.json]
// --bridge: a robot_bridge's bus, with no episode: it ends when the server closes, and needs
// WorldState, ArenaInfo and the scene only (no agents need be there).
// --layout: also checks that every topic a Foxglove layout names is advertised, and that each
// of its message paths (".field", "[index]") resolves in a message received on that topic.
"use strict";

const path = require("path");
for (const m of ["@foxglove/ws-protocol", "ws", "@foxglove/omgidl-parser"]) {
  try {
    require.resolve(m);
  } catch {
    console.error(
      `check_live_view: ${m} is not installed in ${path.join(__dirname, "node_modules")}: ` +
        "run tools/setup (it runs `npm ci` there)");
    process.exit(3);
  }
}
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader: IdlReader } = require("@foxglove/omgidl-serialization");
const { parse: parseRosMsg } = require("@foxglove/rosmsg");
const { MessageReader: Ros2Reader } = require("@foxglove/rosmsg2-serialization");

const url = process.argv[2];
const bridge = process.argv.includes("--bridge");
const layoutAt = process.argv.indexOf("--layout");
const layout = layoutAt > 0 ? JSON.parse(require("fs").readFileSync(process.argv[layoutAt + 1])) : null;
const lastMessage = {};  // topic -> the last message decoded on it
const ENDED = 1;  // EpisodeEvent.ENDED
const failures = [];
const fail = (text) => {
  if (failures.length < 20) failures.push(text);
};

// The decoder a Foxglove panel would pick for the channel.
function decoderFor(channel) {
  if (channel.encoding === "json") {
    const text = new TextDecoder();
    return (data) => JSON.parse(text.decode(data));
  }
  if (channel.encoding === "cdr" && channel.schemaEncoding === "omgidl") {
    const reader = new IdlReader(channel.schemaName, parseIDL(channel.schema));
    return (data) => reader.readMessage(data);
  }
  if (channel.encoding === "cdr" && channel.schemaEncoding === "ros2msg") {
    const reader = new Ros2Reader(parseRosMsg(channel.schema, { ros2: true }));
    return (data) => reader.readMessage(data);
  }
  throw new Error(`no decoder for ${channel.topic}: ${channel.encoding}/${channel.schemaEncoding}`);
}

const client = new FoxgloveClient({
  ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
});
const channels = new Map();  // subscription id -> {channel, decode}
const counts = {};           // topic -> messages decoded
const statesByTick = new Map();  // tick -> WorldState
let serverInfo = null;
let scenesChecked = 0, labelsWithConcentrations = 0, timeMessages = 0;
let lastTime = 0n, ended = false;

client.on("serverInfo", (info) => {
  serverInfo = info;
  if (!info.capabilities.includes("time")) fail("serverInfo lacks the time capability");
});
client.on("advertise", (advertised) => {
  // The scene last: the runner may start the episode once the scene has a subscriber.
  const ordered = [...advertised].sort((a, b) =>
    (a.topic === "/herding/scene") - (b.topic === "/herding/scene"));
  for (const channel of ordered) {
    let decode;
    try {
      decode = decoderFor(channel);
    } catch (e) {
      fail(e.message);
      continue;
    }
    counts[channel.topic] = 0;
    channels.set(client.subscribe(channel.id), { channel, decode });
  }
});
client.on("time", ({ timestamp }) => {
  ++timeMessages;
  if (timestamp < lastTime) fail(`time went back: ${timestamp} after ${lastTime}`);
  lastTime = timestamp;
});

function nanoseconds(stamp) {
  return BigInt(stamp.sec) * 1000000000n + BigInt(stamp.nanosec ?? stamp.nsec);
}

function checkScene(scene, logTime) {
  const robots = scene.entities.filter((e) => e.id.startsWith("robot/"));
  if (robots.length === 0) return fail("a scene without robots");
  const meta = (e, key) => (e.metadata.find((m) => m.key === key) || {}).value;
  const tick = meta(robots[0], "tick");
  const state = statesByTick.get(tick);
  if (!state) return fail(`scene of tick ${tick} before its WorldState`);
  const stamp = nanoseconds(state.stamp);
  if (logTime !== stamp) fail(`scene of tick ${tick} logged at ${logTime}, WorldState at ${stamp}`);
  if (robots.length !== state.robots.length)
    fail(`tick ${tick}: ${robots.length} robots in the scene, ${state.robots.length} in WorldState`);
  for (const r of state.robots) {
    const e = robots.find((x) => x.id === `robot/${r.robot_id}`);
    if (!e) {
      fail(`tick ${tick}: robot ${r.robot_id} missing from the scene`);
      continue;
    }
    if (nanoseconds(e.timestamp) !== stamp) fail(`tick ${tick}: robot ${r.robot_id} stamped otherwise`);
    if (meta(e, "tick") !== tick) fail(`tick ${tick}: robot ${r.robot_id} of another tick`);
    const role = r.role === 0 ? "dog" : "sheep";
    if (meta(e, "role") !== role) fail(`tick ${tick}: robot ${r.robot_id} is a ${role}`);
    const body = (role === "dog" ? e.cubes : e.spheres)[0];
    if (!body) {
      fail(`tick ${tick}: robot ${r.robot_id} has no body`);
      continue;
    }
    const p = body.pose.position;
    if (Math.abs(p.x - r.x) > 1e-3 || Math.abs(p.y - r.y) > 1e-3)
      fail(`tick ${tick}: robot ${r.robot_id} at (${p.x}, ${p.y}) in the scene, (${r.x}, ${r.y}) in WorldState`);
    if (role === "dog" && e.texts.length > 0 && e.texts[0].text.includes("allocation"))
      ++labelsWithConcentrations;
  }
  ++scenesChecked;
}

client.on("message", ({ subscriptionId, timestamp, data }) => {
  const sub = channels.get(subscriptionId);
  if (!sub) return fail(`a message for unknown subscription ${subscriptionId}`);
  let message;
  try {
    message = sub.decode(data);
  } catch (e) {
    return fail(`${sub.channel.topic}: ${e.message}`);
  }
  ++counts[sub.channel.topic];
  const topic = sub.channel.topic;
  lastMessage[topic] = message;
  if (topic === "/herding/world_state") {
    statesByTick.set(String(message.tick), message);
  } else if (topic === "/herding/scene") {
    checkScene(message, timestamp);
  } else if (topic === "/herding/episode_event" && message.kind === ENDED) {
    ended = true;
    finish();
  }
});
client.on("error", (e) => fail(`client error: ${e.message || e}`));
client.on("close", () => finish());

// The layout's topics and message paths: "/topic.a.b[2].c" (no filters), and 3D panels' topics.
function layoutPaths(config) {
  const paths = [];
  for (const panel of Object.values(config.configById)) {
    for (const p of panel.paths || []) paths.push(p.value);
    if (panel.topicPath) paths.push(panel.topicPath);
    for (const topic of Object.keys(panel.topics || {})) paths.push(topic);
  }
  return paths;
}

function checkLayout() {
  const advertised = new Set([...channels.values()].map((c) => c.channel.topic));
  for (const path of layoutPaths(layout)) {
    const topic = path.match(/^[^.[{]*/)[0];
    if (!advertised.has(topic)) {
      fail(`layout: ${topic} is not advertised`);
      continue;
    }
    let value = lastMessage[topic];
    if (value === undefined) {
      fail(`layout: nothing received on ${topic}`);
      continue;
    }
    for (const [, field, index] of path.slice(topic.length).matchAll(/\.(\w+)|\[(\d+)\]/g)) {
      value = value === undefined ? undefined : field !== undefined ? value[field] : value[Number(index)];
    }
    // A dog beyond the fleet's (dogs[3] with two dogs) is a series Foxglove leaves empty.
    const dog = path.match(/\.dogs\[(\d+)\]/);
    const beyond = dog && Number(dog[1]) >= (lastMessage[topic].dogs || []).length;
    if (value === undefined && !beyond) fail(`layout: ${path} resolves to nothing`);
  }
}

let finished = false;
function finish() {
  if (finished) return;
  finished = true;
  if (!serverInfo) fail("no serverInfo");
  if (!ended && !bridge) fail("the connection ended before the episode's ENDED event");
  const needed = bridge ? ["/herding/world_state", "/herding/arena_info", "/herding/scene"]
                        : Object.keys(counts);
  for (const topic of needed) if (!counts[topic]) fail(`nothing decoded on ${topic}`);
  if (scenesChecked === 0) fail("no scene checked");
  if (labelsWithConcentrations === 0 && !bridge) fail("no dog label with its concentrations");
  if (timeMessages === 0) fail("no time message");
  if (layout) checkLayout();
  console.log(JSON.stringify({ ok: failures.length === 0, failures, counts, scenes_checked: scenesChecked,
    labels_with_concentrations: labelsWithConcentrations, time_messages: timeMessages }));
  client.close();
  process.exit(failures.length === 0 ? 0 : 1);
}
