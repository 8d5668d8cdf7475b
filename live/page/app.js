// The live page: a small Foxglove WebSocket client (foxglove.websocket.v1) that subscribes to
// every channel the server advertises and plots each channel's numeric fields against the run's
// time with uPlot; text fields (a supervisor's state, faults) are shown as text. The server is
// forcesync's live::FoxgloveServer; this client is the page's only code.
"use strict";

const WINDOW_S = 10;         // seconds of run time shown
const MAX_POINTS = 4000;     // per chart, oldest dropped
const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                "#7f7f7f", "#bcbd22", "#17becf"];

const channels = new Map();      // channel id → {topic, numeric: [names], text: [names], chart}
const subscriptions = new Map(); // subscription id → channel id
const parameterInfo = new Map(); // name → {unit, min, max, settable}
let nextSubscription = 1;
let ws = null;
let dirty = false;

function statusLine(text) {
  const el = document.getElementById("status");
  el.textContent = (text + "\n" + el.textContent).split("\n").slice(0, 6).join("\n");
}

function fieldsOf(schemaText) {
  const numeric = [], text = [];
  try {
    const schema = JSON.parse(schemaText);
    for (const [name, p] of Object.entries(schema.properties || {})) {
      if (name === "t") continue;
      const type = Array.isArray(p.type) ? p.type : [p.type];
      if (type.includes("number")) numeric.push({name, unit: (p.description || "").replace(/^\[|\]$/g, "")});
      else if (type.includes("string")) text.push(name);
    }
  } catch (e) { statusLine("bad schema: " + e); }
  return {numeric, text};
}

function makeChart(channel) {
  const box = document.createElement("div");
  box.className = "chart";
  box.dataset.topic = channel.topic;
  const title = document.createElement("h2");
  title.textContent = channel.topic;
  box.appendChild(title);
  document.getElementById("charts").appendChild(box);
  const series = [{label: "t [s]"}];
  channel.numeric.forEach((f, i) => series.push({
    label: f.unit ? `${f.name} [${f.unit}]` : f.name, stroke: COLORS[i % COLORS.length], width: 1.5,
    points: {show: false}, spanGaps: true}));
  const width = Math.max(520, box.clientWidth - 12);
  const opts = {width, height: 220, series, legend: {show: true}, cursor: {show: false},
                scales: {x: {time: false}}, axes: [{label: "t [s]"}, {}]};
  channel.data = [[], ...channel.numeric.map(() => [])];
  channel.chart = new uPlot(opts, channel.data, box);
}

function showTexts(channel, message) {
  let el = document.getElementById("text-" + channel.id);
  if (!el) {
    el = document.createElement("div");
    el.id = "text-" + channel.id;
    document.getElementById("texts").appendChild(el);
  }
  el.textContent = channel.topic + ": " + channel.text.map((n) => `${n} = ${message[n]}`).join(", ");
  if (channel.topic.startsWith("/supervisor")) {
    const state = String(message.state ?? message[channel.text[0]] ?? "");
    const badge = document.getElementById("supervisor");
    badge.textContent = "supervisor: " + state;
    badge.dataset.state = state;
    badge.className = /fault|error|stop/i.test(state) ? "fault"
                    : /run|ok|track|ready|enabled/i.test(state) ? "ok" : "warn";
  }
}

function onMessageData(subscription, payload) {
  const channel = channels.get(subscriptions.get(subscription));
  if (!channel) return;
  const message = JSON.parse(payload);
  if (channel.topic === "/run/progress") {
    document.getElementById("progress").value = message.fraction;
  }
  if (channel.text.length) showTexts(channel, message);
  if (!channel.chart) return;
  const t = message.t;
  channel.data[0].push(t);
  channel.numeric.forEach((f, i) => channel.data[i + 1].push(message[f.name] ?? null));
  const x = channel.data[0];
  let drop = 0;
  while (drop < x.length && (x.length - drop > MAX_POINTS || x[drop] < t - WINDOW_S)) drop++;
  if (drop) channel.data.forEach((column) => column.splice(0, drop));
  dirty = true;
}

function redraw() {
  if (dirty) {
    dirty = false;
    for (const channel of channels.values()) if (channel.chart) channel.chart.setData(channel.data);
  }
  requestAnimationFrame(redraw);
}

function showParameters(parameters) {
  const rows = document.getElementById("parameter-rows");
  for (const p of parameters) {
    let row = document.getElementById("p-" + p.name);
    const info = parameterInfo.get(p.name) || {};
    if (!row) {
      row = document.createElement("tr");
      row.id = "p-" + p.name;
      row.innerHTML = "<td></td><td></td><td></td><td></td><td></td>";
      row.children[0].textContent = p.name;
      row.children[2].textContent = info.unit || "";
      row.children[3].textContent = info.min !== undefined ? `[${info.min}, ${info.max}]` : "";
      if (info.settable) {
        const input = document.createElement("input");
        input.size = 8;
        input.addEventListener("change", () => {
          ws.send(JSON.stringify({op: "setParameters", id: "page",
                                  parameters: [{name: p.name, value: Number(input.value), type: "float64"}]}));
        });
        row.children[4].appendChild(input);
      }
      rows.appendChild(row);
    }
    row.children[1].textContent = String(p.value);
  }
}

function onText(message) {
  switch (message.op) {
    case "serverInfo": {
      document.getElementById("connection").textContent = "connected to " + message.name;
      if (message.metadata && message.metadata.parameters) {
        for (const p of JSON.parse(message.metadata.parameters)) parameterInfo.set(p.name, p);
      }
      if (message.capabilities.includes("parameters")) {
        ws.send(JSON.stringify({op: "getParameters", parameterNames: [], id: "page"}));
        ws.send(JSON.stringify({op: "subscribeParameterUpdates", parameterNames: []}));
      }
      break;
    }
    case "advertise": {
      const subs = [];
      for (const c of message.channels) {
        const {numeric, text} = fieldsOf(c.schema);
        const channel = {id: c.id, topic: c.topic, numeric, text};
        channels.set(c.id, channel);
        if (numeric.length && c.topic !== "/run/progress") makeChart(channel);
        const id = nextSubscription++;
        subscriptions.set(id, c.id);
        subs.push({id, channelId: c.id});
      }
      if (subs.length) ws.send(JSON.stringify({op: "subscribe", subscriptions: subs}));
      break;
    }
    case "unadvertise":
      for (const id of message.channelIds) channels.delete(id);
      break;
    case "parameterValues":
      showParameters(message.parameters);
      break;
    case "status":
      statusLine(message.message);
      break;
  }
}

function connect() {
  const url = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/";
  ws = new WebSocket(url, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => { document.getElementById("connection").textContent = "connected"; };
  ws.onclose = () => { document.getElementById("connection").textContent = "disconnected (the run ended?)"; };
  ws.onmessage = (event) => {
    if (typeof event.data === "string") return onText(JSON.parse(event.data));
    const view = new DataView(event.data);
    const op = view.getUint8(0);
    if (op === 1) {
      const subscription = view.getUint32(1, true);
      const payload = new TextDecoder().decode(new Uint8Array(event.data, 13));
      onMessageData(subscription, payload);
    } else if (op === 2) {
      const ns = view.getBigUint64(1, true);
      document.getElementById("time").textContent = "t = " + (Number(ns) / 1e9).toFixed(2) + " s";
    }
  };
}

connect();
requestAnimationFrame(redraw);
