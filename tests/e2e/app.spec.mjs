// End-to-end test of the built web app in a real browser.
//
//   node tests/e2e/app.spec.mjs [DIST_DIR]      (default: dist/ at the repo root)
//
// It serves DIST_DIR on 127.0.0.1 (a free port), opens it in Debian's headless Chromium
// (/usr/bin/chromium, WebGL2 over SwiftShader) driven by npm `playwright-core`, and checks what
// the page drew. Screenshots go to tests/e2e/screenshots/ (PNGs are gitignored) so a person can
// look at them. The last line printed is `N passed, N failed, N skipped`; the exit code is
// non-zero when any step failed.
//
// Environment:
//   H4_E2E_DIST            directory to serve (same as DIST_DIR)
//   H4_E2E_CHROMIUM        browser binary (default /usr/bin/chromium)
//   H4_E2E_TIMEOUT_S       budget for the first frame (default 120 s; SwiftShader is slow)
//   H4_E2E_REQUIRE_UI=1    fail instead of skip when the app never prints an `H4_UI` line
//
// ---------------------------------------------------------------------------------------------
// The app side of the protocol (`H4_UI` lines)
// ---------------------------------------------------------------------------------------------
// egui draws everything into one <canvas>, so the test cannot find a button in the DOM. Instead,
// when the page URL has the query parameter `e2e=1` (the test opens `/?e2e=1`), the app prints
// its state on the browser console, one line per frame it paints (or at least every 250 ms while
// it runs, and always after the first frame):
//
//   console.log("H4_UI " + JSON.stringify(state))     // i.e. log::info!("H4_UI {json}")
//
// The line must START with `H4_UI ` (a log prefix such as "[INFO h4_sim] " before it is allowed:
// the test looks for the first occurrence of "H4_UI " and parses the rest as JSON). `state`:
//
//   {
//     "v": 1,                         // protocol version
//     "frame": 17,                    // frames painted so far (>= 1 on the first line)
//     "sim_time_s": 0.42,             // simulated time of the running simulation
//     "playing": true,                // is the simulation running
//     "plot_points": 420,             // samples currently held by the live plots
//     "plate": [x_m, y_m, z_m, alpha_rad],   // current (actual) traveling-plate pose
//     "target": [x_m, y_m, z_m, alpha_rad],  // current target pose
//     "widgets": {                    // screen rectangles, [x, y, w, h] in CSS pixels
//       "play":   [x, y, w, h],       //   relative to the canvas's top-left corner
//       "pause":  [x, y, w, h],       //   (= egui points when pixels_per_point is the
//       "reset":  [x, y, w, h],       //   device pixel ratio, the eframe default)
//       "target_handle": [x, y, w, h], // the draggable target in the 3D view
//       "view3d": [x, y, w, h]        // the 3D viewport (checked for not being blank)
//     }
//   }
//
// Unknown keys are ignored, and a missing widget only skips the steps that need it, so the app
// can add fields over time. A widget that is not visible this frame is left out of "widgets".
// The test uses: `frame` (first frame), `widgets.play` + `sim_time_s` + `plot_points` (Play
// advances the simulation and the plots), `widgets.target_handle` + `plate` (dragging the target
// moves the robot). Any console error, uncaught page error, failed request or a console text
// containing "panicked" fails the run.
// ---------------------------------------------------------------------------------------------

