// `forcesync hardware --live 127.0.0.1:0 --live-tune` against `forcesync emulate --live
// 127.0.0.1:0` (two real processes: the CAN bus on the emulator's pseudo-terminal, the Net F/T on
// UDP loopback), each watched by the Foxglove protocol's own client (@foxglove/ws-protocol):
//  - every received trajectory value equals the hardware run's trajectory.csv row at the same
//    time; the supervisor's state arrives ("running" during the control loop, its end after);
//  - a gain set during the control loop is recorded (parameter_changes.csv, summary.json) at a
//    tick after the request and is in the trajectory from there; a value out of range is refused
//    with an error status; summary.json has the live counters;
//  - the emulator publishes its world's state (/world/state) with the world's time;
//  - then a second run without --live-tune: its parameters are listed, setParameters is refused
//    with a status naming --live-tune, nothing is changed; with --monitor lyapunov its monitors'
//    V(t) and bound arrive on /monitor/lyapunov.
// Run by ctest (live_hardware_client, label live: two 1 kHz loops, run alone) with
// FORCESYNC, FORCESYNC_SOURCE_DIR and NODE_PATH set by tests/live/CMakeLists.txt.
"use strict";
const fs = require("fs");
const os = require("os");
const path = require("path");
const assert = require("assert");
const { start, connect, readCsv, checkTrajectory, setGainAt, readChanges, assertContinuousAcross } =
  require("./live_common.cjs");

const dir = fs.mkdtempSync(path.join(os.tmpdir(), "live-hardware-"));
const rigFile = path.join(process.env.FORCESYNC_SOURCE_DIR, "examples/rigs/emulated_wrist.yaml");
const gain = "controller/shaper.omega";

// The emulator on a new pty, served live; resolves once it printed "ready".
async function startEmulator(name) {
  const e = start(["emulate", "--rig", "wrist", "--can", "slcan:pty", "--netft", "127.0.0.1:0",
    "--log", path.join(dir, name + ".jsonl"), "--duration", "60", "--live", "127.0.0.1:0"]);
  const port = await e.port;
  const deadline = Date.now() + 20000;
  while (!/\bready\b/.test(e.out) && Date.now() < deadline) await new Promise((r) => setTimeout(r, 20));
  const slcan = /slcan: (\S+)/.exec(e.out), netft = /netft: \S+:(\d+)/.exec(e.out);
  assert(slcan && netft, "emulate's endpoints:\n" + e.out + e.err);
  e.endpoints = ["--set", `can.uri=slcan:${slcan[1]}?bitrate=1000000`, "--set",
    `netft.port=${netft[1]}`];
  e.livePort = port;
  return e;
}

// One hardware run against a fresh emulator, a client on each; `arm(client)` before the run.
async function runHardware(name, tune, arm, extra = []) {
  const emulator = await startEmulator(name);
  const world = connect(emulator.livePort);
  const out = path.join(dir, name);
  const hw = start(["hardware", "--config", rigFile, "--scenario", "point-to-point",
    "--controller", "adaptive", "--duration", "3", "--no-plots", "--quiet", "--out", out,
    "--live", "127.0.0.1:0", ...(tune ? ["--live-tune"] : []), ...extra, ...emulator.endpoints]);
  const c = connect(await hw.port);
  arm(c);
  const code = await hw.exited;
  await Promise.race([c.closed, new Promise((r) => setTimeout(r, 2000))]);
  c.client.close();
  world.client.close();
  emulator.child.kill("SIGTERM");
  assert.strictEqual(await emulator.exited, 0, "emulate failed:\n" + emulator.err);
  assert.strictEqual(code, 0, "hardware failed:\n" + hw.err);
  return { c, world, out };
}

