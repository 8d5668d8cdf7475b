// What the node tests of the forcesync commands served live share (tests/live/
// simulate_live_test.cjs, hardware_live_test.cjs): starting a command and finding its live port in
// its start message, a Foxglove client that subscribes to every channel and records what arrives,
// reading a CSV, and checking the received values against the trajectory's rows.
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const assert = require("assert");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");

const forcesync = process.env.FORCESYNC;

// Runs `forcesync args…`; `port` resolves with the live port of its start message on stderr
// ("live: serving http://127.0.0.1:PORT/ …"), `stdout` collects stdout, `exited` resolves at exit.
function start(args, { echo = false } = {}) {
  assert(forcesync, "FORCESYNC is not set");
  const child = spawn(forcesync, args, { stdio: ["ignore", "pipe", "pipe"] });
  const run = { child, out: "", err: "" };
  child.stdout.on("data", (chunk) => { run.out += chunk; });
  run.exited = new Promise((resolve) => child.on("exit", (code) => resolve(code)));
  run.port = new Promise((resolve, reject) => {
    child.stderr.on("data", (chunk) => {
      run.err += chunk;
      if (echo) process.stderr.write(chunk);
      const m = /ws:\/\/127\.0\.0\.1:(\d+)\//.exec(run.err);
      if (m) resolve(Number(m[1]));
    });
    child.on("exit", () => reject(new Error(`forcesync ${args[0]} exited before serving:\n${run.err}`)));
  });
  return run;
}

// A FoxgloveClient on ws://127.0.0.1:port that subscribes to every advertised channel and keeps
// every message by topic, the statuses, the parameter values and the run's time.
function connect(port) {
  const client = new FoxgloveClient({
    ws: new WebSocket(`ws://127.0.0.1:${port}/`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
  });
  const c = { client, channels: new Map(), received: new Map(), statuses: [], parameterReplies: [],
    serverInfo: null, time: 0, timeMessages: 0, onTime: null };
  client.on("serverInfo", (info) => { c.serverInfo = info; });
  client.on("status", (s) => c.statuses.push(s));
  client.on("parameterValues", (p) => c.parameterReplies.push(p));
  client.on("advertise", (list) => {
    for (const channel of list) {
      assert.strictEqual(channel.encoding, "json");
      JSON.parse(channel.schema);
      c.channels.set(client.subscribe(channel.id), channel);
    }
  });
  client.on("time", (t) => {
    c.timeMessages++;
    c.time = Number(t.timestamp) / 1e9;
    if (c.onTime) c.onTime(c.time);
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const channel = c.channels.get(subscriptionId);
    const message = JSON.parse(new TextDecoder().decode(data));
    assert.strictEqual(BigInt(Math.round(message.t * 1e9)), timestamp,
      `${channel.topic}: the message's time stamp is the run's time`);
    if (!c.received.has(channel.topic)) c.received.set(channel.topic, []);
    c.received.get(channel.topic).push(message);
  });
  c.closed = new Promise((resolve) => client.on("close", resolve));
  return c;
}

function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").trim().split("\n");
  const header = lines[0].split(",");
  return { header, lines: lines.slice(1), rows: lines.slice(1).map((l) => l.split(",").map(Number)) };
}

// Every message of every /trajectory/ channel equals the CSV's row at its time, field by field;
// returns how many values were checked. `fraction`: the share of rows each channel must have got.
function checkTrajectory(c, csv, fraction) {
  const byTime = new Map(csv.rows.map((r) => [r[0], r]));
  let checked = 0;
  const topics = [...new Set([...c.channels.values()].map((ch) => ch.topic))]
    .filter((t) => t.startsWith("/trajectory/"));
  assert(topics.length >= 2, "trajectory channels advertised: " + topics.join(", "));
  for (const topic of topics) {
    const messages = c.received.get(topic) || [];
    assert(messages.length >= fraction * csv.rows.length,
      `${topic}: ${messages.length} messages for ${csv.rows.length} rows`);
    for (const m of messages) {
      const row = byTime.get(m.t);
      assert(row, `${topic}: no CSV row at t = ${m.t}`);
      for (const [name, value] of Object.entries(m)) {
        if (name === "t") continue;
        const column = csv.header.indexOf(name);
        assert(column > 0, `${topic}: field ${name} is not a trajectory column`);
        assert.strictEqual(value, row[column], `${topic} ${name} at t = ${m.t}`);
        checked++;
      }
    }
  }
  return { topics, checked };
}

// Once the run's time passes t0: asks for parameter `name` = 1.5 × its default (id "set-gain")
// and = −1 (out of range, id "out-of-range"). Returns {time: the run's time of the request,
// listed: the serverInfo's parameter list, parameter: name's entry}.
function setGainAt(c, name, t0) {
  const request = { time: null, listed: null, parameter: null };
  c.onTime = (t) => {
    if (request.time !== null || t < t0) return;
    request.time = t;
    request.listed = JSON.parse(c.serverInfo.metadata.parameters);
    request.parameter = request.listed.find((q) => q.name === name);
    assert(request.parameter, `${name} listed: ${request.listed.map((q) => q.name).join(", ")}`);
    c.client.setParameters([{ name, value: request.parameter.default * 1.5 }], "set-gain");
    c.client.setParameters([{ name, value: -1 }], "out-of-range");
  };
  return request;
}

// The changes of parameter_changes.csv: [{t, text (t as written), name, old, new}].
function readChanges(file) {
  return fs.readFileSync(file, "utf8").trim().split("\n").slice(1).filter((l) => l).map((l) => {
    const [text, name, oldValue, newValue] = l.split(",");
    return { t: Number(text), text, name, old: Number(oldValue), new: Number(newValue) };
  });
}

// The command `column` of a trajectory is continuous across a change applied at t: its largest
// tick-to-tick step over the `window` rows from t is at most `factor` times the largest over the
// `window` rows before (a ramped change moves it by 1/100 of its effect per tick).
function assertContinuousAcross(csv, column, t, window, factor) {
  const iu = csv.header.indexOf(column);
  assert(iu > 0, `no column ${column}`);
  const first = csv.rows.findIndex((r) => r[0] >= t);
  assert(first > window && first + window < csv.rows.length, `t = ${t} too close to an end`);
  const du = (r) => Math.abs(csv.rows[r][iu] - csv.rows[r - 1][iu]);
  let before = 0, across = 0;
  for (let r = first - window; r < first; ++r) before = Math.max(before, du(r));
  for (let r = first; r < first + window; ++r) across = Math.max(across, du(r));
  assert(across <= factor * before + 1e-12,
    `${column} is continuous across the change at ${t}: |Δ| ${across} after, ${before} before`);
}

module.exports = { forcesync, start, connect, readCsv, checkTrajectory, setGainAt, readChanges,
  assertContinuousAcross };