import { createServer } from 'node:http';
import { createReadStream, existsSync, mkdirSync, statSync, writeFileSync } from 'node:fs';
import { dirname, extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { inflateSync } from 'node:zlib';
import { chromium } from 'playwright-core';

const HERE = dirname(fileURLToPath(import.meta.url));
const REPO = resolve(HERE, '..', '..');
const DIST = resolve(process.argv[2] ?? process.env.H4_E2E_DIST ?? join(REPO, 'dist'));
const SHOTS = join(HERE, 'screenshots');
const CHROMIUM = process.env.H4_E2E_CHROMIUM ?? '/usr/bin/chromium';
const FIRST_FRAME_TIMEOUT_MS = Number(process.env.H4_E2E_TIMEOUT_S ?? 120) * 1000;
const REQUIRE_UI = process.env.H4_E2E_REQUIRE_UI === '1';
const VIEWPORT = { width: 1280, height: 800 };

// Flags from shared/design/toolchain.md: the common headless ones (Playwright itself adds
// --headless, --no-sandbox and a fresh --user-data-dir) plus WebGL2 over SwiftShader.
const CHROMIUM_ARGS = [
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  `--window-size=${VIEWPORT.width},${VIEWPORT.height}`,
  '--disable-gpu',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
];

// Console errors that are not the app's fault. Keep this list short and explain each entry.
const IGNORED_CONSOLE = [];

// ---------------------------------------------------------------------------------------------
// Tiny static server
// ---------------------------------------------------------------------------------------------
const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.wasm': 'application/wasm',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.webmanifest': 'application/manifest+json',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
  '.ttf': 'font/ttf',
  '.woff2': 'font/woff2',
  '.txt': 'text/plain; charset=utf-8',
};

function serve(root) {
  const server = createServer((req, res) => {
    const url = new URL(req.url ?? '/', 'http://127.0.0.1');
    let rel = decodeURIComponent(url.pathname);
    if (rel.endsWith('/')) rel += 'index.html';
    const file = normalize(join(root, rel));
    if (file !== root && !file.startsWith(root + sep)) {
      res.writeHead(403).end();
      return;
    }
    let st;
    try {
      st = statSync(file);
    } catch {
      st = null;
    }
    if (!st || !st.isFile()) {
      // Browsers ask for a favicon on their own; answer "no content" rather than a 404 that
      // Chromium would report as a console error.
      if (rel === '/favicon.ico') {
        res.writeHead(204).end();
        return;
      }
      res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
      return;
    }
    res.writeHead(200, {
      'content-type': MIME[extname(file).toLowerCase()] ?? 'application/octet-stream',
      'content-length': st.size,
      'cache-control': 'no-store',
    });
    if (req.method === 'HEAD') res.end();
    else createReadStream(file).pipe(res);
  });
  return new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(0, '127.0.0.1', () => ok(server));
  });
}

// ---------------------------------------------------------------------------------------------
// Tiny PNG decoder (8-bit greyscale/RGB/RGBA, non-interlaced: what Chromium writes)
// ---------------------------------------------------------------------------------------------
function decodePng(buf) {
  const SIG = '89504e470d0a1a0a';
  if (buf.subarray(0, 8).toString('hex') !== SIG) throw new Error('not a PNG');
  let off = 8;
  let width = 0;
  let height = 0;
  let depth = 0;
  let ctype = 0;
  let interlace = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off);
    const type = buf.toString('latin1', off + 4, off + 8);
    const data = buf.subarray(off + 8, off + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      depth = data[8];
      ctype = data[9];
      interlace = data[12];
    } else if (type === 'IDAT') idat.push(data);
    else if (type === 'IEND') break;
    off += 12 + len;
  }
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[ctype];
  if (depth !== 8 || !channels || interlace !== 0) {
    throw new Error(`unsupported PNG (depth ${depth}, colour type ${ctype}, interlace ${interlace})`);
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const row = out.subarray(y * stride, (y + 1) * stride);
    const prev = y > 0 ? out.subarray((y - 1) * stride, y * stride) : null;
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? row[i - channels] : 0;
      const b = prev ? prev[i] : 0;
      const c = prev && i >= channels ? prev[i - channels] : 0;
      let v = src[i];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      } else if (filter !== 0) throw new Error(`bad PNG filter ${filter}`);
      row[i] = v & 0xff;
    }
  }
  return { width, height, channels, pixels: out };
}

/** Distinct colours and the share of the most common one, over a PNG screenshot. */
function colourStats(png) {
  const { width, height, channels, pixels } = decodePng(png);
  const counts = new Map();
  for (let i = 0; i < width * height; i++) {
    const p = i * channels;
    const key =
      channels >= 3 ? (pixels[p] << 16) | (pixels[p + 1] << 8) | pixels[p + 2] : pixels[p];
    counts.set(key, (counts.get(key) ?? 0) + 1);
  }
  let top = 0;
  for (const n of counts.values()) top = Math.max(top, n);
  return { width, height, distinct: counts.size, topShare: top / (width * height) };
}

