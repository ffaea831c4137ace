// End-to-end test of the browser build: the page served on 127.0.0.1, opened in headless
// Chromium (Debian's /usr/bin/chromium, driven by playwright-core; no browser is downloaded)
// once on WebGL2 (SwiftShader) and once on WebGPU (SwiftShader Vulkan).
//
// Usage: node web/e2e.mjs BASE_URL OUT_DIR   (web/e2e.sh builds, serves and calls this)
//
// Each run: first a load with the request for the bone meshes (pkg/bones.slbm) blocked, as the
// page was before it fetched them: procedural bones, a warning, no error page, and its first
// solved frame timed. Then a normal load: waits for the first solved frame
// (window.shoulderlab_state, published by src/web.rs), checks the backend, that bones.slbm was
// fetched beside the module and the view switched to the anatomical bones without a new solve,
// then the pixels of a screenshot (not blank; bone colours and viridis muscle colours in the 3D
// view, the plots drawn); changes ϑ through the URL fragment and checks that
// the displayed forces changed; reloads without the fragment and finds the scenario in local
// storage; refuses a bad link; feeds a malformed TRC and a malformed C3D to the page's file
// input and finds the error in the app with nothing crashed; opens a valid TRC through File ▸
// Open motion file… and finds it solved; downloads the tables and a PNG of the view and checks
// them; turns View ▸ Anatomical bones off and on again. On WebGPU, drags the θ slider for 2 s
// (twice with solving switched off, ?solve=off, and twice with it on): at least 5 results
// shown during the drag, the final one equal to a fresh load of its link, and the page's
// longest main-thread task (Chromium's trace) measured against the drag without solves. No console
// error, page error or request off 127.0.0.1 is allowed. Writes screenshots and results.json
// (timings, the module's size and gzipped size) to OUT_DIR, and ends with "N passed, N failed".

import { chromium } from "playwright-core";
import { readFileSync, writeFileSync, mkdirSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { inflateSync } from "node:zlib";
import { spawnSync } from "node:child_process";

const here = dirname(fileURLToPath(import.meta.url));
const [base, outDir] = process.argv.slice(2);
if (!base || !outDir) {
  console.error("usage: node web/e2e.mjs BASE_URL OUT_DIR");
  process.exit(2);
}
mkdirSync(outDir, { recursive: true });

// ---- colours (src/scene/mod.rs BONE, src/scene/colormap.rs VIRIDIS) ----
const BONE = [0.89, 0.86, 0.78];
const VIRIDIS = [
  [0x44, 0x01, 0x54], [0x48, 0x28, 0x78], [0x3e, 0x4a, 0x89], [0x31, 0x68, 0x8e],
  [0x26, 0x82, 0x8e], [0x1f, 0x9e, 0x89], [0x35, 0xb7, 0x79], [0x6d, 0xcd, 0x59],
  [0xb4, 0xde, 0x2c], [0xfd, 0xe7, 0x25],
].map((c) => c.map((v) => v / 255));
const toLinear = (c) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
const lin = (rgb) => rgb.map(toLinear);
const norm = (v) => {
  const n = Math.hypot(...v);
  return n > 0 ? v.map((x) => x / n) : v;
};
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const BONE_DIR = norm(lin(BONE));
// viridis sampled finely (interpolated in sRGB as the app does), as linear directions.
const VIRIDIS_DIRS = [];
for (let i = 0; i <= 90; i++) {
  const x = (i / 90) * 9;
  const k = Math.min(Math.floor(x), 8);
  const f = x - k;
  const c = [0, 1, 2].map((j) => VIRIDIS[k][j] * (1 - f) + VIRIDIS[k + 1][j] * f);
  VIRIDIS_DIRS.push(norm(lin(c)));
}

// ---- a small PNG decoder (8-bit RGB/RGBA, not interlaced: what Chromium writes) ----
function decodePng(buf) {
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error("not a PNG");
  let pos = 8;
  let width, height, colourType;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString("ascii", pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === "IHDR") {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) throw new Error("PNG is not 8-bit non-interlaced");
      colourType = data[9];
    } else if (type === "IDAT") idat.push(data);
    else if (type === "IEND") break;
    pos += 12 + len;
  }
  const bpp = { 2: 3, 6: 4 }[colourType];
  if (!bpp) throw new Error(`PNG colour type ${colourType} not handled`);
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const out = Buffer.alloc(width * height * 4);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let i = 0; i < stride; i++) {
      const a = i >= bpp ? line[i - bpp] : 0;
      const b = prev[i];
      const c = i >= bpp ? prev[i - bpp] : 0;
      let p;
      switch (filter) {
        case 0: p = 0; break;
        case 1: p = a; break;
        case 2: p = b; break;
        case 3: p = (a + b) >> 1; break;
        case 4: {
          const pa = Math.abs(b - c), pb = Math.abs(a - c), pc = Math.abs(a + b - 2 * c);
          p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default: throw new Error(`PNG filter ${filter}`);
      }
      line[i] = (line[i] + p) & 0xff;
    }
    for (let x = 0; x < width; x++) {
      out[(y * width + x) * 4] = line[x * bpp];
      out[(y * width + x) * 4 + 1] = line[x * bpp + 1];
      out[(y * width + x) * 4 + 2] = line[x * bpp + 2];
      out[(y * width + x) * 4 + 3] = bpp === 4 ? line[x * bpp + 3] : 255;
    }
    prev = line;
  }
  return { width, height, pixels: out };
}

