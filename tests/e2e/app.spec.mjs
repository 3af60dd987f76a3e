// End-to-end test of the built web app in a real browser.
//
//   node tests/e2e/app.spec.mjs [DIST_DIR]      (default: dist/ at the repo root)
//
// It serves DIST_DIR on 127.0.0.1 (a free port), opens it in Debian's headless Chromium
// (/usr/bin/chromium, WebGL2 over SwiftShader) driven by npm `playwright-core`, and checks what
// the page drew and what the app says it did. Screenshots go to tests/e2e/screenshots/ (PNGs are
// gitignored) so a person can look at them. The last line printed is
// `N passed, N failed, N skipped`; the exit code is non-zero when any step failed.
//
// Nothing is skipped: a step that cannot run (no `H4_UI` line, a widget rectangle it needs is
// missing, an earlier step it depends on failed) FAILS. The "skipped" count is kept in the
// closing line for its format and is always 0.
//
// Steps: the page loads with WebGL2; the first frame is not blank; the app reports its UI
// (protocol below, every widget the steps use, a non-blank 3D view); Play advances simulated
// time, fills the plots and moves the plate; Pause stops time; clicking the timeline at two
// places shows the recorded robot at two instants (the plate and arms move, the live clock
// stays) and the desired ghost changes the 3D view; the runs table has the same runs after a
// page reload; Reset goes back to t = 0 at the cycle's start; dragging the target (Adept cycle → follow-target) brings the plate to the
// target; in kinematic mode (a second page, `#v=1&mode=kinematic`) the plate sits on the dragged
// target, and a target dragged out of the workspace is refused (the plate stays behind — the
// same distance check that passes above fails here, so it can fail); on a third page the
// workspace overlay, switched on, draws its outline (H4_UI `workspace_outline` > 0 and the 3D
// view's pixels change), and switching leg 3 to elbow-in turns θ3 by over 1 rad and redraws
// the robot; at 1024×768, 1280×800, 1920×1080 and 1280×800 at 150 % browser zoom (853×533 CSS
// px at a device pixel ratio of 1.5), Play, the 3D view, every plot and the target panel lie
// inside the window and are big enough to use (screenshots 10-layout-*.png), and at 1024×768
// the F key turns presentation mode on (larger text, a bigger 3D view, one plot); no console
// error.
//
// Environment:
//   H4_E2E_DIST            directory to serve (same as DIST_DIR)
//   H4_E2E_CHROMIUM        browser binary (default /usr/bin/chromium)
//   H4_E2E_TIMEOUT_S       budget for the first frame of each page (default 120 s; SwiftShader
//                          is slow). Later waits are bounded too (60 s each); the whole run is
//                          stopped after 15 minutes.
//
// ---------------------------------------------------------------------------------------------
// The app side of the protocol (`H4_UI` lines, src/e2e.rs)
// ---------------------------------------------------------------------------------------------
// egui draws everything into one <canvas>, so the test cannot find a button in the DOM. Instead,
// when the page URL has the query parameter `e2e=1` (the test opens `/?e2e=1`), the app prints
// its state on the browser console, at most every 250 ms while it paints (it asks for a repaint
// every 250 ms, so lines keep coming when idle), and always on the first frame:
//
//   console.log("H4_UI " + JSON.stringify(state))     // i.e. log::info!("H4_UI {json}")
//
// The line must START with `H4_UI ` (a log prefix such as "[INFO h4_sim] " before it is allowed:
// the test looks for the first occurrence of "H4_UI " and parses the rest as JSON). `state`:
//
//   {
//     "v": 1,                         // protocol version
//     "frame": 17,                    // frames painted so far (>= 1 on the first line)
//     "ppp": 1.0,                     // egui pixels_per_point (1 here: device scale factor 1)
//     "sim_time_s": 0.42,             // simulated time of the running simulation
//     "playing": true,                // is the simulation running
//     "plot_points": 420,             // samples currently held by the live plots
//     "plate": [x_m, y_m, z_m, alpha_rad],   // current (actual) traveling-plate pose
//     "target": [x_m, y_m, z_m, alpha_rad],  // current target pose
//     "widgets": {                    // screen rectangles, [x, y, w, h] in CSS pixels
//       "play":   [x, y, w, h],       //   relative to the canvas's top-left corner
//       "pause":  [x, y, w, h],       //   (egui points times "zoom": pixels_per_point is
//       "reset":  [x, y, w, h],       //   the device pixel ratio times the zoom)
//       "target_handle": [x, y, w, h], // the draggable target sphere in the 3D view
//       "view3d": [x, y, w, h],       // the 3D viewport (checked for not being blank)
//       "leg3_mode": [x, y, w, h],    // kinematic mode: leg 3's elbow in/out button
//       "workspace_toggle": [x, y, w, h], // kinematic mode: the workspace checkbox
//       "target_panel": [x, y, w, h], // the left panel's Target section, heading to last line
//       "plot_joint_error": [x, y, w, h], // each plot drawn, as plot_<name>: joint_error,
//                                     //   plate_error, torque, speed, path_xz
//       "timeline": [x, y, w, h],     // dynamic modes, once something is recorded: its slider
//       "ghost_toggle": [x, y, w, h], // dynamic modes: the "Desired ghost" checkbox
//     },
//     "presentation": false,          // presentation mode on
//     "screen": [w, h],               // the window in egui points
//     "zoom": 1.0,                    // egui's zoom factor (text size, presentation, screen)
//     "mode": "kinematic",            // the mode's link name
//     "working_mode": 0,              // 0..15, bit i set: leg i+1 elbow-in
//     "theta": [t1, t2, t3, t4],      // the motor angles drawn (rad)
//     "target_error": false,          // the target is refused
//     "workspace_outline": 0,         // segments of the workspace outline drawn (0: not shown)
//     "desired_ghost": false,         // the desired ghost is drawn
//     "runs": 1,                      // runs in the runs table
//     "replay_t_s": 0.23,             // the recorded instant shown; absent while live
//     "gain_map": {"done": 40, "total": 100, "wall_s": 8.9}, // absent without a map; wall_s
//                                     //   once its last cell is done
//     "frame_cpu_ms": 2.9,            // the app's own CPU time per frame; absent until timed
//   }
//
// A number that is not finite is written as null, and any null or NaN fails the run. Unknown
// keys are ignored, so the app can add fields. A widget that is not visible this frame is left
// out of "widgets" (play/pause/reset exist only in the dynamic modes); a step that needs it then
// fails. Any console error, uncaught page error, failed request or a console text containing
// "panicked" fails the run.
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

