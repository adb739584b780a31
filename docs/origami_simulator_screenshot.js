// Open a FOLD file in Origami Simulator through its own file input, run its simulation at given fold
// percentages and save a PNG screenshot after each; print what the app did as JSON.
// Not part of the test suite: it needs the app's source served locally, Chromium and npm's playwright-core.
//
//   python -m http.server 8000 --bind 127.0.0.1        (in a checkout of the app's public source)
//   NODE_PATH=DIR/node_modules node docs/origami_simulator_screenshot.js http://127.0.0.1:8000/ \
//       folded/sL+1_dL-1_sR+1_dR+1/origami_simulator.fold docs/figures/origami_simulator 100 60 0
//
// writes docs/figures/origami_simulator_100.png, _60.png, _0.png. CHROMIUM overrides /usr/bin/chromium;
// STEPS (default 2000) is how many solver steps the app takes at each fold percentage (its own
// dynamic solver, stepped with the animation paused so that a slow software renderer cannot skip any).
// LOAD_SECONDS (default 300) is how long to wait for the app to build the model before giving up
// (then OUT_PREFIX_failed.png shows what the app shows). Requests to any host but the local server are
// refused (the page would fetch an analytics script).
"use strict";
const fs = require("fs");
const os = require("os");
const path = require("path");
const { chromium } = require("playwright-core");

const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync"];

async function main() {
  const [app, file, prefix, ...percents] = process.argv.slice(2);
  if (!app || !file || !prefix) {
    console.error("usage: node origami_simulator_screenshot.js APP_URL FILE.fold OUT_PREFIX [PERCENT ...]");
    process.exit(2);
  }
  const steps = Number(process.env.STEPS || 2000);
  const fold = JSON.parse(fs.readFileSync(file, "utf8"));
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "origami-simulator-profile-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium", headless: true, args: FLAGS,
    viewport: { width: 1280, height: 800 } });
  const local = new URL(app).host;
  await context.route("**/*", (route) => (new URL(route.request().url()).host === local
    ? route.continue() : route.abort()));
  const page = context.pages()[0] || await context.newPage();
  const errors = [];  // exceptions thrown in the page (a loader failure lands here)
  const missing = [];  // files the app asked for that the server does not have (demo assets)
  page.on("pageerror", (error) => errors.push(String(error.stack || error.message || error).split("\n")[0]));
  page.on("response", (response) => { if (response.status() >= 400) missing.push(response.url()); });
  await page.goto(app, { waitUntil: "load" });
  await page.waitForFunction(() => window.globals && globals.model && globals.model.getNodes().length > 0,
    null, { timeout: 120000 });  // the demo model it opens with
  await page.evaluate(() => globals.model.pause());  // from here on the solver steps only when told
  const loadStart = Date.now();
  await page.setInputFiles("#fileSelector", file);
  const expected = fold.vertices_coords.length;
  let loaded = true;
  try {
    await page.waitForFunction((n) => globals.model.getNodes().length === n && !globals.needsSync,
      expected, { timeout: 1000 * Number(process.env.LOAD_SECONDS || 300) });
  } catch (error) {
    loaded = false;
  }
  const report = {
    file, vertices: expected, loaded, load_seconds: (Date.now() - loadStart) / 1000, errors, missing,
    app: await page.evaluate(() => ({
      nodes: globals.model.getNodes().length, edges: globals.model.getEdges().length,
      faces: globals.model.getFaces().length, creases: globals.model.getCreases().length,
      fold_creases: globals.model.getCreases().filter((c) => c.type === 1).length,
      counts: Object.fromEntries(["numMtns", "numValleys", "numFacets", "numBoundary", "numPassive"].map(
        (id) => [id, $("#" + id).text()])),
      warning: $("#warningMessage").text(),
      crease_stiffness: globals.creaseStiffness, facet_stiffness: globals.panelStiffness,
      default_fold_percent: globals.creasePercent * 100,
    })),
    runs: [],
  };
  for (const percent of (loaded ? percents : [])) {
    // the app's own fold percent box (#currentFoldPercent, in its animation setup; its change handler sets
    // the solver's target, every fold percent slider and the label under the model)
    await page.evaluate((p) => $("#currentFoldPercent").val(p).change(), Number(percent));
    const started = Date.now();
    const samples = [];
    for (const target of [steps / 2, steps]) {
      await page.evaluate(async (n) => {
        for (let done = 0; done < n; done += 100) {
          globals.model.step(Math.min(100, n - done));
          await new Promise((resolve) => setTimeout(resolve, 0));  // let the page draw
        }
      }, target - (samples.length ? steps / 2 : 0));
      samples.push({ steps: target, ...await page.evaluate(measure) });
    }
    const png = `${prefix}_${percent}.png`;
    await page.waitForTimeout(2000);
    await page.screenshot({ path: png, timeout: 300000 });
    report.runs.push({ fold_percent: Number(percent), png, seconds: (Date.now() - started) / 1000, samples });
  }
  if (!loaded) await page.screenshot({ path: `${prefix}_failed.png`, timeout: 300000 });
  await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
  console.log(JSON.stringify(report, null, 1));
}

function measure() {
  // displacement of every node from the loaded form, in units of the model's bounding radius (the app
  // scales the model to radius 1), and the app's own "average vertex error" (its mean beam strain, %)
  const nodes = globals.model.getNodes();
  const positions = globals.model.getPositionsArray();
  let largest = 0;
  let sum = 0;
  for (let i = 0; i < nodes.length; i++) {
    const o = nodes[i].getOriginalPosition();
    const d = Math.hypot(positions[3 * i] - o.x, positions[3 * i + 1] - o.y, positions[3 * i + 2] - o.z);
    largest = Math.max(largest, d);
    sum += d;
  }
  return { max_displacement: largest, mean_displacement: sum / nodes.length,
    average_vertex_error: $("#globalError").text() };
}

main().catch((error) => { console.error(error); process.exit(1); });
