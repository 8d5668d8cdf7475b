// The live page in headless Chromium (Debian's, driven by playwright-core) during a run of
// tests/live/live_loop: the page connects to the same port with the Foxglove protocol, and a
// screenshot taken during the run must show every plot drawn (coloured line pixels inside each
// chart) and the supervisor's state (its badge says "running", in green). The screenshot is kept
// in the build directory (live_page.png); with FORCESYNC_UPDATE_DOCS=1 it is copied to
// docs/images/live_page.png, the picture in docs/live.md.
// A gain set from the page's parameter table must then reach the run (the table shows it).
// No network: the page's scripts come from the server (uPlot from npm, installed by the build).
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");
const assert = require("assert");
const { chromium } = require("playwright-core");

const program = process.env.LIVE_LOOP;
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
const screenshotPath = path.resolve("live_page.png");

function startRun() {
  const child = spawn(program, ["--live", "0", "--duration", "12", "--speed", "1",
    "--wait-clients", "1"], { stdio: ["ignore", "pipe", "inherit"] });
  let out = "";
  const exited = new Promise((resolve) => child.on("exit", (code) => resolve(code)));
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
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "live-chromium-"));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath,
    headless: true,
    viewport: { width: 1280, height: 1000 },
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  try {
    const page = context.pages()[0] || (await context.newPage());
    const requests = [];
    page.on("request", (r) => requests.push(r.url()));
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto(`http://127.0.0.1:${port}/`);
    await page.waitForFunction(() => document.querySelectorAll(".chart canvas").length >= 4,
      null, { timeout: 20000 });
    await page.waitForFunction(
      () => document.getElementById("supervisor").dataset.state === "running", null,
      { timeout: 20000 });
    // Let the plots fill a few seconds of the run.
    await page.waitForTimeout(3500);
    await page.screenshot({ path: screenshotPath, fullPage: true });
    assert.deepStrictEqual(errors, [], "errors in the page");
    for (const url of requests)
      assert(url.startsWith(`http://127.0.0.1:${port}/`) || url.startsWith(`ws://127.0.0.1:${port}/`),
        "the page asked for something off the server: " + url);

    // From the screenshot: coloured pixels (the series' strokes) inside every chart, the green
    // of the supervisor's badge. Read back through a canvas in the page (no PNG decoder needed).
    const png = fs.readFileSync(screenshotPath).toString("base64");
    const regions = await page.evaluate(() => {
      const box = (el) => { const r = el.getBoundingClientRect();
        return { x: r.x + window.scrollX, y: r.y + window.scrollY, w: r.width, h: r.height }; };
      return { charts: [...document.querySelectorAll(".chart")].map((el) => ({ topic: el.dataset.topic, ...box(el.querySelector("canvas")) })),
               badge: box(document.getElementById("supervisor")),
               badgeText: document.getElementById("supervisor").textContent };
    });
    const counts = await page.evaluate(async ({ png, regions }) => {
      const img = new Image();
      img.src = "data:image/png;base64," + png;
      await img.decode();
      const canvas = document.createElement("canvas");
      canvas.width = img.width; canvas.height = img.height;
      const g = canvas.getContext("2d");
      g.drawImage(img, 0, 0);
      const count = (r, test) => {
        const d = g.getImageData(Math.round(r.x), Math.round(r.y), Math.max(1, Math.round(r.w)),
          Math.max(1, Math.round(r.h))).data;
        let n = 0;
        for (let i = 0; i < d.length; i += 4) if (test(d[i], d[i + 1], d[i + 2])) n++;
        return n;
      };
      const coloured = (r, gr, b) => Math.max(r, gr, b) - Math.min(r, gr, b) > 60;
      const green = (r, gr, b) => gr > 100 && r < 60 && b < 90;
      return { charts: regions.charts.map((c) => ({ topic: c.topic, n: count(c, coloured) })),
               badge: count(regions.badge, green) };
    }, { png, regions });
    for (const c of counts.charts)
      assert(c.n > 150, `the plot of ${c.topic} is not drawn (${c.n} coloured pixels)`);
    for (const topic of ["/trajectory/position", "/trajectory/command", "/monitor/lyapunov"])
      assert(counts.charts.some((c) => c.topic === topic), `no plot of ${topic}`);
    assert(/running/.test(regions.badgeText), "supervisor state not shown: " + regions.badgeText);
    assert(counts.badge > 200, `the supervisor's badge is not green (${counts.badge} pixels)`);
    if (process.env.FORCESYNC_UPDATE_DOCS === "1") {
      const docs = path.join(process.env.FORCESYNC_SOURCE_DIR, "docs", "images", "live_page.png");
      fs.copyFileSync(screenshotPath, docs);
      console.log("live_page_chromium: screenshot copied to " + docs);
    }
    // The parameters table: listed with units, and a value set from the page reaches the run
    // (the table follows the subscribed value through its 0.1 s ramp to the new value).
    const row = page.locator('[id="p-gain.k"]');
    assert.strictEqual(await row.locator("td").nth(2).textContent(), "(unit of y)/(unit of u)");
    await row.locator("input").fill("5");
    await row.locator("input").press("Enter");
    await page.waitForFunction(
      () => document.getElementById("p-gain.k").children[1].textContent === "5", null,
      { timeout: 10000 });
    console.log("live_page_chromium: " + counts.charts.map((c) => `${c.topic} ${c.n}px`).join(", ") +
      `; badge ${counts.badge}px (${screenshotPath})`);
  } finally {
    await context.close();
    run.child.kill("SIGTERM");
    await run.exited;
    fs.rmSync(userDataDir, { recursive: true, force: true });
  }
  console.log("1 passed, 0 failed");
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
