// A picture of any scenario of the browser build: opens URL (a served page, with its share-link
// fragment) in Debian's headless Chromium through playwright-core, waits in real time until the
// app has shown a solved trial (window.shoulderlab_state, published by src/web.rs, as e2e.mjs
// waits) with its anatomical bones (fetched beside the module) and two more frames are drawn,
// then writes the page as a PNG.
//
// Usage: node web/screenshot.mjs URL OUT.png [WIDTHxHEIGHT] [webgl2|webgpu]   (web/screenshot.sh)

import { chromium } from "playwright-core";

const [url, out, size = "1280x800", backend = "webgl2"] = process.argv.slice(2);
const fail = (msg) => {
  console.error(`web/screenshot: ${msg}`);
  process.exit(2);
};
if (!url || !out) fail("usage: web/screenshot.sh URL OUT.png [WIDTHxHEIGHT] [webgl2|webgpu]");
const m = /^(\d+)x(\d+)$/.exec(size);
if (!m) fail(`the size must be WIDTHxHEIGHT in pixels (e.g. 1280x800), not \`${size}\``);
const [width, height] = [Number(m[1]), Number(m[2])];
if (width < 320 || height < 240 || width > 4096 || height > 4096)
  fail(`the size ${size} is outside 320x240 … 4096x4096`);
if (!out.endsWith(".png")) fail(`the output must be a .png file, not \`${out}\``);

const common = ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
  "--disable-component-update", "--disable-sync"];
const args = {
  webgl2: [...common, "--disable-gpu"],
  webgpu: [...common, "--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader",
    "--use-angle=swiftshader"],
}[backend];
if (!args) fail(`the backend must be webgl2 or webgpu, not \`${backend}\``);

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  args,
});
let code = 0;
try {
  const page = await browser.newPage({ viewport: { width, height } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url, { waitUntil: "load", timeout: 60_000 });
  // Solved, not solving, or the app's own error (a bad link is refused in the app).
  await page.waitForFunction(() => {
    const s = window.shoulderlab_state;
    return s && ((s.solved >= 1 && !s.solving) || s.error);
  }, null, { timeout: 120_000, polling: "raf" });
  let s = await page.evaluate(() => window.shoulderlab_state);
  // The anatomical bones, fetched beside the module, replace the procedural ones a frame or two
  // after the first solve (or the status says they did not load).
  if (!s.error) {
    await page
      .waitForFunction(() => {
        const s = window.shoulderlab_state;
        return s.bones === "anatomical" || s.status.includes("procedural bones");
      }, null, { timeout: 30_000, polling: "raf" })
      .catch(() => console.error("web/screenshot: the anatomical bones did not arrive in 30 s"));
    s = await page.evaluate(() => window.shoulderlab_state);
  }
  // Two more frames, so the solved trial is drawn, not only published.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await page.screenshot({ path: out });
  if (s.error) {
    console.error(`web/screenshot: the page reports an error (the picture shows it): ${s.error}`);
    code = 1;
  } else {
    console.log(`wrote ${out} (${width}x${height}, ${backend}: ${s.frames} frames, solve ${Math.round(s.solve_ms ?? 0)} ms, ${s.bones} bones)`);
  }
  if (errors.length) {
    console.error(`web/screenshot: page errors:\n${errors.join("\n")}`);
    code = 1;
  }
} catch (e) {
  console.error(`web/screenshot: ${e.message ?? e}`);
  code = 1;
} finally {
  await browser.close();
}
process.exit(code);