async function main() {
  // 1. --live-tune: a change during the control loop, one refused.
  let request = null;
  const tuned = await runHardware("tuned", true, (c) => { request = setGainAt(c, gain, 1.0); });
  const { c, world, out } = tuned;
  assert(request.time !== null, "the parameter was never set");
  const requestTime = request.time, listed = request.listed, p = request.parameter;
  assert.strictEqual(c.serverInfo.metadata.tuning, "on");
  assert(!listed.some((p) => p.name.startsWith("world/")), "the robot's world has no parameters");
  const csv = readCsv(path.join(out, "trajectory.csv"));
  const { topics, checked } = checkTrajectory(c, csv, 0.8);
  const states = c.received.get("/supervisor/state") || [];
  assert(states.some((s) => s.state === "running" && s.code === 0), "supervisor running");
  assert.strictEqual(states[states.length - 1].state, "completed", "the run's end published");
  assert((c.received.get("/run/progress") || []).length > 0, "progress");
  const changes = readChanges(path.join(out, "parameter_changes.csv"));
  assert.strictEqual(changes.length, 1, JSON.stringify(changes));
  assert.strictEqual(changes[0].name, gain);
  assert.strictEqual(changes[0].old, p.default);
  assert.strictEqual(changes[0].new, p.default * 1.5);
  assert(changes[0].t >= requestTime && changes[0].t <= requestTime + 0.1,
    `applied at ${changes[0].t}, requested at ${requestTime}`);
  const summary = JSON.parse(fs.readFileSync(path.join(out, "summary.json"), "utf8"));
  assert.deepStrictEqual(summary.parameter_changes,
    [{ t: changes[0].t, name: gain, old: changes[0].old, new: changes[0].new }]);
  assert(summary.live.published > 0 && summary.live.clients[0].sent > 0, JSON.stringify(summary.live));
  assert(c.parameterReplies.some((r) => r.id === "set-gain" && r.parameters[0].value === changes[0].new));
  assert(c.statuses.some((s) => s.level === 2 && s.message.includes(gain) && /out of range/.test(s.message)),
    JSON.stringify(c.statuses));
  // The drive's setpoint is continuous across the change on the robot too (the measured angle's
  // one-count dither moves it every tick, hence the wider window and factor than simulate's).
  assertContinuousAcross(csv, "setpoint", changes[0].t, 50, 3);
  const w = world.received.get("/world/state") || [];
  assert(w.length > 1000, `${w.length} world states from the emulator`);
  assert(w.every((m) => typeof m.theta === "number" && typeof m.tau === "number"));
  assert(w[w.length - 1].t > 2.5, "the world's time");

  // 2. without --live-tune: listed, refused with a status naming the flag, nothing changed.
  let asked = false;
  const watched = await runHardware("watched", false, (c2) => {
    c2.onTime = (t) => {
      if (asked || t < 0.5) return;
      asked = true;
      c2.client.setParameters([{ name: gain, value: 30 }], "refused");
    };
  }, ["--monitor", "lyapunov"]);
  assert(asked, "the parameter was never set");
  assert.strictEqual(watched.c.serverInfo.metadata.tuning, "off");
  const refusal = watched.c.statuses.find((s) => /--live-tune/.test(s.message));
  assert(refusal && refusal.level === 2, JSON.stringify(watched.c.statuses));
  assert.strictEqual(readChanges(path.join(watched.out, "parameter_changes.csv")).length, 0);
  // With --monitor lyapunov the monitors' V(t) and bound (against the model's human) are live.
  const v = watched.c.received.get("/monitor/lyapunov") || [];
  assert(v.length > 10 && v.every((m) => typeof m.V === "number" && typeof m.bound === "number"),
    `${v.length} monitor messages`);

  fs.rmSync(dir, { recursive: true, force: true });
  console.log(`live_hardware_client: ${csv.rows.length} rows, ${topics.length} trajectory ` +
    `channels, ${checked} values checked; change at t = ${changes[0].t} s; ${w.length} world ` +
    `states; without --live-tune refused: ${refusal.message}`);
  console.log("1 passed, 0 failed");
}

main().catch((e) => {
  console.error(e);
  console.error(`(files kept in ${dir})`);
  process.exit(1);
});