/** Share of pixels that differ (any channel by more than `tol`) between two same-size PNGs. */
function changedShare(pngA, pngB, tol = 24) {
  const a = decodePng(pngA);
  const b = decodePng(pngB);
  assert(a.width === b.width && a.height === b.height && a.channels === b.channels,
    `screenshots differ in size: ${a.width}x${a.height} vs ${b.width}x${b.height}`);
  const n = a.width * a.height;
  const ch = Math.min(a.channels, 3);
  let changed = 0;
  for (let i = 0; i < n; i++) {
    const p = i * a.channels;
    for (let c = 0; c < ch; c++) {
      if (Math.abs(a.pixels[p + c] - b.pixels[p + c]) > tol) {
        changed++;
        break;
      }
    }
  }
  return changed / n;
}

// ---------------------------------------------------------------------------------------------
// Step runner
// ---------------------------------------------------------------------------------------------
const results = { passed: 0, failed: 0, skipped: 0 }; // `skipped` stays 0: nothing is skipped
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function step(name, fn) {
  const t0 = Date.now();
  try {
    const note = await fn();
    results.passed++;
    console.log(`ok    ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)${note ? ` — ${note}` : ''}`);
    return true;
  } catch (e) {
    results.failed++;
    console.log(`FAIL  ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s): ${e?.stack ?? e}`);
    return false;
  }
}

function assert(cond, msg) {
  if (!cond) throw new Error(msg);
}

/** Fails (never skips) a step whose prerequisite steps did not pass. */
function requires(deps) {
  const failed = Object.entries(deps).filter(([, ok]) => !ok).map(([name]) => name);
  assert(!failed.length, `not run: it needs the step(s) ${failed.map((n) => `"${n}"`).join(', ')}, which failed`);
}

// Poses in H4_UI are [x_m, y_m, z_m, alpha_rad].
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
const mm = (m) => `${(m * 1000).toFixed(1)} mm`;
const pose = (p) => `(${p.slice(0, 3).map((c) => (c * 1000).toFixed(1)).join(', ')}) mm, α ${((p[3] * 180) / Math.PI).toFixed(1)}°`;
const isPose = (p) => Array.isArray(p) && p.length === 4 && p.every(Number.isFinite);

/** Frame rate and simulated seconds per wall second over the H4_UI lines from index `from` on. */
function pace(s, from) {
  const a = s.uiStates[from];
  const b = s.latestUi();
  const wall = (b.rx_ms - a.rx_ms) / 1000;
  if (!(wall > 0)) return 'pace unknown';
  return `${((b.frame - a.frame) / wall).toFixed(1)} frames/s, ` +
    `${((b.sim_time_s - a.sim_time_s) / wall).toFixed(3)} simulated s per wall s`;
}

// Timeouts of the waits after the first frame: generous for SwiftShader on 2 slow, loaded cores
// (2–4 frames/s; a drag takes 12–30 s of mouse events, the plate then arrives within ~3 s; no
// wait took 30 s), bounded so a broken app fails in minutes.
const WAIT_MS = 60_000;