// Pixel statistics of a region: distinct colours, bone-coloured and viridis-coloured pixels.
function analyse(img, [x0, y0, x1, y1], exclude = []) {
  const colours = new Set();
  let bone = 0;
  let viridis = 0;
  const bins = new Set();
  for (let y = Math.max(0, Math.floor(y0)); y < Math.min(img.height, Math.ceil(y1)); y++) {
    for (let x = Math.max(0, Math.floor(x0)); x < Math.min(img.width, Math.ceil(x1)); x++) {
      if (exclude.some(([a, b, c, d]) => x >= a && x < c && y >= b && y < d)) continue;
      const i = (y * img.width + x) * 4;
      const rgb = [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]];
      colours.add((rgb[0] << 16) | (rgb[1] << 8) | rgb[2]);
      const l = lin(rgb.map((v) => v / 255));
      const mag = Math.hypot(...l);
      if (mag < 0.02) continue;
      const d = l.map((v) => v / mag);
      const max = Math.max(...rgb), min = Math.min(...rgb);
      // Shading scales a surface's linear colour, so compare directions.
      if (dot(d, BONE_DIR) > 0.9995 && max > 60) bone++;
      // Lit muscles (key, fill and rim lights, a sky/ground ambient and a depth cue) keep their
      // map colour's hue but not its exact direction: match within ~8° of the map.
      if (max > 0 && (max - min) / max > 0.3) {
        let best = -1, at = 0;
        VIRIDIS_DIRS.forEach((v, k) => {
          const c = dot(d, v);
          if (c > best) { best = c; at = k; }
        });
        if (best > 0.99) {
          viridis++;
          bins.add(Math.floor(at / 10));
        }
      }
    }
  }
  return { colours: colours.size, bone, viridis, viridisBins: [...bins].sort((a, b) => a - b) };
}

// ---- the test ----
let passed = 0;
let failed = 0;
const failures = [];
function check(what, ok, detail = "") {
  if (ok) {
    passed++;
    console.log(`ok   ${what}${detail ? ` (${detail})` : ""}`);
  } else {
    failed++;
    failures.push(what);
    console.log(`FAIL ${what}${detail ? ` (${detail})` : ""}`);
  }
  return ok;
}

const common = [
  "--no-sandbox",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
];
const modes = [
  { name: "webgl2", backend: "WebGL2", args: [...common, "--disable-gpu"] },
  {
    name: "webgpu",
    backend: "WebGPU",
    args: [
      ...common,
      "--enable-unsafe-webgpu",
      "--enable-features=Vulkan",
      "--use-vulkan=swiftshader",
      "--use-angle=swiftshader",
    ],
  },
];
const only = process.env.E2E_MODES ? process.env.E2E_MODES.split(",") : null;
const results = { base, modes: {} };
const state = (page) => page.evaluate(() => window.shoulderlab_state ?? null);
const frames = (page, n = 3) =>
  page.evaluate(
    (n) =>
      new Promise((resolve) => {
        const step = (k) => (k === 0 ? resolve() : requestAnimationFrame(() => step(k - 1)));
        step(n);
      }),
    n,
  );
// Wait until the app has shown more than `after` solves (or an error, when `orError`).
async function waitSolved(page, after, timeout, extra = "true") {
  await page.waitForFunction(
    ([n, extra]) => {
      const s = window.shoulderlab_state;
      // eslint-disable-next-line no-new-func
      if (s && s.solved > n && !s.solving && new Function("s", `return ${extra}`)(s)) {
        window.__solved_at = performance.now();
        return true;
      }
      return false;
    },
    [after, extra],
    { timeout, polling: "raf" },
  );
  return state(page);
}

// A click as egui sees one on slow (software) frames: hover first, then press and release
// together (egui's menus open on the press, so a release in a later frame closes them again).
async function clickAt(page, x, y) {
  await page.mouse.move(x, y);
  await frames(page, 2);
  await page.mouse.click(x, y);
  await frames(page, 3);
}
// The File menu's rows (y, in CSS pixels at the page's 1400×850 and egui's default scale; read
// off the screenshot of the open menu): open a motion or scenario file, open a measured joint
// force, back to the synthesized reach, then below the separator the tables' download, the
// scenario's download, the image size and the PNG's download. While a measured force is shown,
// "Hide the measured joint force" takes Back's row and pushes the rest one row down.
const FILE_MENU = { open: 39, measured: 62, back: 85, csv: 117, scenario: 140, size: 163, png: 186 };
// Open the File menu and wait until it is drawn.
// View ▸ "Anatomical bones (DAS4 meshes)" in the open View menu.
const VIEW_ANATOMICAL = [120, 209];
async function fileMenu(page) {
  await clickAt(page, 19, 12);
  await page.waitForTimeout(300);
  await frames(page, 3);
}

const scenario = "subject=male-mean&az=0&el=35&dist=85&load=25&theta=1";

