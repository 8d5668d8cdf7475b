// The live server against the Foxglove protocol's own client (@foxglove/ws-protocol, over the ws
// package): run tests/live/live_loop in real time, subscribe to every channel it advertises,
// set a parameter during the run and one out of range, then check
//  - every received trajectory value equals the row of the run's trajectory CSV at the same time;
//  - the change is recorded (time, name, old, new) at the tick after the request and shows in the
//    trajectory from that tick (u = k e: the ratio leaves 4 there), with the command continuous;
//  - the out-of-range value is refused with a status message (level error) naming the range;
//  - the monitor, supervisor and progress channels and the time messages arrive;
//  - a second run with the change scheduled in advance (--set-at T:NAME=VALUE at the recorded
//    time) reproduces the trajectory bit for bit.
// Run by ctest (live_foxglove_client) with LIVE_LOOP and NODE_PATH set by tests/live/CMakeLists.txt.
"use strict";
const { spawn, spawnSync } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");
const assert = require("assert");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { readCsv, checkTrajectory } = require("./live_common.cjs");

const program = process.env.LIVE_LOOP;
assert(program, "LIVE_LOOP is not set");
const dir = fs.mkdtempSync(path.join(os.tmpdir(), "live-client-"));
const csvPath = path.join(dir, "trajectory.csv");
const changesPath = path.join(dir, "changes.csv");

function startRun() {
  const child = spawn(program, ["--live", "0", "--duration", "3", "--speed", "1",
    "--wait-clients", "1", "--csv", csvPath, "--changes", changesPath],
  { stdio: ["ignore", "pipe", "inherit"] });
  let out = "";
  const exited = new Promise((resolve) => child.on("exit", (code) => resolve({ code, out })));
  const port = new Promise((resolve, reject) => {
    child.stdout.on("data", (chunk) => {
      out += chunk;
      const m = /live_loop: port (\d+)/.exec(out);
      if (m) resolve(Number(m[1]));
    });
    child.on("exit", () => reject(new Error("live_loop exited before listening:\n" + out)));
  });
  return { child, port, exited };
}