// ---------------------------------------------------------------------------------------------
// Page session: console capture and the H4_UI protocol
// ---------------------------------------------------------------------------------------------
class Session {
  constructor(page, label) {
    this.page = page;
    this.label = label;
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
        state.rx_ms = Date.now(); // when the test received it
        this.uiStates.push(state);
        for (const w of this.waiters) w();
      } catch (e) {
        this.#error(`unparsable H4_UI line: ${text.slice(0, 300)} (${e.message})`);
      }
      return;
    }
    if (this.logLines++ < 200) console.log(`      [${this.label} console.${msg.type()}] ${text.slice(0, 500)}`);
    if (msg.type() === 'error' || /panicked/.test(text)) {
      if (!IGNORED_CONSOLE.some((re) => re.test(text))) this.#error(`console.${msg.type()}: ${text}`);
    }
  }

  #error(text) {
    if (this.closed) return; // what a page reports while it is being closed is not the app's
    this.errors.push(text);
    for (const w of this.waiters) w();
  }

  /** Closes the page; its H4_UI lines and errors so far stay. */
  async close() {
    this.closed = true;
    await this.page.close().catch(() => {});
  }

  /** Throws when any error was seen so far. */
  assertNoErrors() {
    assert(this.errors.length === 0, `errors in the page:\n  ${this.errors.join('\n  ')}`);
  }

  latestUi() {
    return this.uiStates.at(-1);
  }

  /**
   * Wait for an H4_UI state (received at index >= `from`) that satisfies `pred(state, index)`;
   * returns it. Fails early when the page reports an error.
   */
  waitForUi(pred, { timeoutMs = WAIT_MS, from = 0, what = 'H4_UI state' } = {}) {
    return new Promise((ok, fail) => {
      let timer;
      let next = from; // each state is given to `pred` once, in order (preds may keep counts)
      const check = () => {
        if (this.errors.length) return done(null, new Error(`while waiting for ${what}: ${this.errors[0]}`));
        while (next < this.uiStates.length) {
          const i = next++;
          let hit;
          try {
            hit = pred(this.uiStates[i], i);
          } catch (e) {
            return done(null, e);
          }
          if (hit) return done(this.uiStates[i]);
        }
      };
      const done = (v, err) => {
        clearTimeout(timer);
        this.waiters.delete(check);
        if (err) fail(err);
        else ok(v);
      };
      timer = setTimeout(() => {
        const last = this.latestUi();
        const tail = last ? `; last state: ${JSON.stringify(last).slice(0, 400)}` : '; no H4_UI line at all';
        done(null, new Error(`timed out after ${timeoutMs / 1000} s waiting for ${what}${tail}`));
      }, timeoutMs);
      this.waiters.add(check);
      check();
    });
  }

  /** A state received after this call (so it reflects what happened before it). */
  nextUi(what = 'a fresh H4_UI line') {
    return this.waitForUi(() => true, { from: this.uiStates.length, what });
  }

  /** Widget rectangle [x, y, w, h] (canvas-relative CSS px) in `state`; fails when absent. */
  widgetRect(name, state = this.latestUi()) {
    assert(state, 'the app printed no H4_UI line');
    const rect = state.widgets?.[name];
    assert(
      Array.isArray(rect) && rect.length === 4 && rect.every(Number.isFinite) && rect[2] > 0 && rect[3] > 0,
      `the app reports no usable widget "${name}" (widgets: ${JSON.stringify(state.widgets ?? {})})`,
    );
    return rect;
  }

  async canvasBox() {
    const box = await this.page.locator('canvas').first().boundingBox();
    assert(box && box.width > 0 && box.height > 0, 'no sized canvas on the page');
    return box;
  }

  /** Page coordinates of the centre of widget `name` in `state`. */
  async widgetCentre(name, state) {
    const rect = this.widgetRect(name, state);
    const box = await this.canvasBox();
    return { x: box.x + rect[0] + rect[2] / 2, y: box.y + rect[1] + rect[3] / 2 };
  }

  async click(name, state) {
    const { x, y } = await this.widgetCentre(name, state);
    await this.page.mouse.click(x, y);
  }

  /** Clicks widget `name` at the share `fx` of its width (0 left, 1 right), mid-height. */
  async clickAlong(name, state, fx) {
    const rect = this.widgetRect(name, state);
    const box = await this.canvasBox();
    await this.page.mouse.click(box.x + rect[0] + rect[2] * fx, box.y + rect[1] + rect[3] / 2);
  }

  /** Drags widget `name` by (dx, dy) CSS px; returns the page coordinates of start and end. */
  async drag(name, dx, dy, { state, steps = 8 } = {}) {
    const { x, y } = await this.widgetCentre(name, state);
    const m = this.page.mouse;
    await m.move(x, y);
    await sleep(300); // a frame or two hovering, as a person would
    await m.down();
    for (let i = 1; i <= steps; i++) {
      await m.move(x + (dx * i) / steps, y + (dy * i) / steps);
      // Let egui see intermediate positions across frames. Each move waits for the page to take
      // the event, ~1 s when SwiftShader paints at 2-3 frames/s: hence few steps.
      await sleep(40);
    }
    await sleep(300); // hold still at the end before letting go
    await m.up();
    return { from: { x, y }, to: { x: x + dx, y: y + dy } };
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

  /** Screenshot of a canvas-relative rectangle [x, y, w, h]. */
  async rectShot(rect, name) {
    const box = await this.canvasBox();
    const png = await this.page.screenshot({
      clip: { x: box.x + rect[0], y: box.y + rect[1], width: rect[2], height: rect[3] },
    });
    if (name) writeFileSync(join(SHOTS, name), png);
    return png;
  }

  /** Fails when a state has a null / NaN anywhere or poses that are not 4 finite numbers. */
  checkState(st) {
    const json = JSON.stringify(st);
    assert(!/null|NaN/.test(json), `an H4_UI state has null/NaN values: ${json.slice(0, 400)}`);
    assert(isPose(st.plate), `H4_UI "plate" is not [x, y, z, alpha]: ${JSON.stringify(st.plate)}`);
    assert(isPose(st.target), `H4_UI "target" is not [x, y, z, alpha]: ${JSON.stringify(st.target)}`);
    assert(Number.isFinite(st.sim_time_s), `H4_UI "sim_time_s" is not a number: ${st.sim_time_s}`);
    assert(Number.isInteger(st.plot_points), `H4_UI "plot_points" is not an integer: ${st.plot_points}`);
    assert(typeof st.playing === 'boolean', `H4_UI "playing" is not a boolean: ${st.playing}`);
  }

  /** Opens the app at `hash` and waits for its first H4_UI line and a non-blank canvas. */
  async open(base, hash, shot) {
    const t0 = Date.now();
    await this.page.goto(`${base}/?e2e=1${hash}`, { waitUntil: 'load', timeout: 60_000 });
    await this.page.locator('canvas').first().waitFor({ state: 'attached', timeout: 60_000 });
    const first = await this.waitForUi((u) => u.frame >= 1, {
      timeoutMs: FIRST_FRAME_TIMEOUT_MS,
      what: 'the first H4_UI line (the app prints none, or not with ?e2e=1; see the protocol at the top of app.spec.mjs)',
    });
    const stats = await this.nonBlankCanvas(t0 + FIRST_FRAME_TIMEOUT_MS);
    if (shot) await this.screenshot(shot);
    return { first, stats, ms: Date.now() - t0 };
  }

  /** Polls canvas screenshots until one is not blank (by `deadline`); returns its colour stats. */
  async nonBlankCanvas(deadline) {
    let stats = null;
    do {
      this.assertNoErrors();
      const box = await this.page.locator('canvas').first().boundingBox();
      if (box && box.width > 0 && box.height > 0) {
        stats = colourStats(await this.canvasShot());
        if (stats.distinct >= 16 && stats.topShare < 0.98) return stats;
      }
      await sleep(500);
    } while (Date.now() < deadline);
    assert(stats, 'the canvas never got a size');
    throw new Error(
      `canvas looks blank: ${stats.distinct} distinct colours, top colour covers ` +
        `${(stats.topShare * 100).toFixed(1)}% of ${stats.width}x${stats.height} px`,
    );
  }
}

/**
 * The plate must end near the target: within `tol` (m) of it for `settle` consecutive H4_UI
 * lines (≥ 0.75 s: it got there and stays, not just passes through), with the target unchanged
 * meanwhile. Returns the first of those lines and the worst distance over them.
 */
async function waitPlateAtTarget(s, target, { from, tol, settle = 4, what }) {
  let run = 0;
  let worst = 0;
  let closest = Infinity;
  let firstOk = null;
  await s.waitForUi(
    (u) => {
      s.checkState(u);
      assert(dist(u.target, target) < 1e-9, `the target changed after the drag: ${pose(u.target)}`);
      const d = dist(u.plate, target);
      closest = Math.min(closest, d);
      if (d <= tol) {
        if (run++ === 0) {
          firstOk = u;
          worst = 0;
        }
        worst = Math.max(worst, d);
      } else run = 0;
      return run >= settle;
    },
    { from, what },
  ).catch((e) => {
    const last = s.latestUi();
    const d = last && isPose(last.plate) ? `; the plate is at ${pose(last.plate)}, ${mm(dist(last.plate, target))} ` +
      `from the target ${pose(target)}, and came no closer than ${mm(closest)}` : '';
    throw new Error(`${e.message.split('; last state')[0]}${d} (tolerance ${mm(tol)})`);
  });
  return { firstOk, worst };
}