// A page in a fresh profile, with the scenario's link opened; with `block`, the request for
// bones.slbm is aborted (the browser then logs "Failed to load resource" for it itself, which
// is expected); with `noWorker`, pkg/solver-worker.js answers 404, as from a static host that
// was not given it (the browser logs that failure itself, expected too). `close(what)` checks
// that no other console or page error and no request off 127.0.0.1 happened, and closes it.
async function openPage(mode, { block, noWorker = false }) {
  const profile = mkdtempSync(join(tmpdir(), `shoulderlab-e2e-${mode.name}-${block ? "blocked" : "timing"}-`));
  const context = await launch(profile, mode);
  const errors = [];
  const blockedLogged = [];
  const warnings = [];
  const offsite = [];
  let asked = 0;
  const page = context.pages()[0] ?? (await context.newPage());
  page.on("console", (m) => {
    if (m.type() === "error" && block && (isBonesUrl(m.location().url ?? "") || m.text().includes("bones.slbm"))) {
      blockedLogged.push(m.text());
    } else if (m.type() === "error" && noWorker && (isWorkerUrl(m.location().url ?? "") || /404/.test(m.text()))) {
      blockedLogged.push(m.text());
    } else if (m.type() === "error") errors.push(`console: ${m.text()}`);
    if (m.type() === "warning") warnings.push(m.text());
  });
  page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
  page.on("crash", () => errors.push("the page crashed"));
  await localOnly(context, offsite);
  if (block) {
    await page.route((u) => isBonesUrl(u.href), (route) => {
      asked++;
      return route.abort();
    });
  }
  if (noWorker) {
    await page.route((u) => isWorkerUrl(u.href), (route) => {
      asked++;
      return route.fulfill({ status: 404, contentType: "text/plain", body: "not found" });
    });
  }
  await page.goto(`${base}#${scenario}`);
  return {
    page,
    warnings,
    asked: () => asked,
    async close(what) {
      check(`${what}: no console or page errors${block || noWorker ? " but the blocked request's" : ""}`, errors.length === 0,
        [...errors.slice(0, 5), ...blockedLogged.slice(0, 1).map((t) => `(expected: ${t})`)].join(" | "));
      check(`${what}: no requests off 127.0.0.1`, offsite.length === 0, offsite.slice(0, 3).join(" "));
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}
// Further loads for the timing of the first solved frame, alternating (fetched, blocked), each
// in a fresh profile as the two above, so that neither kind always comes first.
const TIMING_PAIRS = Number(process.env.E2E_TIMING_PAIRS ?? 2);
const median = (xs) => {
  const v = xs.filter((x) => typeof x === "number").sort((a, b) => a - b);
  return v.length === 0 ? undefined : v.length % 2 ? v[(v.length - 1) / 2] : (v[v.length / 2 - 1] + v[v.length / 2]) / 2;
};
// The bone meshes, fetched beside the module (web/build.sh copies them into pkg/).
const bonesUrl = new URL("pkg/bones.slbm", base).href;
const bonesBytes = readFileSync(join(here, "..", "assets", "model", "bones.slbm")).length;
const isBonesUrl = (u) => u.split(/[?#]/)[0].endsWith("/bones.slbm");
const isWorkerUrl = (u) => u.split(/[?#]/)[0].endsWith("/solver-worker.js");
const launch = (profile, mode) =>
  chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium",
    headless: true,
    args: mode.args,
    viewport: { width: 1400, height: 850 },
    deviceScaleFactor: 1,
    acceptDownloads: true,
  });
// Only 127.0.0.1 (and data:, blob:) may be asked for; what else is asked for goes to `offsite`.
const localOnly = (context, offsite) =>
  context.route("**/*", (route) => {
    const url = new URL(route.request().url());
    if (url.hostname === "127.0.0.1" || url.protocol === "data:" || url.protocol === "blob:") {
      return route.continue();
    }
    offsite.push(url.href);
    return route.abort();
  });

// The module's size as served (web/build.sh prints it too, before and after wasm-opt): under
// 7 MB and under 2.5 MB gzipped (issue 18's goals, checked). Gzipped by web/gzip-size.sh, the one
// measure web/build.sh and docs/web.md quote (gzip -9 -n: the same bytes, the same number).
{
  const wasmUrl = new URL("pkg/shoulderlab_bg.wasm", base).href;
  try {
    const res = await fetch(wasmUrl);
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    const bytes = Buffer.from(await res.arrayBuffer());
    const gz = spawnSync("bash", [join(here, "gzip-size.sh")],
      { input: bytes, maxBuffer: 1 << 20 });
    const gzipped = gz.status === 0 ? Number(gz.stdout.toString().trim()) : null;
    results.module = { url: wasmUrl, bytes: bytes.length, gzip_bytes: gzipped };
    console.log(`module: ${wasmUrl} is ${bytes.length} bytes, ${gzipped} bytes gzipped (web/gzip-size.sh)`);
    check("the module is under 7 MB", bytes.length < 7_000_000, `${bytes.length} bytes`);
    check("the module is under 2.5 MB gzipped (web/gzip-size.sh)", gzipped !== null && gzipped < 2_500_000,
      gzipped === null
        ? `web/gzip-size.sh did not run (${gz.error ? gz.error.message : `exit ${gz.status}: ${gz.stderr}`})`
        : `${gzipped} bytes gzipped`);
  } catch (e) {
    check("the module can be fetched", false, `${wasmUrl}: ${e.message}`);
  }
}

for (const mode of modes) {
  if (only && !only.includes(mode.name)) continue;
  console.log(`--- ${mode.name} ---`);
  const r = {};
  results.modes[mode.name] = r;
  // 0. bones.slbm blocked (the page as it was before it fetched the meshes), in a fresh profile
  // as the normal load below: procedural bones, a warning, no error; its first solved frame.
  r.first_solved_page_ms_blocked = [];
  r.first_solved_page_ms_fetched = [];
  {
    const p = await openPage(mode, { block: true });
    try {
      let s = await waitSolved(p.page, 0, 240_000);
      r.first_solved_page_ms_blocked.push(s.first_solved_ms);
      r.blocked_first_solve_ms = s.solve_ms;
      check(`${mode.name}: bones.slbm blocked: first solved frame`, s.solved >= 1 && s.frames > 0,
        `solve ${s.solve_ms?.toFixed(0)} ms, shown at ${s.first_solved_ms?.toFixed(0)} ms after navigation`);
      await p.page.waitForFunction(() => window.shoulderlab_state?.status?.includes("procedural bones"), null, { timeout: 30_000 });
      await frames(p.page, 4);
      s = await state(p.page);
      const warned = p.warnings.find((w) => w.includes("bone meshes did not load") && w.includes("bones.slbm"));
      const failedPage = await p.page.evaluate(() => document.getElementById("loading")?.className === "error");
      check(`${mode.name}: bones.slbm blocked: procedural bones, a warning and its status, no error`,
        p.asked() >= 1 && s.bones === "procedural" && s.error === null && warned !== undefined && !failedPage,
        `asked ${p.asked()}×, bones ${s.bones}, status "${s.status}", warning "${warned}"`);
      const img = decodePng(await p.page.screenshot({ path: join(outDir, `${mode.name}-bones-blocked.png`) }));
      const vp = s.viewport;
      const view = analyse(img, vp, [[vp[2] - 70, vp[1], vp[2], vp[1] + 60 + 0.35 * (vp[3] - vp[1])]]);
      check(`${mode.name}: bones.slbm blocked: the view shows bones and muscles`, view.bone > 500 && view.viridis > 100,
        `${view.bone} bone px, ${view.viridis} viridis px`);
    } catch (e) {
      check(`${mode.name}: the run with bones.slbm blocked finished`, false, e.message.split("\n")[0]);
    } finally {
      await p.close(`${mode.name}: bones.slbm blocked`);
    }
  }

  // 0b. (WebGPU only: the worker is the same on both) pkg/solver-worker.js missing from the
  // host: the page solves on its own thread, says so in the console, and starts as before (it
  // waits for the worker at most a second, and a failed load ends the wait at once).
  if (mode.name === "webgpu") {
    const p = await openPage(mode, { block: false, noWorker: true });
    try {
      const s = await waitSolved(p.page, 0, 240_000);
      r.no_worker_first_solved_ms = s.first_solved_ms;
      const warned = p.warnings.find((w) => w.includes("solving on the page's thread"));
      const failedPage = await p.page.evaluate(() => document.getElementById("loading")?.className === "error");
      check(`${mode.name}: solver-worker.js missing: solved on the page's thread, with a warning, no error`,
        p.asked() >= 1 && s.solved >= 1 && s.frames > 0 && s.error === null && warned !== undefined && !failedPage,
        `asked ${p.asked()}×, shown at ${s.first_solved_ms?.toFixed(0)} ms after navigation, warning "${warned}"`);
    } catch (e) {
      check(`${mode.name}: the run with solver-worker.js missing finished`, false, e.message.split("\n")[0]);
    } finally {
      await p.close(`${mode.name}: solver-worker.js missing`);
    }
  }

  const profile = mkdtempSync(join(tmpdir(), `shoulderlab-e2e-${mode.name}-`));
  const context = await launch(profile, mode);
  const errors = [];
  const offsite = [];
  try {
    const page = context.pages()[0] ?? (await context.newPage());
    page.on("console", (m) => {
      if (m.type() === "error") errors.push(`console: ${m.text()}`);
    });
    page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
    page.on("crash", () => errors.push("the page crashed"));
    await localOnly(context, offsite);
    const bonesAnswers = [];
    page.on("response", (a) => {
      if (isBonesUrl(a.url())) bonesAnswers.push(a);
    });
    page.on("requestfailed", (q) => {
      if (isBonesUrl(q.url())) errors.push(`request failed: ${q.url()} ${q.failure()?.errorText}`);
    });

    // 1. The first solved frame; the bone meshes arrive and are shown without a new solve.
    const t0 = Date.now();
    await page.goto(`${base}#${scenario}`);
    let s = await waitSolved(page, 0, 240_000);
    r.first_solved_wall_ms = Date.now() - t0;
    r.first_solved_page_ms = s.first_solved_ms;
    r.first_solved_page_ms_fetched.push(s.first_solved_ms);
    r.first_solve_ms = s.solve_ms;
    r.bones_when_seen_solved = s.bones;
    check(`${mode.name}: first solved frame`, s.solved >= 1 && s.frames > 0,
      `${s.frames} frames, solve ${s.solve_ms?.toFixed(0)} ms, shown at ${s.first_solved_ms?.toFixed(0)} ms after navigation` +
        ` (${r.first_solved_page_ms_blocked[0]?.toFixed(0)} ms with bones.slbm blocked)`);
    check(`${mode.name}: backend is ${mode.backend}`, s.backend === mode.backend, `got ${s.backend}`);
    check(`${mode.name}: no error shown`, s.error === null, `${s.error}`);
    const firstSolved = s.solved;
    await page.waitForFunction(() => {
      if (window.shoulderlab_state?.bones !== "anatomical") return false;
      window.__anatomical_at = performance.now();
      return true;
    }, null, { timeout: 30_000, polling: "raf" });
    r.anatomical_page_ms = await page.evaluate(() => window.__anatomical_at);
    s = await state(page);
    const answer = bonesAnswers[0];
    const body = answer ? await answer.body().catch(() => null) : null;
    check(`${mode.name}: bones.slbm is fetched beside the module`,
      bonesAnswers.length === 1 && answer.url() === bonesUrl && answer.status() === 200 && body?.length === bonesBytes,
      `${bonesAnswers.length} answer(s): ${answer?.url()} ${answer?.status()}, ${body?.length} bytes`);
    check(`${mode.name}: the view switches to the anatomical bones without a new solve`,
      s.bones === "anatomical" && s.solved === firstSolved && !s.solving && s.error === null,
      `${r.bones_when_seen_solved} when the first solve was seen, anatomical at ${r.anatomical_page_ms?.toFixed(0)} ms; ${s.solved} solve(s) shown`);
    await frames(page, 4);
    s = await state(page);
    const shot1 = await page.screenshot({ path: join(outDir, `${mode.name}-theta1.png`) });
    const img = decodePng(shot1);
    const vp = s.viewport;
    check(`${mode.name}: the 3D view has a place`, Array.isArray(vp) && vp[2] - vp[0] > 200, JSON.stringify(vp));
    const legend = [vp[2] - 70, vp[1], vp[2], vp[1] + 60 + 0.35 * (vp[3] - vp[1])];
    const view = analyse(img, vp, [legend]);
    const whole = analyse(img, [0, 0, img.width, img.height]);
    const plots = analyse(img, [vp[2] + 10, vp[1], img.width, vp[3]]);
    r.pixels = { view, plots: { colours: plots.colours }, whole: { colours: whole.colours } };
    check(`${mode.name}: the page is not blank`, whole.colours > 200, `${whole.colours} colours`);
    check(`${mode.name}: the 3D view shows bone colours`, view.bone > 500, `${view.bone} px`);
    // The anatomical bones (ribs, skull) hide more of the muscles than the procedural ones
    // (91 viridis px here, 438 with the procedural bones).
    check(`${mode.name}: the 3D view shows viridis muscle colours`, view.viridis > 50 && view.viridisBins.length >= 1,
      `${view.viridis} px, bins ${view.viridisBins}`);
    // The classifier itself: the empty corner of the view (background only) has neither.
    const corner = analyse(img, [vp[0] + 5, vp[1] + 5, vp[0] + 150, vp[1] + 250]);
    check(`${mode.name}: the view's empty corner has no bone or muscle colours`, corner.bone === 0 && corner.viridis === 0,
      `${corner.bone} bone px, ${corner.viridis} viridis px`);
    check(`${mode.name}: the plots are drawn`, plots.colours > 30, `${plots.colours} colours`);

    // 2. Another ϑ through the link: the forces shown change.
    const before = s;
    await page.evaluate(() => {
      window.__changed_at = performance.now();
      location.hash = "theta=0.6";
    });
    s = await waitSolved(page, before.solved, 120_000, "s.theta === 0.6");
    r.resolve_wall_ms = await page.evaluate(() => window.__solved_at - window.__changed_at);
    r.resolve_solve_ms = s.solve_ms;
    const changed = s.nmfp_at_cursor.some((v, k) => Math.abs(v - before.nmfp_at_cursor[k]) > 1e-6);
    check(`${mode.name}: ϑ = 0.6 from the link re-solves`, s.theta === 0.6 && s.solved === before.solved + 1,
      `re-solve ${r.resolve_solve_ms.toFixed(0)} ms in the solver, ${r.resolve_wall_ms.toFixed(0)} ms from the link to the shown frame`);
    check(`${mode.name}: the displayed forces changed`, changed && s.checksum !== before.checksum,
      `checksum ${before.checksum.toFixed(3)} → ${s.checksum.toFixed(3)}`);
    check(`${mode.name}: the link is rewritten with the scenario`, s.fragment.includes("theta=0.6") && s.fragment.includes("subject=male-mean"), s.fragment);
    await frames(page, 4);
    await page.screenshot({ path: join(outDir, `${mode.name}-theta06.png`) });

    // 2b. Posture mode through the link: one posture held still (3 frames), then back to the
    // trial (175 frames) with the same ϑ.
    {
      const n = s.solved;
      await page.evaluate(() => { location.hash = "theta=0.6&mode=posture&plane=90&elev=60&rot=0&elbow=30&forearm=0&torso=0"; });
      s = await waitSolved(page, n, 120_000, "s.mode === 'posture'");
      check(`${mode.name}: posture mode from the link holds one posture`,
        s.mode === "posture" && s.frames === 3 && s.theta === 0.6 && s.fragment.includes("mode=posture"),
        `${s.frames} frames, link ${s.fragment}`);
      await frames(page, 4);
      await page.screenshot({ path: join(outDir, `${mode.name}-posture.png`) });
      const m = s.solved;
      await page.evaluate(() => { location.hash = "theta=0.6"; });
      s = await waitSolved(page, m, 120_000, "s.mode === 'trial'");
      check(`${mode.name}: a link without the mode is the trial again`, s.mode === "trial" && s.frames === 175,
        `${s.frames} frames`);
    }

    // 3. Local storage: the scenario comes back without the link.
    await page.waitForTimeout(2500);
    await page.mouse.move(700, 400); // a frame, in which eframe auto-saves
    await frames(page, 3);
    await page.mouse.move(710, 410);
    await frames(page, 3);
    await page.evaluate(() => history.replaceState(null, "", location.pathname));
    await page.reload();
    s = await waitSolved(page, 0, 240_000);
    check(`${mode.name}: settings come back from local storage`, s.theta === 0.6, `ϑ = ${s.theta}, link ${s.fragment}`);

    // A bad link is refused with what is wrong; the scenario stays.
    await page.evaluate(() => { location.hash = "theta=7"; });
    await page.waitForFunction(() => window.shoulderlab_state?.error?.startsWith("link:"), null, { timeout: 30_000 });
    s = await state(page);
    check(`${mode.name}: a bad link shows its error and keeps the scenario`,
      s.error.includes("theta = 7 is outside 0.4 to 1") && s.theta === 0.6, s.error);

    // 4. Malformed motion files: the error shows in the app, nothing crashes.
    const solvedBefore = s.solved;
    await page.setInputFiles("#motion-file", {
      name: "broken.trc",
      mimeType: "text/plain",
      buffer: Buffer.from("PathFileType\t4\t(X/Y/Z)\tbroken.trc\nthis is not a TRC header\n"),
    });
    await page.waitForFunction(() => window.shoulderlab_state?.error?.includes("broken.trc"), null, { timeout: 30_000 });
    s = await state(page);
    check(`${mode.name}: a malformed TRC is refused with its name`, s.error.startsWith("cannot open the motion file") && s.file === null, s.error);
    await frames(page, 3);
    await page.screenshot({ path: join(outDir, `${mode.name}-malformed.png`) });
    await page.setInputFiles("#motion-file", {
      name: "broken.c3d",
      mimeType: "application/octet-stream",
      buffer: readFileSync(join(here, "..", "tests", "data", "motion", "fuzz_c3dio_oom2.c3d")),
    });
    await page.waitForFunction(() => window.shoulderlab_state?.error?.includes("broken.c3d"), null, { timeout: 30_000 });
    s = await state(page);
    check(`${mode.name}: a malformed C3D is refused with its name`, s.error.includes("broken.c3d") && s.solved === solvedBefore, s.error);

    // 5. File ▸ Open motion file… opens the browser's picker; a valid TRC from it solves.
    // (Menu positions: egui's layout at this window size, fonts and scale.)
    const trc = "reach_az45_el20_d70.trc";
    await fileMenu(page);
    const [chooser] = await Promise.all([
      page.waitForEvent("filechooser", { timeout: 10_000 }),
      clickAt(page, 72, FILE_MENU.open), // Open motion or scenario file…
    ]);
    await chooser.setFiles(join(here, "e2e", trc));
    s = await waitSolved(page, solvedBefore, 120_000, `s.file === "${trc}"`);
    check(`${mode.name}: a TRC from the file picker is solved`, s.error === null && s.frames === 175, `${s.frames} frames, ${s.error}`);
    await frames(page, 3);
    await page.screenshot({ path: join(outDir, `${mode.name}-trc.png`) });

    // 5b. File ▸ Open a measured joint force… opens the same picker; the file it gives is read
    // as the implant's force and drawn on the contact plot (not opened as a motion).
    await fileMenu(page);
    const [forceChooser] = await Promise.all([
      page.waitForEvent("filechooser", { timeout: 10_000 }),
      clickAt(page, 90, FILE_MENU.measured), // Open a measured joint force…
    ]);
    let forceCsv = "time_s,fx_n,fy_n,fz_n\n";
    for (let k = 0; k <= 70; k++) forceCsv += `${(k / 10).toFixed(1)},${300 + 2 * k},100,-50\n`;
    await forceChooser.setFiles({ name: "implant.csv", mimeType: "text/csv", buffer: Buffer.from(forceCsv) });
    await page.waitForFunction(() => window.shoulderlab_state?.status?.startsWith("the measured GH force of implant.csv"),
      null, { timeout: 30_000 }).catch(() => {});
    s = await state(page);
    check(`${mode.name}: a measured joint force from the file picker is drawn, the trial kept`,
      s.status.startsWith("the measured GH force of implant.csv") && s.error === null && s.file === trc,
      `status "${s.status}", error ${s.error}, file ${s.file}`);
    await frames(page, 3);
    await page.screenshot({ path: join(outDir, `${mode.name}-measured-force.png`) });
    // File ▸ Hide the measured joint force (the row below "Open a measured joint force…" while
    // one is shown): the menu's rows are then as before for the downloads below.
    await fileMenu(page);
    await page.screenshot({ path: join(outDir, `${mode.name}-file-menu-measured.png`) });
    await clickAt(page, 90, FILE_MENU.back); // Hide the measured joint force (in Back's row)
    await frames(page, 3);

    // 6. Exports arrive as downloads: the tables of the trial shown, and a PNG of the view.
    const downloads = [];
    page.on("download", (d) => downloads.push(d));
    await fileMenu(page);
    await clickAt(page, 100, FILE_MENU.csv); // Download CSV, JSON and STO
    await page.waitForFunction(() => window.shoulderlab_state?.status?.startsWith("downloaded"), null, { timeout: 10_000 });
    for (let k = 0; k < 50 && downloads.length < 3; k++) await page.waitForTimeout(100);
    const got = {};
    for (const d of downloads.splice(0)) got[d.suggestedFilename()] = readFileSync(await d.path());
    const csv = got["shoulderlab_frames.csv"]?.toString() ?? "";
    const json = got["shoulderlab_summary.json"] ? JSON.parse(got["shoulderlab_summary.json"]) : null;
    check(`${mode.name}: CSV, JSON and STO download`,
      csv.trim().split("\n").length === 176 && json?.scenario?.file === trc && "shoulderlab_forces.sto" in got,
      `${Object.keys(got).join(", ")}; CSV ${csv.trim().split("\n").length} lines`);
    await fileMenu(page);
    const [png] = await Promise.all([
      page.waitForEvent("download", { timeout: 60_000 }),
      clickAt(page, 94, FILE_MENU.png), // Download PNG of the view
    ]);
    await png.saveAs(join(outDir, `${mode.name}-download.png`));
    const exported = decodePng(readFileSync(await png.path()));
    const exportedView = analyse(exported, [0, 0, exported.width, exported.height]);
    check(`${mode.name}: the PNG download is the view`,
      png.suggestedFilename() === "shoulderlab_view.png" && exported.width === 1920 && exported.height === 1080 &&
        exportedView.bone > 1000 && exportedView.viridis > 100,
      `${exported.width}×${exported.height}, ${exportedView.bone} bone px, ${exportedView.viridis} viridis px`);

    // 7. View ▸ Anatomical bones off and on again (menu positions as for the File menu). The
    // View menu stays open while its checkboxes are used: it is opened once, the box clicked
    // twice, and the menu closed with Escape.
    await clickAt(page, 56, 12); // View
    await page.waitForTimeout(300);
    await frames(page, 3);
    await page.screenshot({ path: join(outDir, `${mode.name}-view-menu.png`) });
    const toggleAnatomical = async () => {
      await clickAt(page, VIEW_ANATOMICAL[0], VIEW_ANATOMICAL[1]);
      await frames(page, 3);
      return (await state(page)).bones;
    };
    const off = await toggleAnatomical();
    const on = await toggleAnatomical();
    await page.keyboard.press("Escape");
    await frames(page, 3);
    check(`${mode.name}: View ▸ Anatomical bones turns them off and on`, off === "procedural" && on === "anatomical",
      `off: ${off}, on: ${on}`);

    check(`${mode.name}: the page is alive`, (await page.evaluate(() => 1 + 1)) === 2);
  } catch (e) {
    check(`${mode.name}: the run finished`, false, e.message.split("\n")[0]);
    for (const p of context.pages()) {
      await p.screenshot({ path: join(outDir, `${mode.name}-failure.png`) }).catch(() => {});
    }
  } finally {
    check(`${mode.name}: no console or page errors`, errors.length === 0, errors.slice(0, 5).join(" | "));
    check(`${mode.name}: no requests off 127.0.0.1`, offsite.length === 0, offsite.slice(0, 3).join(" "));
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  }

  // 8. More first solved frames, fetched and blocked in turn.
  for (let k = 0; k < TIMING_PAIRS; k++) {
    for (const block of [false, true]) {
      const what = `${mode.name}: timing load ${2 * k + (block ? 2 : 1)} (bones.slbm ${block ? "blocked" : "fetched"})`;
      const p = await openPage(mode, { block });
      try {
        const s = await waitSolved(p.page, 0, 240_000);
        (block ? r.first_solved_page_ms_blocked : r.first_solved_page_ms_fetched).push(s.first_solved_ms);
        check(`${what}: first solved frame`, s.solved >= 1 && s.frames === 175 && s.error === null,
          `shown at ${s.first_solved_ms?.toFixed(0)} ms after navigation`);
      } catch (e) {
        check(`${what}: finished`, false, e.message.split("\n")[0]);
      } finally {
        await p.close(what);
      }
    }
  }
  r.first_solved_page_ms_fetched_median = median(r.first_solved_page_ms_fetched);
  r.first_solved_page_ms_blocked_median = median(r.first_solved_page_ms_blocked);
}

// ---- a ϑ drag of 2 s on WebGPU: the solves run in the page's Web Worker, so the page's own
// tasks are no longer than with solving switched off (?solve=off) plus 20 ms, the curves follow
// the slider (intermediate results shown while it moves), and the final result is that of a
// fresh load of the same link ----
const DRAG_STEPS = 20;
const DRAG_STEP_MS = 100;
const DRAG_REPEATS = 2;
// The page's main-thread tasks while `during` runs, from Chromium's trace (category
// "toplevel": every task the renderer's main thread runs, with its duration; the
// PerformanceObserver "longtask" entries only show tasks of 50 ms or more, so a drag without
// any says only "under 50 ms"). Returns the durations [ms] of the tasks of the page's main
// thread (the CrRendererMain thread that ran the most), and the "longtask" entries.
async function mainThreadTasks(page, during) {
  const cdp = await page.context().newCDPSession(page);
  const events = [];
  cdp.on("Tracing.dataCollected", (e) => events.push(...e.value));
  await page.evaluate(() => {
    window.__long = [];
    window.__longObserver = new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__long.push(e.duration);
    });
    window.__longObserver.observe({ type: "longtask" });
  });
  await cdp.send("Tracing.start", {
    traceConfig: { includedCategories: ["toplevel", "__metadata"] },
    transferMode: "ReportEvents",
  });
  const out = await during();
  const complete = new Promise((resolve) => cdp.once("Tracing.tracingComplete", resolve));
  await cdp.send("Tracing.end");
  await complete;
  await cdp.detach();
  const long = await page.evaluate(() => {
    window.__longObserver.takeRecords().forEach((e) => window.__long.push(e.duration));
    window.__longObserver.disconnect();
    return window.__long;
  });
  const mains = new Set(events.filter((e) => e.ph === "M" && e.name === "thread_name" && e.args?.name === "CrRendererMain")
    .map((e) => `${e.pid}:${e.tid}`));
  const byThread = new Map();
  for (const e of events) {
    if (e.ph !== "X" || !/RunTask$/.test(e.name) || typeof e.dur !== "number") continue;
    const key = `${e.pid}:${e.tid}`;
    if (!mains.has(key)) continue;
    if (!byThread.has(key)) byThread.set(key, []);
    byThread.get(key).push(e.dur / 1000);
  }
  let tasks = [];
  for (const t of byThread.values()) {
    if (t.reduce((a, b) => a + b, 0) > tasks.reduce((a, b) => a + b, 0)) tasks = t;
  }
  return { ...out, tasks, long };
}
// Press on the θ slider's handle (θ = 1, the rail's right end), move left in DRAG_STEPS steps
// DRAG_STEP_MS apart (the browser takes longer for each on software rendering), release: the
// longest main-thread task meanwhile, and the solves shown before the release.
async function dragTheta(page) {
  const s0 = await state(page);
  const rail = s0.theta_slider;
  if (!Array.isArray(rail)) throw new Error(`no θ slider published: ${JSON.stringify(rail)}`);
  const y = (rail[1] + rail[3]) / 2;
  const radius = (rail[3] - rail[1]) / 2;
  const x0 = rail[2] - radius;
  const x1 = rail[0] + 0.45 * (rail[2] - rail[0]);
  await page.mouse.move(x0, y);
  await frames(page, 2);
  const r = await mainThreadTasks(page, async () => {
    await page.mouse.down();
    await frames(page, 2);
    const started = Date.now();
    const solvedAtPress = (await state(page)).solved;
    for (let k = 1; k <= DRAG_STEPS; k++) {
      await page.mouse.move(x0 + ((x1 - x0) * k) / DRAG_STEPS, y);
      const due = started + k * DRAG_STEP_MS;
      await page.waitForTimeout(Math.max(0, due - Date.now()));
    }
    const during = (await state(page)).solved - solvedAtPress;
    await page.mouse.up();
    const dragMs = Date.now() - started;
    await frames(page, 3);
    return { during, dragMs, solvedAtPress };
  });
  const sorted = [...r.tasks].sort((a, b) => b - a);
  return {
    during: r.during, dragMs: r.dragMs, solvedAtPress: r.solvedAtPress,
    longest: sorted[0] ?? 0, tasks: r.tasks.length, slowest5: sorted.slice(0, 5).map((x) => +x.toFixed(1)),
    longtasks: r.long.map((x) => +x.toFixed(0)),
  };
}
if (!only || only.includes("webgpu") || only.includes("drag")) {
  const mode = modes[1];
  console.log("--- θ drag (webgpu) ---");
  const r = {};
  results.drag = r;
  const errors = [];
  const profile = mkdtempSync(join(tmpdir(), "shoulderlab-e2e-drag-"));
  const context = await launch(profile, mode);
  try {
    const page = context.pages()[0] ?? (await context.newPage());
    page.on("console", (m) => {
      if (m.type() === "error") errors.push(`console: ${m.text()}`);
    });
    page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
    await localOnly(context, []);
    // The longest task of one drag is one sample of a noisy maximum (a garbage collection, the
    // shared machine): each drag is done twice, solving off and on in turn, each from a fresh
    // load, and the better of each pair is compared.
    const offs = [];
    const ons = [];
    let s;
    for (let rep = 0; rep < DRAG_REPEATS; rep++) {
      // Solving switched off: the page's own tasks during the same drag.
      await page.goto(`${base}?solve=off#${scenario}`);
      await page.waitForFunction(() => Array.isArray(window.shoulderlab_state?.theta_slider), null, { timeout: 120_000 });
      await page.waitForTimeout(2000);
      await frames(page, 5);
      const off = await dragTheta(page);
      s = await state(page);
      offs.push(off);
      check(`θ drag ${rep + 1}, solving off: nothing is solved`, s.solved === 0 && off.during === 0 && s.theta < 1,
        `θ ${s.theta}, ${s.solved} solves; main-thread tasks: ${off.tasks}, the slowest ${off.slowest5.join(", ")} ms; longtask entries [${off.longtasks}]`);
      // Solving on: the same drag.
      await page.goto(`${base}#${scenario}`);
      s = await waitSolved(page, 0, 240_000);
      await page.waitForFunction(() => window.shoulderlab_state?.bones === "anatomical", null, { timeout: 30_000 });
      await frames(page, 5);
      const on = await dragTheta(page);
      ons.push(on);
      s = await waitSolved(page, on.solvedAtPress + on.during, 120_000, "s.theta < 1");
      await frames(page, 3);
    }
    const best = (xs) => xs.reduce((a, b) => (b.longest < a.longest ? b : a));
    const off = best(offs);
    const on = ons[ons.length - 1];
    const onBest = best(ons);
    r.off = offs;
    r.on = ons;
    s = await state(page);
    const final = { theta: s.theta, checksum: s.checksum, fragment: s.fragment };
    r.final = final;
    // Measured and reported, not checked (tests assert no wall-clock time; issue 18 asks the
    // longest task with the solves to be at most 20 ms longer than without): results.json has
    // it as drag.longest_within_20_ms.
    r.longest_with_ms = onBest.longest;
    r.longest_without_ms = off.longest;
    r.longest_within_20_ms = onBest.longest <= off.longest + 20;
    console.log(`measured θ drag: the page's longest task, the better of two drags each: ${onBest.longest.toFixed(1)} ms with the solves, ` +
      `${off.longest.toFixed(1)} ms without (${r.longest_within_20_ms ? "within" : "NOT within"} 20 ms); ` +
      `slowest tasks ${ons.map((o) => o.slowest5.join(", ")).join(" / ")} ms (of ${ons.map((o) => o.tasks).join(" / ")}; ` +
        `longtask entries [${ons.map((o) => o.longtasks).join(" / ")}]) with the solves, ` +
        `${offs.map((o) => o.slowest5.join(", ")).join(" / ")} ms (of ${offs.map((o) => o.tasks).join(" / ")}) without; ` +
        `drags ${ons.map((o) => o.dragMs).join(", ")} ms with, ${offs.map((o) => o.dragMs).join(", ")} ms without`);
    check("θ drag: at least 5 intermediate results are shown while the slider moves", ons.every((o) => o.during >= 5),
      `${ons.map((o) => o.during).join(", ")} results shown during the drags, θ ends at ${final.theta}`);
    await page.screenshot({ path: join(outDir, "webgpu-theta-drag.png") });
    // A fresh load of the final link shows the same result.
    await page.goto("about:blank");
    await page.goto(`${base}#${final.fragment}`);
    s = await waitSolved(page, 0, 240_000);
    r.fresh = { theta: s.theta, checksum: s.checksum };
    check("θ drag: the final result equals a fresh load of the same link",
      s.theta === final.theta && s.checksum === final.checksum && s.fragment === final.fragment,
      `θ ${final.theta}: checksum ${final.checksum} after the drag, ${s.checksum} fresh`);
  } catch (e) {
    check("θ drag: the run finished", false, e.message.split("\n")[0]);
  } finally {
    check("θ drag: no console or page errors", errors.length === 0, errors.slice(0, 5).join(" | "));
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  }
}

// ---- touch at 1024×768 (Chromium's touch emulation, WebGL2): one finger orbits, a pinch
// zooms, the page stays usable ----
if (!only || only.includes("touch")) {
  console.log("--- touch ---");
  const errors = [];
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: modes[0].args });
  try {
    const context = await browser.newContext({ viewport: { width: 1024, height: 768 }, hasTouch: true, deviceScaleFactor: 1 });
    const page = await context.newPage();
    page.on("console", (m) => {
      if (m.type() === "error") errors.push(`console: ${m.text()}`);
    });
    page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
    await page.goto(`${base}#${scenario}`);
    let s = await waitSolved(page, 0, 240_000);
    const vp = s.viewport;
    check("touch: the 3D view has a place at 1024×768", Array.isArray(vp) && vp[2] - vp[0] > 200 && vp[3] - vp[1] > 200,
      JSON.stringify(vp));
    // The bones at the fitted view, once the anatomical ones are shown (zoomed in as far as the
    // pinch below, their lit colour is too far from ivory for the classifier).
    await page.waitForFunction(() => window.shoulderlab_state?.bones === "anatomical", null, { timeout: 30_000 });
    await frames(page, 3);
    const fitted = analyse(decodePng(await page.screenshot({ path: join(outDir, "touch-1024x768-fitted.png") })), vp);
    // (At 1024×768 the view is some 260 px wide beside the plots, and the camera, framed once,
    // holds the arm's whole range (docs/model.md D73): the skeleton covers about a third of its
    // width, some 200 ivory pixels.)
    check("touch: at 1024×768 the view shows the bones and muscles", fitted.bone > 100 && fitted.viridis > 50,
      `${fitted.bone} bone px, ${fitted.viridis} viridis px`);
    const cdp = await context.newCDPSession(page);
    const cx = (vp[0] + vp[2]) / 2;
    const cy = (vp[1] + vp[3]) / 2;
    const touch = (type, points) => cdp.send("Input.dispatchTouchEvent", {
      type, touchPoints: points.map(([x, y], id) => ({ x, y, id })),
    });
    // One finger, 120 px to the right in steps.
    await touch("touchStart", [[cx, cy]]);
    for (let k = 1; k <= 8; k++) {
      await touch("touchMove", [[cx + 15 * k, cy]]);
      await frames(page, 1);
    }
    await touch("touchEnd", []);
    await frames(page, 3);
    const afterDrag = (await state(page)).camera;
    check("touch: a one-finger drag orbits the view", afterDrag !== null && Math.abs(afterDrag.yaw) > 0,
      JSON.stringify(afterDrag));
    // Two fingers moving apart: zoom in (the eye comes closer), no orbit.
    await touch("touchStart", [[cx - 30, cy], [cx + 30, cy]]);
    for (let k = 1; k <= 8; k++) {
      await touch("touchMove", [[cx - 30 - 10 * k, cy], [cx + 30 + 10 * k, cy]]);
      await frames(page, 1);
    }
    await touch("touchEnd", []);
    await frames(page, 3);
    const afterPinch = (await state(page)).camera;
    check("touch: a pinch zooms in without turning the view",
      afterPinch !== null && afterPinch.distance < afterDrag.distance * 0.95 && Math.abs(afterPinch.yaw - afterDrag.yaw) < 0.05,
      `${JSON.stringify(afterDrag)} → ${JSON.stringify(afterPinch)}`);
    const shot = decodePng(await page.screenshot({ path: join(outDir, "touch-1024x768.png") }));
    s = await state(page);
    const view = analyse(shot, s.viewport);
    const plots = analyse(shot, [s.viewport[2] + 10, s.viewport[1], shot.width, s.viewport[3]]);
    check("touch: zoomed in at 1024×768 the view shows the muscles and the plots are drawn",
      view.viridis > 50 && plots.colours > 30,
      `${view.bone} bone px, ${view.viridis} viridis px, plots ${plots.colours} colours`);
  } catch (e) {
    check("touch: the run finished", false, e.message.split("\n")[0]);
  } finally {
    check("touch: no console or page errors", errors.length === 0, errors.slice(0, 5).join(" | "));
    await browser.close();
  }
}

for (const [name, r] of Object.entries(results.modes)) {
  const ms = (xs) => xs.map((x) => x?.toFixed(0)).join(", ");
  console.log(`${name}: first solved frame [ms after navigation], bone meshes fetched: median ` +
    `${r.first_solved_page_ms_fetched_median?.toFixed(0)} (${ms(r.first_solved_page_ms_fetched)}); bones.slbm ` +
    `blocked: median ${r.first_solved_page_ms_blocked_median?.toFixed(0)} (${ms(r.first_solved_page_ms_blocked)}); ` +
    `anatomical bones shown at ${r.anatomical_page_ms?.toFixed(0)} ms in the first fetched load`);
}
writeFileSync(join(outDir, "results.json"), JSON.stringify(results, null, 2));
console.log(JSON.stringify(results, null, 2));
if (failures.length) console.log(`failed: ${failures.join("; ")}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
