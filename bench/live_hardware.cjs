// What live clients cost `forcesync hardware` (docs/live.md, "What a live client costs the run"):
// the wrist's point-to-point case against `forcesync emulate` (slcan pty, Net F/T on loopback),
// run three ways — without --live; with --live and one client reading every channel; with that
// client and one that subscribes to every channel and never reads (its socket paused: a stalled
// client) — and each run's tick timing (summary.json's hardware.latency) and live counters printed
// as one table row.
//
// Usage (from the source tree, after building forcesync and tests/live's node modules):
//   NODE_PATH=build/tests/live/node/node_modules FORCESYNC=build/apps/forcesync \
//     node bench/live_hardware.cjs [RUNS_PER_CASE [DURATION|- [ONLY]]]
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");

const forcesync = process.env.FORCESYNC || "build/apps/forcesync";
const rigFile = path.join(__dirname, "../examples/rigs/emulated_wrist.yaml");
const runs = Number(process.argv[2] || 1);
// [DURATION] the controller's time of each run [s] (default: the scenario's 12 s); [ONLY] one case
// alone ("0", "1", "2": its clients), its files kept.
const duration = process.argv[3] && process.argv[3] !== "-" ? process.argv[3] : null;
const only = process.argv[4];
const dir = fs.mkdtempSync(path.join(os.tmpdir(), "live-hardware-bench-"));

function start(args) {
  const child = spawn(forcesync, args, { stdio: ["ignore", "pipe", "pipe"] });
  const p = { child, out: "", err: "" };
  child.stdout.on("data", (c) => { p.out += c; });
  child.stderr.on("data", (c) => { p.err += c; });
  p.exited = new Promise((resolve) => child.on("exit", resolve));
  return p;
}
const until = async (f, ms = 20000) => {
  const end = Date.now() + ms;
  while (!f() && Date.now() < end) await new Promise((r) => setTimeout(r, 10));
  return f();
};

// A client that reads every channel (the protocol's own client).
function reader(port) {
  const client = new FoxgloveClient({
    ws: new WebSocket(`ws://127.0.0.1:${port}/`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
  });
  let messages = 0;
  client.on("advertise", (list) => list.forEach((ch) => client.subscribe(ch.id)));
  client.on("message", () => { messages++; });
  return { close: () => client.close(), count: () => messages };
}
// A client that subscribes to every channel, then stops reading its socket.
function stalled(port) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}/`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  let id = 0;
  ws.on("message", (data, binary) => {
    if (binary) return;
    const m = JSON.parse(data.toString());
    if (m.op !== "advertise") return;
    ws.send(JSON.stringify({ op: "subscribe",
      subscriptions: m.channels.map((ch) => ({ id: id++, channelId: ch.id })) }));
    setTimeout(() => ws._socket.pause(), 100);
  });
  return { close: () => ws.terminate() };
}

async function runCase(name, live, clients) {
  const emulator = start(["emulate", "--rig", "wrist", "--can", "slcan:pty", "--netft",
    "127.0.0.1:0", "--log", path.join(dir, name + ".jsonl"), "--duration", "120"]);
  await until(() => /\bready\b/.test(emulator.out));
  const slcan = /slcan: (\S+)/.exec(emulator.out)[1], netft = /netft: \S+:(\d+)/.exec(emulator.out)[1];
  const out = path.join(dir, name);
  const hw = start(["hardware", "--config", rigFile, "--scenario", "point-to-point", "--controller",
    "adaptive", "--no-plots", "--quiet", "--out", out, "--set", `can.uri=slcan:${slcan}?bitrate=1000000`,
    "--set", `netft.port=${netft}`, ...(duration ? ["--duration", duration] : []),
    ...(live ? ["--live", "127.0.0.1:0"] : [])]);
  const connected = [];
  if (live) {
    await until(() => /ws:\/\/127\.0\.0\.1:(\d+)\//.test(hw.err));
    const port = Number(/ws:\/\/127\.0\.0\.1:(\d+)\//.exec(hw.err)[1]);
    if (clients >= 1) connected.push(reader(port));
    if (clients >= 2) connected.push(stalled(port));
  }
  const code = await hw.exited;
  connected.forEach((c) => c.close());
  emulator.child.kill("SIGTERM");
  await emulator.exited;
  const s = JSON.parse(fs.readFileSync(path.join(out, "summary.json"), "utf8"));
  const l = s.hardware.latency;
  const lv = s.live;
  const dropped = lv ? `queue ${lv.dropped_in_queue}; ` + lv.clients.map((c, i) =>
    `${i === 0 ? "reader" : "stalled"} sent ${c.sent}, dropped ${c.dropped}`).join("; ") : "—";
  console.log(`| ${name} | ${code} | ${l.ticks} | ${l.wake_up.p50.toFixed(1)} / ${l.wake_up.p99.toFixed(1)} / ` +
    `${l.wake_up.max.toFixed(0)} | ${l.compute.p99.toFixed(1)} | ${l.command.p99.toFixed(1)} | ` +
    `${l.missed_deadlines} | ${lv ? lv.published : "—"} | ${dropped} | ` +
    `${s.hardware.privileges.fifo_scheduling.granted ? "FIFO" : "ordinary"} |`);
}

async function main() {
  console.log("| case | exit | ticks | wake-up p50 / p99 / max [µs] | compute p99 [µs] | " +
    "command sent p99 [µs] | missed | published | dropped | loop |");
  console.log("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
  if (only !== undefined) {
    for (let k = 0; k < runs; ++k) await runCase(`case ${only}`, Number(only) > 0, Number(only));
    console.log(`(files in ${dir})`);
    return;
  }
  for (let k = 0; k < runs; ++k) {
    await runCase("no live", false, 0);
    await runCase("live, one reading client", true, 1);
    await runCase("live, reading + stalled client", true, 2);
  }
  fs.rmSync(dir, { recursive: true, force: true });
}

main().catch((e) => { console.error(e); console.error(`(files in ${dir})`); process.exit(1); });