/** After a drag: waits for the target to stop changing (2 equal lines after the release). */
async function settledTarget(s) {
  const from = s.uiStates.length;
  let prev = null;
  const st = await s.waitForUi(
    (u, i) => {
      const same = i > from && prev && dist(u.target, prev.target) < 1e-12 && u.target[3] === prev.target[3];
      prev = u;
      return same;
    },
    { from, what: 'the target to settle after the drag' },
  );
  return st;
}

/** How far the dragged handle's centre ended from where the pointer let go (CSS px). */
function handleMiss(s, state, box, to) {
  const r = s.widgetRect('target_handle', state);
  return Math.hypot(box.x + r[0] + r[2] / 2 - to.x, box.y + r[1] + r[3] / 2 - to.y);
}

// Screen drags (CSS px). With the default camera, +x on screen is about +x (and a little +y) in
// the base frame, ~2.4 mm per px at the target: DRAG moves the target ~95 mm to a reachable pose
// far from the Adept cycle's start (−150, 0, −520) mm; FAR_DRAG then goes back past the robot
// and well out of the workspace on the other side (the pointer stays inside the 3D view).
const DRAG = { dx: 40, dy: 0 };
const FAR_DRAG = { dx: -300, dy: 0 };
// Thresholds: the target must move by more than MIN_TARGET_MOVE_M; a dynamic plate must end
// within FOLLOW_FRAC of the target's displacement (and of its own way to go) from the target; a
// kinematic plate within KINEMATIC_TOL_M. Measured (SwiftShader, 2 loaded cores, 2026-12): the
// drag moves the target 94.7 mm (kinematic page, wider view: 63.0 mm); the follow-target plate had
// 236 mm to go and settles 0.1 mm from the target (1.8 mm on the first line inside the 9.5 mm
// tolerance); the kinematic plate is 0.0 mm from it. A plate that stayed put would be 236 mm off,
// one that stayed at the old target 94.7 mm; the out-of-workspace step sees 118 mm against 47 mm.
const MIN_TARGET_MOVE_M = 0.02;
const FOLLOW_FRAC = 0.1;
const KINEMATIC_TOL_M = 0.5e-3;
// The viewports of the layout steps (CSS px and device pixel ratio) and the widgets that must
// lie inside each, with their smallest usable size (CSS px).
const LAYOUT_VIEWPORTS = [
  { label: '1024x768', width: 1024, height: 768, dpr: 1, present: true },
  { label: '1280x800', width: 1280, height: 800, dpr: 1 },
  { label: '1920x1080', width: 1920, height: 1080, dpr: 1 },
  { label: '1280x800-at-150pct', width: 853, height: 533, dpr: 1.5 },
];
const ESSENTIAL = ['play', 'view3d', 'target_panel', 'plot_joint_error', 'plot_plate_error', 'plot_torque',
  'plot_speed', 'plot_path_xz'];
const MIN_SIZE = {
  play: [24, 14], view3d: [320, 180], target_panel: [180, 90], plot: [110, 60],
};

/** Every widget in `names` inside the viewport and at least its minimum size; returns a note. */
function checkLayout(s, st, vp, names) {
  const sizes = [];
  // The page's own size where the window was sized to it (within a pixel of the viewport).
  const [width, height] = s.inner ?? [vp.width, vp.height];
  for (const name of names) {
    const [x, y, w, h] = s.widgetRect(name, st);
    assert(x >= -0.5 && y >= -0.5 && x + w <= width + 0.5 && y + h <= height + 0.5,
      `at ${vp.label}, "${name}" [${x.toFixed(0)}, ${y.toFixed(0)}, ${w.toFixed(0)}, ${h.toFixed(0)}] is not inside ` +
        `the ${width}x${height} window`);
    const [minW, minH] = MIN_SIZE[name] ?? MIN_SIZE.plot;
    assert(w >= minW && h >= minH,
      `at ${vp.label}, "${name}" is ${w.toFixed(0)}x${h.toFixed(0)}, smaller than ${minW}x${minH}`);
    sizes.push(`${name} ${w.toFixed(0)}x${h.toFixed(0)}`);
  }
  return sizes.join(', ');
}