async function main() {
  const run = startRun();
  const port = await run.port;
  const client = new FoxgloveClient({
    ws: new WebSocket(`ws://127.0.0.1:${port}/`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
  });
  const channels = new Map(); // subscription id → channel
  const received = new Map(); // topic → [message]
  const statuses = [];
  const parameterReplies = [];
  let serverInfo = null;
  let lastTime = 0n;
  let timeMessages = 0;
  let requestTime = null; // run time when the setParameters was sent
  let sent = false;

  client.on("serverInfo", (info) => { serverInfo = info; });
  client.on("status", (s) => statuses.push(s));
  client.on("parameterValues", (p) => parameterReplies.push(p));
  client.on("advertise", (list) => {
    for (const channel of list) {
      assert.strictEqual(channel.encoding, "json");
      JSON.parse(channel.schema); // a JSON schema per channel
      channels.set(client.subscribe(channel.id), channel);
    }
  });
  client.on("time", (t) => {
    timeMessages++;
    lastTime = t.timestamp;
    if (!sent && t.timestamp >= 1_000_000_000n) {
      sent = true;
      requestTime = Number(t.timestamp) / 1e9;
      client.setParameters([{ name: "gain.k", value: 6 }], "set-gain");
      client.setParameters([{ name: "plant.tau", value: -1 }], "out-of-range");
      client.getParameters([], "all");
    }
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const channel = channels.get(subscriptionId);
    const message = JSON.parse(new TextDecoder().decode(data));
    assert.strictEqual(BigInt(Math.round(message.t * 1e9)), timestamp,
      `${channel.topic}: the message's time stamp is the run's time`);
    if (!received.has(channel.topic)) received.set(channel.topic, []);
    received.get(channel.topic).push(message);
  });
  const closed = new Promise((resolve) => client.on("close", resolve));
  const { code, out } = await run.exited;
  await Promise.race([closed, new Promise((r) => setTimeout(r, 2000))]);
  client.close();
  assert.strictEqual(code, 0, "live_loop failed:\n" + out);

  // serverInfo: capabilities and the parameter list with ranges and units.
  assert(serverInfo, "no serverInfo");
  for (const cap of ["time", "parameters", "parametersSubscribe"])
    assert(serverInfo.capabilities.includes(cap), `capability ${cap} missing`);
  const listed = JSON.parse(serverInfo.metadata.parameters);
  const k = listed.find((p) => p.name === "gain.k");
  assert(k && k.settable && k.ramp_time === 0.1, "gain.k listed with its ramp");
  assert.strictEqual(listed.find((p) => p.name === "plant.tau").unit, "s");

  // Every received trajectory value equals the CSV row at the same time.
  const csv = readCsv(csvPath);
  checkTrajectory({ channels, received }, csv, 0.8);
  for (const topic of ["/monitor/lyapunov", "/supervisor/state", "/run/progress"])
    assert((received.get(topic) || []).length > 0, `nothing on ${topic}`);
  assert.strictEqual(received.get("/supervisor/state")[0].state, "running");
  assert(timeMessages > 10 && lastTime >= 2_900_000_000n, "time messages with the run's time");

  // The change: recorded at the tick after the request, in the trajectory from there, bumpless.
  assert(sent, "the parameter was never set");
  const changes = fs.readFileSync(changesPath, "utf8").trim().split("\n").slice(1)
    .map((l) => l.split(","));
  assert.strictEqual(changes.length, 1, "one change recorded: " + JSON.stringify(changes));
  const [tcText, name, oldValue, newValue] = changes[0];
  const tc = Number(tcText);
  assert.strictEqual(name, "gain.k");
  assert.strictEqual(Number(oldValue), 4);
  assert.strictEqual(Number(newValue), 6);
  assert(tc >= requestTime && tc <= requestTime + 0.1,
    `applied at t = ${tc}, requested at ${requestTime}: the next ticks`);
  const reply = parameterReplies.find((p) => p.id === "set-gain");
  assert(reply && reply.parameters[0].value === 6, "parameterValues answers the set");
  const refused = statuses.find((s) => /plant\.tau/.test(s.message));
  assert(refused && refused.level === 2 && /out of range/.test(refused.message),
    "out-of-range refused with an error status: " + JSON.stringify(statuses));
  const iu = csv.header.indexOf("u"), ie = csv.header.indexOf("e");
  const first = csv.rows.findIndex((r) => r[0] >= tc);
  for (let r = first - 50; r < first; ++r)
    assert(Math.abs(csv.rows[r][iu] / csv.rows[r][ie] - 4) < 1e-12, `k = 4 before the change (row ${r})`);
  const ratio = csv.rows[first][iu] / csv.rows[first][ie];
  assert(ratio > 4 && ratio < 4.05, `k moved a ramp step at the first row after it: ${ratio}`);
  const du = (r) => Math.abs(csv.rows[r][iu] - csv.rows[r - 1][iu]);
  let before = 0, across = 0;
  for (let r = first - 50; r < first; ++r) before = Math.max(before, du(r));
  for (let r = first; r < first + 60; ++r) across = Math.max(across, du(r));
  const stepAtOnce = 2 * Math.abs(csv.rows[first][ie]);
  assert(across < 2 * before + 0.05 * stepAtOnce,
    `the command is continuous across the change: |Δu| ${across} (before ${before}; a change at once would jump ${stepAtOnce})`);

  // The same change scheduled in advance reproduces the run bit for bit.
  const replayCsv = path.join(dir, "replay.csv");
  const replay = spawnSync(program, ["--duration", "3", "--speed", "0", "--csv", replayCsv,
    "--set-at", `${tcText}:gain.k=6`], { encoding: "utf8" });
  assert.strictEqual(replay.status, 0, replay.stderr);
  const again = readCsv(replayCsv);
  assert.strictEqual(again.lines.length, csv.lines.length);
  for (let r = 0; r < csv.lines.length; ++r)
    assert.strictEqual(again.lines[r], csv.lines[r], `row ${r} differs from the live run`);

  fs.rmSync(dir, { recursive: true, force: true });
  console.log(`live_foxglove_client: ${csv.rows.length} rows, change at t = ${tc} s, ` +
    `${received.get("/trajectory/command").length} command messages checked`);
  console.log("1 passed, 0 failed");
}

main().catch((e) => {
  console.error(e);
  console.error(`(files kept in ${dir})`);
  process.exit(1);
});