// ---------------------------------------------------------------------------------------------
// Step runner
// ---------------------------------------------------------------------------------------------
const results = { passed: 0, failed: 0, skipped: 0 };
class Skip extends Error {}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function step(name, fn) {
  const t0 = Date.now();
  try {
    const note = await fn();
    results.passed++;
    console.log(`ok    ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)${note ? ` — ${note}` : ''}`);
    return true;
  } catch (e) {
    if (e instanceof Skip) {
      results.skipped++;
      console.log(`skip  ${name}: ${e.message}`);
      return false;
    }
    results.failed++;
    console.log(`FAIL  ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s): ${e?.stack ?? e}`);
    return false;
  }
}

function assert(cond, msg) {
  if (!cond) throw new Error(msg);
}

// ---------------------------------------------------------------------------------------------
// Page session: console capture and the H4_UI protocol
// ---------------------------------------------------------------------------------------------
class Session {
  constructor(page) {
    this.page = page;
    this.errors = []; // every console error / page error / failed request
    this.uiStates = []; // parsed H4_UI states, in order
    this.waiters = new Set();
    this.logLines = 0;
    page.on('console', (msg) => this.#onConsole(msg));
    page.on('pageerror', (err) => this.#error(`pageerror: ${err?.stack ?? err}`));
    page.on('crash', () => this.#error('the page crashed'));
    page.on('requestfailed', (req) =>
      this.#error(`request failed: ${req.url()} (${req.failure()?.errorText})`),
    );
    page.on('response', (res) => {
      if (res.status() >= 400) this.#error(`HTTP ${res.status()} for ${res.url()}`);
    });
  }

  #onConsole(msg) {
    const text = msg.text();
    const at = text.indexOf('H4_UI ');
    if (at >= 0) {
      try {
        const state = JSON.parse(text.slice(at + 6));
        this.uiStates.push(state);
        for (const w of this.waiters) w();
      } catch (e) {
        this.#error(`unparsable H4_UI line: ${text.slice(0, 300)} (${e.message})`);
      }
      return;
    }
    if (this.logLines++ < 200) console.log(`      [console.${msg.type()}] ${text.slice(0, 500)}`);
    if (msg.type() === 'error' || /panicked/.test(text)) {
      if (!IGNORED_CONSOLE.some((re) => re.test(text))) this.#error(`console.${msg.type()}: ${text}`);
    }
  }

  #error(text) {
    this.errors.push(text);
    for (const w of this.waiters) w();
  }

  /** Throws when any error was seen so far. */
  assertNoErrors() {
    assert(this.errors.length === 0, `errors in the page:\n  ${this.errors.join('\n  ')}`);
  }

  latestUi() {
    return this.uiStates.at(-1);
  }

  /**
   * Wait for an H4_UI state (received at index >= `from`) that satisfies `pred`; returns it.
   * Fails early when the page reports an error.
   */
  waitForUi(pred, { timeoutMs = 30_000, from = 0, what = 'H4_UI state' } = {}) {
    return new Promise((ok, fail) => {
      let timer;
      const check = () => {
        if (this.errors.length) return done(null, new Error(`while waiting for ${what}: ${this.errors[0]}`));
        for (let i = from; i < this.uiStates.length; i++) {
          if (pred(this.uiStates[i])) return done(this.uiStates[i]);
        }
      };
      const done = (v, err) => {
        clearTimeout(timer);
        this.waiters.delete(check);
        if (err) fail(err);
        else ok(v);
      };
      timer = setTimeout(
        () => done(null, new Error(`timed out after ${timeoutMs / 1000} s waiting for ${what}`)),
        timeoutMs,
      );
      this.waiters.add(check);
      check();
    });
  }

  /** Page coordinates of the centre of widget `name` in the latest state; Skip when absent. */
  async widgetCentre(name) {
    const rect = this.latestUi()?.widgets?.[name];
    if (!Array.isArray(rect) || rect.length !== 4) throw new Skip(`the app reports no widget "${name}"`);
    const box = await this.page.locator('canvas').first().boundingBox();
    assert(box, 'no canvas on the page');
    return { x: box.x + rect[0] + rect[2] / 2, y: box.y + rect[1] + rect[3] / 2 };
  }

  async click(name) {
    const { x, y } = await this.widgetCentre(name);
    await this.page.mouse.click(x, y);
  }

  async drag(name, dx, dy, steps = 20) {
    const { x, y } = await this.widgetCentre(name);
    const m = this.page.mouse;
    await m.move(x, y);
    await m.down();
    for (let i = 1; i <= steps; i++) {
      await m.move(x + (dx * i) / steps, y + (dy * i) / steps);
      await sleep(30); // let egui see intermediate positions across frames
    }
    await m.up();
  }

  async screenshot(name) {
    const png = await this.page.screenshot({ fullPage: false });
    writeFileSync(join(SHOTS, name), png);
    return png;
  }

  /** Screenshot of the canvas only. */
  async canvasShot(name) {
    const png = await this.page.locator('canvas').first().screenshot();
    if (name) writeFileSync(join(SHOTS, name), png);
    return png;
  }
}

function needUi(s) {
  if (s.uiStates.length) return;
  const why = 'the app printed no H4_UI line (see the protocol at the top of app.spec.mjs)';
  if (REQUIRE_UI) throw new Error(why);
  throw new Skip(why);
}

// ---------------------------------------------------------------------------------------------
// The test
// ---------------------------------------------------------------------------------------------
async function main() {
  assert(existsSync(join(DIST, 'index.html')), `no ${join(DIST, 'index.html')}: run \`trunk build\` first`);
  assert(existsSync(CHROMIUM), `no browser at ${CHROMIUM} (apt-get install chromium)`);
  mkdirSync(SHOTS, { recursive: true });

  const server = await serve(DIST);
  const base = `http://127.0.0.1:${server.address().port}`;
  console.log(`serving ${DIST} at ${base}`);
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: CHROMIUM_ARGS,
    timeout: 60_000,
  });
  const context = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const s = new Session(page);
  const tStart = Date.now();

  try {
    await step('page loads', async () => {
      await page.goto(`${base}/?e2e=1`, { waitUntil: 'load', timeout: 60_000 });
      await page.locator('canvas').first().waitFor({ state: 'attached', timeout: 60_000 });
      const gl = await page.evaluate(() => !!document.createElement('canvas').getContext('webgl2'));
      assert(gl, 'this browser has no WebGL2 (check the SwiftShader flags)');
      s.assertNoErrors();
      return `WebGL2 available`;
    });

    let firstFrameMs = null;
    const okFrame = await step('first frame shows something (not blank, not one colour)', async () => {
      // With the protocol: wait for the first H4_UI line, then for a non-blank canvas.
      // Without it: poll screenshots of the canvas until it is not blank.
      const deadline = tStart + FIRST_FRAME_TIMEOUT_MS;
      let stats = null;
      while (Date.now() < deadline) {
        s.assertNoErrors();
        const box = await page.locator('canvas').first().boundingBox();
        if (box && box.width > 0 && box.height > 0) {
          stats = colourStats(await s.canvasShot());
          if (stats.distinct >= 16 && stats.topShare < 0.98) break;
        }
        await sleep(500);
      }
      firstFrameMs = Date.now() - tStart;
      await s.screenshot('01-first-frame.png');
      assert(stats, 'the canvas never got a size');
      assert(
        stats.distinct >= 16 && stats.topShare < 0.98,
        `canvas looks blank: ${stats.distinct} distinct colours, top colour covers ` +
          `${(stats.topShare * 100).toFixed(1)}% of ${stats.width}x${stats.height} px`,
      );
      s.assertNoErrors();
      return `${stats.distinct} colours, top ${(stats.topShare * 100).toFixed(1)}%, ` +
        `${stats.width}x${stats.height} px, after ${(firstFrameMs / 1000).toFixed(1)} s`;
    });

    await step('app reports its UI (H4_UI protocol)', async () => {
      if (!s.uiStates.length) {
        // Give a slow first frame a moment to log.
        await s.waitForUi(() => true, { timeoutMs: 5_000, what: 'a first H4_UI line' }).catch(() => {});
      }
      needUi(s);
      const st = await s.waitForUi((u) => u.frame >= 1, { what: 'frame >= 1' });
      let note = '';
      const r = s.latestUi()?.widgets?.view3d;
      if (Array.isArray(r) && r.length === 4) {
        const box = await page.locator('canvas').first().boundingBox();
        const png = await page.screenshot({ clip: { x: box.x + r[0], y: box.y + r[1], width: r[2], height: r[3] } });
        writeFileSync(join(SHOTS, '01-view3d.png'), png);
        const v = colourStats(png);
        assert(
          v.distinct >= 16 && v.topShare < 0.95,
          `the 3D view looks blank: ${v.distinct} colours, top ${(v.topShare * 100).toFixed(1)}%`,
        );
        note = `; 3D view ${v.distinct} colours, top ${(v.topShare * 100).toFixed(1)}%`;
      }
      return `v${st.v}, frame ${st.frame}, widgets: ${Object.keys(st.widgets ?? {}).join(', ') || 'none'}${note}`;
    });

    await step('Play advances the simulation and the plots', async () => {
      if (!okFrame) throw new Skip('no first frame');
      needUi(s);
      const before = s.latestUi();
      const from = s.uiStates.length;
      await s.click('play');
      const after = await s.waitForUi(
        (u) =>
          u.sim_time_s >= (before.sim_time_s ?? 0) + 0.2 &&
          (u.plot_points ?? 0) > (before.plot_points ?? 0),
        { from, timeoutMs: 30_000, what: 'sim_time_s and plot_points to grow after Play' },
      );
      await s.screenshot('02-playing.png');
      s.assertNoErrors();
      const f = (t) => Number(t ?? 0).toFixed(3);
      return `sim time ${f(before.sim_time_s)} → ${f(after.sim_time_s)} s, plot points ` +
        `${before.plot_points} → ${after.plot_points}`;
    });

    await step('dragging the target moves the robot', async () => {
      if (!okFrame) throw new Skip('no first frame');
      needUi(s);
      if (s.latestUi()?.playing && s.latestUi()?.widgets?.pause) await s.click('pause');
      const before = s.latestUi();
      assert(Array.isArray(before.plate), 'H4_UI has no "plate"');
      const from = s.uiStates.length;
      await s.drag('target_handle', 60, 0);
      const moved = (u) =>
        Array.isArray(u.plate) &&
        Math.hypot(u.plate[0] - before.plate[0], u.plate[1] - before.plate[1], u.plate[2] - before.plate[2]) > 1e-3;
      const after = await s.waitForUi(moved, { from, timeoutMs: 30_000, what: 'the plate to move by > 1 mm' });
      await s.screenshot('03-target-dragged.png');
      s.assertNoErrors();
      const mm = (v) => v.slice(0, 3).map((c) => (c * 1000).toFixed(1)).join(', ');
      return `plate (${mm(before.plate)}) → (${mm(after.plate)}) mm`;
    });

    await step('no console error, page error or panic during the run', async () => {
      await sleep(500);
      s.assertNoErrors();
      if (s.uiStates.length) {
        const last = s.latestUi();
        const nums = JSON.stringify(last).match(/null|NaN/g);
        assert(!nums, `the last H4_UI state has null/NaN values: ${JSON.stringify(last).slice(0, 300)}`);
      }
    });
  } finally {
    await browser.close().catch(() => {});
    server.close();
  }
}

const hardStop = setTimeout(() => {
  console.log('FAIL  the whole e2e run took longer than 10 minutes');
  results.failed++;
  console.log(`${results.passed} passed, ${results.failed} failed, ${results.skipped} skipped`);
  process.exit(1);
}, 600_000);
hardStop.unref();

try {
  await main();
} catch (e) {
  results.failed++;
  console.log(`FAIL  setup: ${e?.stack ?? e}`);
}
console.log(`screenshots in ${SHOTS}`);
console.log(`${results.passed} passed, ${results.failed} failed, ${results.skipped} skipped`);
process.exit(results.failed > 0 || results.passed === 0 ? 1 : 0);
