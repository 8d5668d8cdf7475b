// `forcesync simulate --live 127.0.0.1:0` against the Foxglove protocol's own client
// (@foxglove/ws-protocol): the wrist's point-to-point run with the Lyapunov monitors, paced at
// real time, one client subscribed to every channel. During the run the client sets a ramped
// gain and asks for a value out of range; then
//  - every received trajectory value equals trajectory.csv's row at the same time;
//  - the monitor's V(t) and bound and the progress arrive;
//  - the change is recorded (parameter_changes.csv, summary.json's parameter_changes) at a tick
//    after the request, shows in the trajectory from there, with the command continuous;
//  - the value out of range is refused with a status message (level error) naming the range;
//  - summary.json's live counters say what was published and sent;
//  - `simulate --set-at T:NAME=VALUE` at the recorded time (no --live) reproduces trajectory.csv
//    bit for bit.
// Run by ctest (live_simulate_client) with FORCESYNC and NODE_PATH set by tests/live/CMakeLists.txt.
"use strict";
const { spawnSync } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");
const assert = require("assert");
const { forcesync, start, connect, readCsv, checkTrajectory, setGainAt, readChanges,
  assertContinuousAcross } = require("./live_common.cjs");

const dir = fs.mkdtempSync(path.join(os.tmpdir(), "live-simulate-"));
// The wrist's reference shaper's ω [rad/s]: ramped (θ̈_r = ω²(θ_d − θ_r) − 2ω θ̇_r reads it).
const gain = "controller/shaper.omega";
const common = ["simulate", "--rig", "wrist", "--scenario", "point-to-point", "--duration", "3",
  "--monitor", "lyapunov", "--no-plots", "--quiet"];

async function main() {
  const out = path.join(dir, "live");
  const run = start([...common, "--live", "127.0.0.1:0", "--live-wait", "1", "--out", out]);
  const port = await run.port;
  const c = connect(port);
  const request = setGainAt(c, gain, 1.0);
  const code = await run.exited;
  await Promise.race([c.closed, new Promise((r) => setTimeout(r, 2000))]);
  c.client.close();
  assert.strictEqual(code, 0, "simulate failed:\n" + run.err);

  for (const cap of ["time", "parameters", "parametersSubscribe"])
    assert(c.serverInfo.capabilities.includes(cap), `capability ${cap} missing`);
  assert.strictEqual(c.serverInfo.metadata.tuning, "on");
  const csv = readCsv(path.join(out, "trajectory.csv"));
  const { topics, checked } = checkTrajectory(c, csv, 0.8);
  for (const topic of ["/monitor/lyapunov", "/run/progress"])
    assert((c.received.get(topic) || []).length > 0, `nothing on ${topic}`);
  const v = c.received.get("/monitor/lyapunov");
  assert(v.every((m) => typeof m.V === "number" && typeof m.bound === "number"), "V and bound");
  assert(c.timeMessages > 10 && c.time >= 2.9, "time messages with the run's time");

  // The change: at a tick after the request, recorded in both places, in the trajectory.
  assert(request.time !== null, "the parameter was never set");
  const requestTime = request.time;
  const p = request.parameter;
  const changes = readChanges(path.join(out, "parameter_changes.csv"));
  assert.strictEqual(changes.length, 1, "one change recorded: " + JSON.stringify(changes));
  const ch = changes[0];
  assert.strictEqual(ch.name, gain);
  assert.strictEqual(ch.old, p.default);
  assert.strictEqual(ch.new, p.default * 1.5);
  assert(ch.t >= requestTime && ch.t <= requestTime + 0.1,
    `applied at t = ${ch.t}, requested at ${requestTime}: the next ticks`);
  const summary = JSON.parse(fs.readFileSync(path.join(out, "summary.json"), "utf8"));
  assert.deepStrictEqual(summary.parameter_changes,
    [{ t: ch.t, name: gain, old: ch.old, new: ch.new }]);
  assert(summary.live.published > 0 && summary.live.dropped_in_queue === 0, JSON.stringify(summary.live));
  assert.strictEqual(summary.live.clients.length, 1);
  assert(summary.live.clients[0].sent > 0, "the client's messages counted");
  const reply = c.parameterReplies.find((r) => r.id === "set-gain");
  assert(reply && reply.parameters[0].value === ch.new, "parameterValues answers the set");
  const refused = c.statuses.find((s) => s.message.includes(gain) && /out of range/.test(s.message));
  assert(refused && refused.level === 2, "out-of-range refused with an error status: " +
    JSON.stringify(c.statuses));

  // The command (the drive's setpoint) is continuous across the change: a ramp over 0.1 s.
  assertContinuousAcross(csv, "setpoint", ch.t, 20, 2);

  // The same change scheduled in advance reproduces the run bit for bit.
  const replay = path.join(dir, "replay");
  const r = spawnSync(forcesync, [...common, "--set-at", `${ch.text}:${gain}=${ch.new}`,
    "--out", replay], { encoding: "utf8" });
  assert.strictEqual(r.status, 0, r.stderr);
  const again = readCsv(path.join(replay, "trajectory.csv"));
  assert.strictEqual(again.lines.length, csv.lines.length);
  for (let k = 0; k < csv.lines.length; ++k)
    assert.strictEqual(again.lines[k], csv.lines[k], `row ${k} differs from the live run`);
  const replayed = JSON.parse(fs.readFileSync(path.join(replay, "summary.json"), "utf8"));
  assert.deepStrictEqual(replayed.parameter_changes, summary.parameter_changes);

  fs.rmSync(dir, { recursive: true, force: true });
  console.log(`live_simulate_client: ${csv.rows.length} rows, ${topics.length} trajectory ` +
    `channels, ${checked} values checked, change at t = ${ch.t} s; replay identical`);
  console.log("1 passed, 0 failed");
}

main().catch((e) => {
  console.error(e);
  console.error(`(files kept in ${dir})`);
  process.exit(1);
});