// Adept cycle start S (h4-core AdeptCycle::new): where Reset puts the plate.
const ADEPT_START = [-0.15, 0, -0.52, 0];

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
  const sessions = [];
  const newSession = async (label, vp = { width: VIEWPORT.width, height: VIEWPORT.height, dpr: 1 }) => {
    if (vp.dpr === 1) {
      const context = await browser.newContext({ viewport: { width: vp.width, height: vp.height } });
      const s = new Session(await context.newPage(), label);
      sessions.push(s);
      return s;
    }
    // A device pixel ratio other than 1 needs a browser of its own: Playwright's emulated
    // deviceScaleFactor leaves ResizeObserver's devicePixelContentBoxSize in CSS pixels (measured:
    // 853 for an 853 px canvas at DPR 1.5), so eframe would size its canvas 1.5× too small —
    // a headless artefact, not what a zoomed browser does. --force-device-scale-factor is a
    // real HiDPI screen; the window is then sized until the page is vp.width × vp.height CSS px.
    const zoomed = await chromium.launch({
      executablePath: CHROMIUM,
      headless: true,
      args: [...CHROMIUM_ARGS.filter((a) => !a.startsWith('--window-size')),
        `--force-device-scale-factor=${vp.dpr}`, `--window-size=${vp.width},${vp.height}`],
      timeout: 60_000,
    });
    extraBrowsers.push(zoomed);
    const context = await zoomed.newContext({ viewport: null });
    const page = await context.newPage();
    const inner = () => page.evaluate(() => [innerWidth, innerHeight, devicePixelRatio]);
    const [iw, ih] = await inner();
    const cdp = await context.newCDPSession(page);
    const { windowId, bounds } = await cdp.send('Browser.getWindowForTarget');
    await cdp.send('Browser.setWindowBounds', {
      windowId, bounds: { width: bounds.width + vp.width - iw, height: bounds.height + vp.height - ih },
    });
    const [w2, h2, dpr] = await inner();
    assert(Math.abs(w2 - vp.width) <= 1 && Math.abs(h2 - vp.height) <= 1 && dpr === vp.dpr,
      `could not size the zoomed page: ${w2}x${h2} CSS px at DPR ${dpr}, wanted ${vp.width}x${vp.height} at ${vp.dpr}`);
    const s = new Session(page, label);
    s.inner = [w2, h2];
    sessions.push(s);
    return s;
  };
  const extraBrowsers = [];
  const s = await newSession('adept');
  const page = s.page;
  const tStart = Date.now();
  const ok = {};

  try {
    ok.load = await step('page loads', async () => {
      await page.goto(`${base}/?e2e=1`, { waitUntil: 'load', timeout: 60_000 });
      await page.locator('canvas').first().waitFor({ state: 'attached', timeout: 60_000 });
      const gl = await page.evaluate(() => !!document.createElement('canvas').getContext('webgl2'));
      assert(gl, 'this browser has no WebGL2 (check the SwiftShader flags)');
      s.assertNoErrors();
      return `WebGL2 available`;
    });

    ok.frame = await step('first frame shows something (not blank, not one colour)', async () => {
      requires({ 'page loads': ok.load });
      const stats = await s.nonBlankCanvas(tStart + FIRST_FRAME_TIMEOUT_MS).finally(() =>
        s.screenshot('01-first-frame.png'),
      );
      s.assertNoErrors();
      return `${stats.distinct} colours, top ${(stats.topShare * 100).toFixed(1)}%, ` +
        `${stats.width}x${stats.height} px, after ${((Date.now() - tStart) / 1000).toFixed(1)} s`;
    });

    ok.ui = await step('app reports its UI (H4_UI protocol, widgets, 3D view not blank)', async () => {
      requires({ 'page loads': ok.load });
      await s.waitForUi((u) => u.frame >= 1, {
        timeoutMs: Math.max(5_000, tStart + FIRST_FRAME_TIMEOUT_MS - Date.now()),
        what: 'the first H4_UI line (the app prints none; see the protocol at the top of app.spec.mjs)',
      });
      const st = await s.nextUi();
      s.checkState(st);
      assert(st.v === 1, `protocol version ${st.v}, this test reads 1`);
      assert(st.ppp === 1, `pixels_per_point is ${st.ppp}, expected 1 at DPR 1 and zoom 1`);
      const box = await s.canvasBox();
      for (const name of ['play', 'pause', 'reset', 'target_handle', 'view3d']) {
        const [x, y, w, h] = s.widgetRect(name, st);
        assert(x >= 0 && y >= 0 && x + w <= box.width + 1 && y + h <= box.height + 1,
          `widget "${name}" [${x}, ${y}, ${w}, ${h}] is not inside the ${box.width}x${box.height} canvas`);
      }
      // The default scenario: the Adept cycle, paused at its start, target at home.
      assert(!st.playing && st.sim_time_s === 0 && st.plot_points === 0,
        `expected a paused run at t = 0 with empty plots, got playing ${st.playing}, t = ${st.sim_time_s} s, ` +
          `${st.plot_points} plot points`);
      assert(dist(st.plate, ADEPT_START) < 1e-3, `the plate is not at the Adept start: ${pose(st.plate)}`);
      const v = colourStats(await s.rectShot(s.widgetRect('view3d', st), '01-view3d.png'));
      assert(
        v.distinct >= 16 && v.topShare < 0.95,
        `the 3D view looks blank: ${v.distinct} colours, top ${(v.topShare * 100).toFixed(1)}%`,
      );
      s.assertNoErrors();
      return `v${st.v}, frame ${st.frame}, widgets: ${Object.keys(st.widgets).join(', ')}; ` +
        `3D view ${v.distinct} colours, top ${(v.topShare * 100).toFixed(1)}%; plate ${pose(st.plate)}`;
    });

    // The plots area: from the first plot's top-left to the last plot's bottom-right.
    const plotsRect = (st) => {
      const rects = Object.keys(st.widgets).filter((k) => k.startsWith('plot_')).map((k) => s.widgetRect(k, st));
      assert(rects.length > 0, 'the app reports no plot rectangles (plot_<name>)');
      const x0 = Math.min(...rects.map((r) => r[0]));
      const y0 = Math.min(...rects.map((r) => r[1]));
      const x1 = Math.max(...rects.map((r) => r[0] + r[2]));
      const y1 = Math.max(...rects.map((r) => r[1] + r[3]));
      return [x0, y0, x1 - x0, y1 - y0];
    };

    ok.play = await step('Play advances simulated time, fills the plots and moves the plate', async () => {
      requires({ 'app reports its UI': ok.ui });
      const before = await s.nextUi();
      s.checkState(before);
      const plotsBefore = await s.rectShot(plotsRect(before), '02-plots-before.png');
      const from = s.uiStates.length;
      await s.click('play', before);
      const t0 = Date.now();
      // 0.5 s of simulated time (≥ 2 s of wall time at the default speed ×0.25): the plate is
      // then in the traverse, well away from the start.
      const after = await s.waitForUi(
        (u) => u.playing && u.sim_time_s >= before.sim_time_s + 0.5,
        { from, what: 'sim_time_s to grow by 0.5 s after Play' },
      );
      const wallS = (Date.now() - t0) / 1000;
      const during = s.uiStates.slice(from, s.uiStates.indexOf(after) + 1);
      let maxMove = 0;
      for (let i = 0; i < during.length; i++) {
        s.checkState(during[i]);
        maxMove = Math.max(maxMove, dist(during[i].plate, before.plate));
        if (i > 0) {
          assert(during[i].sim_time_s >= during[i - 1].sim_time_s, 'simulated time went backwards');
          assert(during[i].plot_points >= during[i - 1].plot_points, 'the plots lost points while playing');
        }
      }
      const dt = after.sim_time_s - before.sim_time_s;
      const newPoints = after.plot_points - before.plot_points;
      // The plots keep a sample every 2 ms of simulated time: 0.5 s → ~250 points.
      assert(newPoints >= 100, `the plots got only ${newPoints} points for ${dt.toFixed(3)} s of simulation`);
      assert(maxMove > 0.02, `the plate moved only ${mm(maxMove)} in ${dt.toFixed(3)} s of the Adept cycle`);
      await s.screenshot('02-playing.png');
      // The same rectangle as before (the plots' own rectangles shift as tick labels appear).
      const changed = changedShare(plotsBefore, await s.rectShot(plotsRect(before), '02-plots-playing.png'));
      assert(changed > 0.005, `the plots look the same as before Play (${(changed * 100).toFixed(2)}% of pixels changed)`);
      s.assertNoErrors();
      return `sim time ${before.sim_time_s.toFixed(3)} → ${after.sim_time_s.toFixed(3)} s in ${wallS.toFixed(1)} s ` +
        `wall (${pace(s, from)}); plot points ${before.plot_points} → ${after.plot_points}; plate moved up to ` +
        `${mm(maxMove)}; ` +
        `${(changed * 100).toFixed(1)}% of the plot area's pixels changed`;
    });

    ok.pause = await step('Pause stops simulated time', async () => {
      requires({ Play: ok.play });
      await s.click('pause', await s.nextUi());
      const paused = await s.waitForUi((u) => !u.playing, { from: s.uiStates.length, what: 'playing = false after Pause' });
      await sleep(1500);
      const later = await s.nextUi();
      s.checkState(later);
      assert(!later.playing, 'playing again after Pause');
      assert(later.sim_time_s === paused.sim_time_s && later.plot_points === paused.plot_points,
        `time or plots moved while paused: t ${paused.sim_time_s} → ${later.sim_time_s} s, ` +
          `points ${paused.plot_points} → ${later.plot_points}`);
      s.assertNoErrors();
      return `paused at t = ${paused.sim_time_s.toFixed(3)} s, still ${later.sim_time_s.toFixed(3)} s 1.5 s later`;
    });

    await step('scrubbing the timeline moves the robot to the recorded instant; the ghost draws', async () => {
      requires({ Pause: ok.pause });
      const paused = await s.nextUi();
      s.checkState(paused);
      assert(paused.replay_t_s === undefined, 'replaying before the timeline was touched');
      const at = async (fx, label) => {
        const from = s.uiStates.length;
        await s.clickAlong('timeline', paused, fx);
        const st = await s.waitForUi((u) => u.replay_t_s !== undefined && (label !== 'late' || u.replay_t_s > early.replay_t_s + 0.1),
          { from, what: `replay_t_s after clicking the timeline at ${fx * 100}%` });
        s.checkState(st);
        return st;
      };
      const early = await at(0.15, 'early');
      const late = await at(0.85, 'late');
      assert(late.sim_time_s === paused.sim_time_s, `the live run moved while scrubbing (${paused.sim_time_s} → ${late.sim_time_s} s)`);
      const moved = dist(early.plate, late.plate);
      assert(moved > 0.02, `the plate moved only ${mm(moved)} between t = ${early.replay_t_s} and ${late.replay_t_s} s`);
      const thetaMoved = Math.max(...early.theta.map((v, i) => Math.abs(v - late.theta[i])));
      assert(thetaMoved > 0.01, `the arms turned only ${thetaMoved} rad between the two instants`);
      // The ghost of the desired robot and the magnified error change the 3D view.
      const before = await s.rectShot(late.widgets.view3d);
      const from = s.uiStates.length;
      await s.click('ghost_toggle', late);
      const ghosted = await s.waitForUi((u) => u.desired_ghost, { from, what: 'desired_ghost after its checkbox' });
      await sleep(500);
      const changed = changedShare(before, await s.rectShot(ghosted.widgets.view3d, '03-replay-ghost.png'));
      assert(changed > 0.001, `the 3D view looks the same with the ghost (${(changed * 100).toFixed(2)}% changed)`);
      await s.click('ghost_toggle', ghosted);
      s.assertNoErrors();
      return `t = ${early.replay_t_s.toFixed(3)} s → ${late.replay_t_s.toFixed(3)} s: plate moved ${mm(moved)}, ` +
        `arms ${thetaMoved.toFixed(3)} rad; ghost changed ${(changed * 100).toFixed(2)}% of the 3D view`;
    });

    await step('the runs table survives a reload of the page', async () => {
      requires({ Pause: ok.pause });
      const before = await s.nextUi();
      assert(before.runs >= 1, `no run in the table after a complete cycle (runs = ${before.runs})`);
      // The app stores a change within about 2 s (eframe's own save waits up to 30 s).
      await sleep(3000);
      const from = s.uiStates.length;
      await s.page.reload();
      const after = await s.waitForUi((u, i) => i >= from && u.frame <= 3, { from, what: 'the first H4_UI lines after the reload' });
      s.checkState(after);
      assert(after.sim_time_s === 0, `the reloaded page did not start afresh (t = ${after.sim_time_s} s)`);
      assert(after.runs === before.runs, `the table had ${before.runs} runs before the reload and ${after.runs} after`);
      s.assertNoErrors();
      return `${before.runs} run(s) before and after the reload`;
    });

    ok.reset = await step('Reset goes back to t = 0 at the cycle start', async () => {
      requires({ 'app reports its UI': ok.ui });
      await s.click('reset', await s.nextUi());
      const st = await s.waitForUi((u) => u.sim_time_s === 0 && u.plot_points === 0 && !u.playing,
        { from: s.uiStates.length, what: 't = 0, no plot points, paused after Reset' });
      s.checkState(st);
      assert(dist(st.plate, ADEPT_START) < 1e-3, `after Reset the plate is at ${pose(st.plate)}, not the Adept start`);
      s.assertNoErrors();
      return `plate ${pose(st.plate)}`;
    });

    await step('dragging the target (Adept → follow-target) brings the plate to it', async () => {
      requires({ 'app reports its UI': ok.ui });
      const before = await s.nextUi();
      s.checkState(before);
      const box = await s.canvasBox();
      const t0 = Date.now();
      const from = s.uiStates.length;
      const { to } = await s.drag('target_handle', DRAG.dx, DRAG.dy, { state: before });
      const dragS = (Date.now() - t0) / 1000;
      const settled = await settledTarget(s);
      const target = settled.target;
      const moved = dist(target, before.target);
      const toGo = dist(target, before.plate);
      const miss = handleMiss(s, settled, box, to);
      assert(moved > MIN_TARGET_MOVE_M,
        `the target moved only ${mm(moved)} for a ${DRAG.dx} px drag (${pose(before.target)} → ${pose(target)})`);
      assert(miss < 4, `the target sphere is drawn ${miss.toFixed(1)} px from where the drag let go`);
      // Within FOLLOW_FRAC of how far the target moved, and of how far the plate had to go.
      const tol = FOLLOW_FRAC * Math.min(moved, toGo);
      const { firstOk, worst } = await waitPlateAtTarget(s, target, {
        from: s.uiStates.indexOf(settled), tol,
        what: `the plate to come within ${mm(tol)} of the dragged target and stay there`,
      });
      const arriveS = (firstOk.rx_ms - t0) / 1000;
      assert(firstOk.playing, 'the follow-target run is not playing');
      await s.screenshot('03-target-dragged.png');
      s.assertNoErrors();
      return `target ${pose(before.target)} → ${pose(target)} (moved ${mm(moved)}, handle ${miss.toFixed(1)} px ` +
        `from the pointer); plate ${pose(before.plate)} → ${pose(firstOk.plate)} (had ${mm(toGo)} to go), ` +
        `${mm(worst)} from the target over 4 lines (tolerance ${mm(tol)}); drag ${dragS.toFixed(1)} s, arrived ` +
        `${arriveS.toFixed(1)} s after it began, at sim t = ${firstOk.sim_time_s.toFixed(3)} s (${pace(s, from)})`;
    });

    // A second page in kinematic mode (own context: no stored settings from the first).
    const k = await newSession('kinematic');
    let kOpen = null;
    ok.kinematic = await step('kinematic mode: the plate sits on the dragged target', async () => {
      requires({ 'page loads': ok.load });
      kOpen = await k.open(base, '#v=1&mode=kinematic', '04-kinematic-first-frame.png');
      const before = await k.nextUi();
      k.checkState(before);
      assert(!before.widgets?.play, 'kinematic mode shows a Play button');
      assert(dist(before.plate, before.target) < KINEMATIC_TOL_M,
        `kinematic plate ${pose(before.plate)} is not on the target ${pose(before.target)}`);
      const box = await k.canvasBox();
      const t0 = Date.now();
      const from = k.uiStates.length;
      const { to } = await k.drag('target_handle', DRAG.dx, DRAG.dy, { state: before });
      const dragS = (Date.now() - t0) / 1000;
      const settled = await settledTarget(k);
      const target = settled.target;
      const moved = dist(target, before.target);
      const miss = handleMiss(k, settled, box, to);
      assert(moved > MIN_TARGET_MOVE_M, `the target moved only ${mm(moved)} for a ${DRAG.dx} px drag`);
      assert(miss < 4, `the target sphere is drawn ${miss.toFixed(1)} px from where the drag let go`);
      const { worst } = await waitPlateAtTarget(k, target, {
        from: k.uiStates.indexOf(settled), tol: KINEMATIC_TOL_M, settle: 2,
        what: `the kinematic plate to be within ${mm(KINEMATIC_TOL_M)} of the target`,
      });
      await k.screenshot('05-kinematic-dragged.png');
      k.assertNoErrors();
      return `first frame after ${(kOpen.ms / 1000).toFixed(1)} s; target ${pose(before.target)} → ${pose(target)} ` +
        `(moved ${mm(moved)}, handle ${miss.toFixed(1)} px from the pointer); plate ${mm(worst)} from it; ` +
        `drag ${dragS.toFixed(1)} s (${pace(k, from)})`;
    });

    await step('kinematic mode: a target dragged out of the workspace is refused (plate stays behind)', async () => {
      requires({ 'kinematic mode': ok.kinematic });
      const before = await k.nextUi();
      k.checkState(before);
      await k.drag('target_handle', FAR_DRAG.dx, FAR_DRAG.dy, { state: before });
      const settled = await settledTarget(k);
      await sleep(1000);
      const st = await k.nextUi();
      k.checkState(st);
      const moved = dist(settled.target, before.target);
      const gap = dist(st.plate, st.target);
      assert(moved > 0.1, `the far drag moved the target only ${mm(moved)}`);
      // The check of the steps above, applied here, must fail: the plate did not follow.
      const tol = FOLLOW_FRAC * Math.min(moved, dist(st.target, before.plate));
      assert(gap > tol, `the plate reached an out-of-workspace target (${mm(gap)} from it, tolerance ${mm(tol)})`);
      assert(dist(st.plate, before.plate) > 1e-3, 'the plate did not move at all during the far drag');
      await k.screenshot('06-kinematic-unreachable.png');
      k.assertNoErrors();
      return `target ${pose(before.target)} → ${pose(st.target)}; plate stopped at ${pose(st.plate)}, ` +
        `${mm(gap)} from the target (the follow check's tolerance would be ${mm(tol)})`;
    });

    // Kinematics teaching views on a third page: the workspace overlay, then a working mode.
    const w = await newSession('kinematics-views');
    let wOpen = null;
    ok.views = await step('kinematic mode: the workspace overlay draws (map done, outline in the 3D view)', async () => {
      requires({ 'page loads': ok.load });
      wOpen = await w.open(base, '#v=1&mode=kinematic&ws=0', '07-views-first-frame.png');
      const before = await w.nextUi();
      w.checkState(before);
      assert(before.workspace_outline === 0, `no overlay asked for, yet ${before.workspace_outline} outline segments`);
      const viewBefore = await w.rectShot(w.widgetRect('view3d', before));
      await w.click('workspace_toggle', before);
      const done = await w.waitForUi((u) => u.workspace_outline > 0, {
        from: w.uiStates.length, what: 'the workspace outline to be drawn (H4_UI workspace_outline > 0)',
      });
      await sleep(600);
      const viewAfter = await w.rectShot(w.widgetRect('view3d', done), '08-workspace-overlay.png');
      const changed = changedShare(viewBefore, viewAfter);
      assert(changed > 0.0005, `the 3D view changed in only ${(changed * 100).toFixed(2)}% of its pixels`);
      await w.screenshot('08-workspace-overlay-page.png');
      w.assertNoErrors();
      return `first frame after ${(wOpen.ms / 1000).toFixed(1)} s; ${done.workspace_outline} outline segments; ` +
        `${(changed * 100).toFixed(2)}% of the 3D view changed`;
    });

    await step('kinematic mode: switching leg 3 to elbow-in redraws the robot', async () => {
      requires({ 'the workspace overlay': ok.views });
      const before = await w.nextUi();
      w.checkState(before);
      assert(before.working_mode === 0, `working mode ${before.working_mode} at the start, expected 0`);
      const viewBefore = await w.rectShot(w.widgetRect('view3d', before));
      await w.click('leg3_mode', before);
      const after = await w.waitForUi((u) => u.working_mode === 4, {
        from: w.uiStates.length, what: 'working mode 4 (leg 3 elbow-in) in H4_UI',
      });
      await sleep(600);
      const st = await w.nextUi();
      w.checkState(st);
      const turn = Math.abs(st.theta[2] - before.theta[2]);
      assert(turn > 1.0, `θ3 moved only ${turn.toFixed(3)} rad`);
      assert(Math.abs(st.theta[0] - before.theta[0]) < 1e-9, 'leg 1 moved too');
      const viewAfter = await w.rectShot(w.widgetRect('view3d', st), '09-leg3-elbow-in.png');
      const changed = changedShare(viewBefore, viewAfter);
      assert(changed > 0.002, `the 3D view changed in only ${(changed * 100).toFixed(2)}% of its pixels`);
      w.assertNoErrors();
      return `working mode ${before.working_mode} → ${after.working_mode}; θ3 ${before.theta[2].toFixed(3)} → ` +
        `${st.theta[2].toFixed(3)} rad; ${(changed * 100).toFixed(2)}% of the 3D view changed`;
    });

    // Lecture-hall layouts: each viewport on a page of its own; every essential widget inside
    // the window and big enough to use. 150 % browser zoom on a 1280×800 screen is a CSS
    // viewport of 853×533 at a device pixel ratio of 1.5 — what the browser itself does.
    // The pages so far are done: closed, so their painting does not slow the ones below (their
    // H4_UI lines stay for the last step's checks).
    for (const x of sessions) await x.close();
    for (const vp of LAYOUT_VIEWPORTS) {
      await step(`layout at ${vp.label}: Play, the 3D view, every plot and the target panel fit`, async () => {
        requires({ 'page loads': ok.load });
        const v = await newSession(`layout-${vp.label}`, vp);
        try {
          return await checkViewport(v, vp);
        } finally {
          await v.close();
        }
      });
    }

    /** Opens the app at `vp`, checks the layout (and presentation mode where asked). */
    async function checkViewport(v, vp) {
      const shot = `10-layout-${vp.label.replace(/[^0-9a-z]+/gi, '-')}.png`;
      await v.open(base, '', null);
      await sleep(800); // the first frames settle the panels' sizes
      const st = await v.nextUi();
      v.checkState(st);
      await v.screenshot(shot);
      assert(Math.abs(st.ppp - vp.dpr * st.zoom) < 1e-3,
        `pixels_per_point ${st.ppp}, expected the device pixel ratio ${vp.dpr} × the zoom ${st.zoom}`);
      const paused = checkLayout(v, st, vp, ESSENTIAL);
      // Playing, the legends grow (the curves that coincide, "e1 = e2, e3 = e4"): a legend too
      // long for its cell once pushed the next plot out of the window.
      const from = v.uiStates.length;
      await v.click('play', st);
      const run = await v.waitForUi((u) => u.playing && u.sim_time_s >= st.sim_time_s + 0.3, {
        from, what: 'sim_time_s to grow by 0.3 s after Play',
      });
      await v.screenshot(shot.replace('.png', '-playing.png'));
      checkLayout(v, run, vp, ESSENTIAL);
      const notes = `${paused}; playing at t = ${run.sim_time_s.toFixed(2)} s: all inside`;
      if (!vp.present) return notes;
      // Presentation mode (key F): larger text, the 3D view bigger, one plot, Play still there.
      // Keys reach egui while its canvas has focus: click an empty corner of the 3D view.
      const [vx, vy, vw, vh] = v.widgetRect('view3d', st);
      const box = await v.canvasBox();
      await v.page.mouse.click(box.x + vx + vw - 12, box.y + vy + vh - 12);
      await v.page.keyboard.press('f');
      const pres = await v.waitForUi((u) => u.presentation === true, {
        from: v.uiStates.length, what: 'presentation = true after pressing F',
      });
      await sleep(800);
      const p2 = await v.nextUi();
      await v.screenshot(shot.replace('.png', '-presenting.png'));
      const area = (r) => r[2] * r[3];
      const grown = area(v.widgetRect('view3d', p2)) / area(v.widgetRect('view3d', st));
      assert(grown > 1.15, `the 3D view grew only ${grown.toFixed(2)}× in presentation mode`);
      assert(p2.zoom > st.zoom * 1.2, `text zoom ${st.zoom} → ${p2.zoom}: not larger in presentation mode`);
      const plots = Object.keys(p2.widgets).filter((k) => k.startsWith('plot_'));
      assert(plots.length === 1, `presentation shows ${plots.length} plots (${plots.join(', ')}), expected one`);
      checkLayout(v, p2, vp, ['play', 'view3d', plots[0]]);
      return `${notes}; presenting: 3D view ×${grown.toFixed(2)}, zoom ${p2.zoom.toFixed(2)}, ${plots[0]} (frame ${pres.frame})`;
    }

    await step('no console error, page error, panic or null/NaN during the run', async () => {
      await sleep(500);
      for (const x of sessions) {
        x.assertNoErrors();
        assert(x.uiStates.length > 0, `the ${x.label} page printed no H4_UI line`);
        x.uiStates.forEach((u) => x.checkState(u));
      }
      return `${sessions.map((x) => `${x.label}: ${x.uiStates.length} H4_UI lines`).join(', ')}`;
    });
  } finally {
    for (const b of extraBrowsers) await b.close().catch(() => {});
    await browser.close().catch(() => {});
    server.close();
  }
}

const hardStop = setTimeout(() => {
  console.log('FAIL  the whole e2e run took longer than 15 minutes');
  results.failed++;
  console.log(`${results.passed} passed, ${results.failed} failed, ${results.skipped} skipped`);
  process.exit(1);
}, 900_000);
hardStop.unref();

const tRun = Date.now();
try {
  await main();
} catch (e) {
  results.failed++;
  console.log(`FAIL  setup: ${e?.stack ?? e}`);
}
console.log(`screenshots in ${SHOTS}`);
console.log(`total ${((Date.now() - tRun) / 1000).toFixed(1)} s`);
console.log(`${results.passed} passed, ${results.failed} failed, ${results.skipped} skipped`);
process.exit(results.failed > 0 || results.passed === 0 ? 1 : 0);
