// Measures the built web app in headless Chromium (software rendering): the figures of the
// "Web app" section of BENCHMARKS.md. Not part of the CI test.
//
//   node tests/e2e/measure.mjs [DIST_DIR] [--save-screenshot]
//
// Prints: .wasm / JS sizes (raw, gzip -9), page load → first frame (several runs), frame
// intervals while playing the Adept cycle with the plots visible (WebGL2 over SwiftShader at the
// default and at real-time playback speed, then WebGPU on SwiftShader if the browser offers it),
// and the achieved simulation speed, with the app's own CPU time per frame (`frame_cpu_ms` of the
// H4_UI lines: median of its last 60 frames; logic, UI, plots and scene, not the GPU), medianed
// over the lines of the sampling window; then the page paused after playing (app frames and
// requestAnimationFrame calls made by the app over 5 s; the e2e reporter alone asks for a repaint
// every 0.25 s, so ~4 frames/s means nothing else wakes it), and the page without `?e2e=1` at rest
// (main-thread busy share). The app's own "simulation: N ms per simulated s" figure is only drawn
// in its status bar, so the script saves crops of it (tests/e2e/screenshots/measure-*-status-*.png)
// for a person to read. --save-screenshot also writes assets/screenshot.png
// (1280×800, WebGL2, playing). Uses the `?e2e=1` H4_UI protocol described in app.spec.mjs.
//
// Environment: H4_MEASURE_RUNS (first-frame runs, default 5), H4_MEASURE_SECONDS (frame
// sampling per case, default 10), H4_E2E_CHROMIUM (default /usr/bin/chromium).

import { createServer } from 'node:http';
import { execFileSync } from 'node:child_process';
import { copyFileSync, createReadStream, existsSync, mkdirSync, readdirSync, statSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, totalmem } from 'node:os';
import { dirname, extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const HERE = dirname(fileURLToPath(import.meta.url));
const REPO = resolve(HERE, '..', '..');
const argv = process.argv.slice(2);
const SAVE_SHOT = argv.includes('--save-screenshot');
const DIST = resolve(argv.find((a) => !a.startsWith('--')) ?? join(REPO, 'dist'));
const SHOTS = join(HERE, 'screenshots');
const CHROMIUM = process.env.H4_E2E_CHROMIUM ?? '/usr/bin/chromium';
const RUNS = Number(process.env.H4_MEASURE_RUNS ?? 5);
const SECONDS = Number(process.env.H4_MEASURE_SECONDS ?? 10);
const VIEWPORT = { width: 1280, height: 800 };

// shared/design/toolchain.md (Playwright adds --headless, --no-sandbox, --user-data-dir).
const COMMON = ['--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', `--window-size=${VIEWPORT.width},${VIEWPORT.height}`];
const WEBGL2 = [...COMMON, '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'];
const WEBGPU = [...COMMON, '--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-angle=swiftshader',
  '--use-vulkan=swiftshader', '--use-webgpu-adapter=swiftshader', '--enable-unsafe-swiftshader'];

const MIME = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8',
  '.wasm': 'application/wasm', '.svg': 'image/svg+xml', '.css': 'text/css', '.png': 'image/png' };

function serve(root) {
  const server = createServer((req, res) => {
    let rel = decodeURIComponent(new URL(req.url ?? '/', 'http://127.0.0.1').pathname);
    if (rel === '/blank') return void res.writeHead(200, { 'content-type': 'text/html' }).end('<!DOCTYPE html>');
    if (rel.endsWith('/')) rel += 'index.html';
    const file = normalize(join(root, rel));
    const st = file.startsWith(root + sep) && existsSync(file) ? statSync(file) : null;
    if (!st?.isFile()) return void res.writeHead(rel === '/favicon.ico' ? 204 : 404).end();
    res.writeHead(200, { 'content-type': MIME[extname(file)] ?? 'application/octet-stream',
      'content-length': st.size, 'cache-control': 'no-store' });
    createReadStream(file).pipe(res);
  });
  return new Promise((ok) => server.listen(0, '127.0.0.1', () => ok(server)));
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const load = () => loadavg().map((l) => l.toFixed(2)).join(' ');
const quantile = (xs, q) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); const m = s.length >> 1; return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2; };
const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
const f1 = (x) => x.toFixed(1);

// Records, in the page, when the first H4_UI line (frame 1) is logged, in ms since navigation start.
function hookConsole() {
  for (const m of ['log', 'info', 'debug', 'warn']) {
    const orig = console[m];
    console[m] = function (...args) {
      if (window.__h4FirstUi === undefined && String(args[0]).includes('H4_UI ')) window.__h4FirstUi = performance.now();
      return orig.apply(this, args);
    };
  }
  // Counts the requestAnimationFrame calls (the app's, plus this script's own sampler while it runs).
  window.__h4Raf = 0;
  const raf = window.requestAnimationFrame.bind(window);
  window.requestAnimationFrame = (cb) => { window.__h4Raf++; return raf(cb); };
}

/** Opens the app in a fresh context; collects H4_UI states (with Node receive time), logs, errors. */
async function openApp(browser, base, hash = '') {
  const context = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const s = { context, page, ui: [], errors: [], backend: null };
  await page.addInitScript(hookConsole);
  page.on('console', (msg) => {
    const text = msg.text();
    const at = text.indexOf('H4_UI ');
    if (at >= 0) s.ui.push({ t: performance.now(), ...JSON.parse(text.slice(at + 6)) });
    else if (text.includes('3D view on ')) s.backend = text.slice(text.indexOf('3D view on ') + 11);
    if (msg.type() === 'error' || /panicked|ERROR:/.test(text)) s.errors.push(text.slice(0, 300));
  });
  page.on('pageerror', (e) => s.errors.push(`pageerror: ${e}`));
  await page.goto(`${base}/?e2e=1${hash}`, { waitUntil: 'load', timeout: 120_000 });
  s.waitUi = async (pred, timeoutMs = 120_000) => {
    const end = Date.now() + timeoutMs;
    while (Date.now() < end) {
      const hit = s.ui.find(pred);
      if (hit) return hit;
      if (s.errors.length) throw new Error(`page error: ${s.errors[0]}`);
      await sleep(50);
    }
    throw new Error('timed out waiting for an H4_UI state');
  };
  return s;
}

async function firstFrame(browser, base) {
  const s = await openApp(browser, base);
  await s.waitUi((u) => u.frame >= 1);
  const r = await s.page.evaluate(() => {
    const nav = performance.getEntriesByType('navigation')[0];
    const wasm = performance.getEntriesByType('resource').find((e) => e.name.endsWith('.wasm'));
    return { first: window.__h4FirstUi, dcl: nav?.domContentLoadedEventEnd, wasmEnd: wasm?.responseEnd };
  });
  await s.context.close();
  return r;
}

/** Plays the Adept cycle and samples frame intervals for SECONDS; returns the figures. */
async function playing(browser, base, label, hash = '', screenshotTo = null) {
  const s = await openApp(browser, base, hash);
  const st = await s.waitUi((u) => u.frame >= 1 && u.widgets?.play);
  await sleep(1000);
  const box = await s.page.locator('canvas').first().boundingBox();
  const [x, y, w, h] = st.widgets.play;
  await s.page.mouse.click(box.x + x + w / 2, box.y + y + h / 2);
  await s.waitUi((u) => u.playing && u.plot_points > 0, 30_000);
  await sleep(2000); // let the plots fill before sampling
  const loadBefore = load();
  const uiFrom = s.ui.length;
  const ts = await s.page.evaluate(async (ms) => {
    const out = [];
    const end = performance.now() + ms;
    await new Promise((done) => {
      const tick = (t) => { out.push(t); if (t < end) requestAnimationFrame(tick); else done(); };
      requestAnimationFrame(tick);
    });
    return out;
  }, SECONDS * 1000);
  const a = s.ui[uiFrom];
  const b = s.ui.at(-1);
  const dts = ts.slice(1).map((t, i) => t - ts[i]);
  const wall = (b.t - a.t) / 1000;
  const cpu = s.ui.slice(uiFrom).map((u) => u.frame_cpu_ms).filter(Number.isFinite);
  const res = {
    label, backend: s.backend, frameCpuMedian: cpu.length ? median(cpu) : NaN,
    frameCpuP95: cpu.length ? quantile(cpu, 0.95) : NaN, frameCpuLines: cpu.length, load: `${loadBefore} → ${load()}`, samples: dts.length,
    mean: mean(dts), median: median(dts), p95: quantile(dts, 0.95), max: Math.max(...dts),
    rafFps: 1000 / mean(dts), appFps: (b.frame - a.frame) / wall,
    simSpeed: (b.sim_time_s - a.sim_time_s) / wall, plotPoints: b.plot_points, playing: b.playing,
    errors: s.errors.length,
  };
  mkdirSync(SHOTS, { recursive: true });
  const tag = label.replace(/[^a-z0-9]+/gi, '-').replace(/^-|-$/g, '').toLowerCase();
  const shot = join(SHOTS, `measure-${tag}.png`);
  await s.page.screenshot({ path: shot });
  if (screenshotTo) copyFileSync(shot, screenshotTo);
  const cdp = await s.context.newCDPSession(s.page); // a 2× crop of the status bar's right end
  for (let i = 1; i <= 3; i++) {
    const { data } = await cdp.send('Page.captureScreenshot', { format: 'png',
      clip: { x: VIEWPORT.width - 320, y: VIEWPORT.height - 24, width: 320, height: 24, scale: 2 } });
    writeFileSync(join(SHOTS, `measure-${tag}-status-${i}.png`), Buffer.from(data, 'base64'));
    await sleep(1000);
  }
  await s.context.close();
  return res;
}

function report(r) {
  console.log(`  ${r.label}: backend "${r.backend}"`);
  console.log(`    rAF interval over ${r.samples} frames: mean ${f1(r.mean)} ms, median ${f1(r.median)} ms, ` +
    `p95 ${f1(r.p95)} ms, max ${f1(r.max)} ms → ${f1(r.rafFps)} fps (app frames/s from H4_UI: ${f1(r.appFps)})`);
  console.log(`    simulated s per wall s: ${r.simSpeed.toFixed(3)}; plot points ${r.plotPoints}; playing ${r.playing}; ` +
    `page errors ${r.errors}; load ${r.load}`);
  console.log(`    app frame CPU (frame_cpu_ms): median ${r.frameCpuMedian.toFixed(2)} ms, p95 ${r.frameCpuP95.toFixed(2)} ms ` +
    `over ${r.frameCpuLines} H4_UI lines`);
}

/** Plays the Adept cycle for a while, pauses, then counts what still runs for 5 s. */
async function paused(browser, base, label, hash = '') {
  const s = await openApp(browser, base, hash);
  const st = await s.waitUi((u) => u.frame >= 1 && u.widgets?.play && u.widgets?.pause);
  await sleep(1000);
  const box = await s.page.locator('canvas').first().boundingBox();
  const click = async ([x, y, w, h]) => s.page.mouse.click(box.x + x + w / 2, box.y + y + h / 2);
  await click(st.widgets.play);
  await s.waitUi((u) => u.playing && u.plot_points > 0, 30_000);
  await sleep(3000);
  await click(st.widgets.pause);
  const from = s.ui.length;
  await s.waitUi((u) => s.ui.indexOf(u) >= from && !u.playing, 30_000);
  await sleep(2000); // let the last repaints settle
  const loadBefore = load();
  const cdp = await s.context.newCDPSession(s.page);
  await cdp.send('Performance.enable');
  const metric = async () => Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((m) => [m.name, m.value]));
  const m0 = await metric();
  const raf0 = await s.page.evaluate(() => window.__h4Raf);
  const a = s.ui.at(-1);
  await sleep(5000);
  const m1 = await metric();
  const raf1 = await s.page.evaluate(() => window.__h4Raf);
  const b = s.ui.at(-1);
  const wall = (m1.Timestamp - m0.Timestamp);
  const cpu = s.ui.slice(from).map((u) => u.frame_cpu_ms).filter(Number.isFinite);
  const res = {
    label, wall, load: `${loadBefore} → ${load()}`, appFrames: b.frame - a.frame, uiWall: (b.t - a.t) / 1000,
    rafCalls: raf1 - raf0, taskS: m1.TaskDuration - m0.TaskDuration, scriptS: m1.ScriptDuration - m0.ScriptDuration,
    playing: b.playing, simTime: [a.sim_time_s, b.sim_time_s], frameCpuMedian: cpu.length ? median(cpu) : NaN,
    errors: s.errors.length,
  };
  await s.context.close();
  return res;
}

/** The page without `?e2e=1` (no reporter), never played, after it settles: main-thread load over 5 s. */
async function idleNoReporter(browser, base) {
  const context = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  const page = await context.newPage();
  await page.addInitScript(hookConsole);
  await page.goto(`${base}/`, { waitUntil: 'load', timeout: 120_000 });
  await sleep(8000);
  const cdp = await context.newCDPSession(page);
  await cdp.send('Performance.enable');
  const metric = async () => Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((m) => [m.name, m.value]));
  const m0 = await metric();
  const raf0 = await page.evaluate(() => window.__h4Raf);
  await sleep(5000);
  const m1 = await metric();
  const raf1 = await page.evaluate(() => window.__h4Raf);
  await context.close();
  const wall = m1.Timestamp - m0.Timestamp;
  console.log(`  without ?e2e=1, never played, over ${f1(wall)} s: ${raf1 - raf0} requestAnimationFrame calls ` +
    `(${f1((raf1 - raf0) / wall)}/s; eframe polls every animation frame and paints only when asked), main-thread busy ` +
    `${(100 * (m1.TaskDuration - m0.TaskDuration) / wall).toFixed(1)} % (script ${(100 * (m1.ScriptDuration - m0.ScriptDuration) / wall).toFixed(1)} %); load ${load()}`);
}

function reportPaused(r) {
  console.log(`  ${r.label}: over ${f1(r.wall)} s paused: ${r.appFrames} app frames in ${f1(r.uiWall)} s between H4_UI lines ` +
    `(${f1(r.appFrames / r.uiWall)}/s; the e2e reporter alone gives ~4/s), ${r.rafCalls} requestAnimationFrame calls ` +
    `(${f1(r.rafCalls / r.wall)}/s)`);
  console.log(`    main-thread busy ${(100 * r.taskS / r.wall).toFixed(1)} % (script ${(100 * r.scriptS / r.wall).toFixed(1)} %); ` +
    `playing ${r.playing}; sim time ${r.simTime.map((t) => t.toFixed(3)).join(' → ')} s; frame_cpu_ms median ` +
    `${r.frameCpuMedian.toFixed(2)} ms; page errors ${r.errors}; load ${r.load}`);
}

// ---------------------------------------------------------------------------------------------
console.log(`machine: ${cpus().length} × ${cpus()[0]?.model}, ${(totalmem() / 2 ** 30).toFixed(1)} GiB; load ${load()}`);
console.log(`chromium: ${execFileSync(CHROMIUM, ['--version'], { stdio: ['ignore', 'pipe', 'ignore'] }).toString().trim()}`);
console.log(`dist: ${DIST}`);
for (const f of readdirSync(DIST).filter((f) => /\.(wasm|js)$/.test(f))) {
  const p = join(DIST, f);
  const gz = execFileSync('gzip', ['-9', '-c', p], { maxBuffer: 1 << 30 }).length;
  console.log(`  ${f}: ${statSync(p).size} bytes raw, ${gz} bytes gzip -9 (built ${statSync(p).mtime.toISOString()})`);
}
for (const p of ['target/wasm-bindgen/release/h4-sim_bg.wasm', 'target/wasm32-unknown-unknown/release/h4-sim.wasm']) {
  const q = join(REPO, p);
  if (existsSync(q)) console.log(`  (${p}: ${statSync(q).size} bytes, ${statSync(q).mtime.toISOString()})`);
}

const server = await serve(DIST);
const base = `http://127.0.0.1:${server.address().port}`;
try {
  let browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: WEBGL2 });
  console.log(`first frame (WebGL2 over SwiftShader, ${RUNS} runs, ms since navigation start):`);
  const firsts = [];
  for (let i = 0; i < RUNS; i++) {
    const r = await firstFrame(browser, base);
    firsts.push(r.first);
    console.log(`  run ${i + 1}: first H4_UI frame ${f1(r.first)} ms (DOMContentLoaded ${f1(r.dcl)}, .wasm received ${f1(r.wasmEnd)}); load ${load()}`);
  }
  console.log(`  median ${f1(median(firsts))} ms, range ${f1(Math.min(...firsts))}–${f1(Math.max(...firsts))} ms`);

  console.log(`playing the Adept cycle, plots visible, ${SECONDS} s of frames each:`);
  const shotTo = SAVE_SHOT ? join(REPO, 'assets', 'screenshot.png') : null;
  report(await playing(browser, base, 'WebGL2 speed 0.25 (default)', '', shotTo));
  report(await playing(browser, base, 'WebGL2 speed 1', '#v=1&speed=1'));
  console.log('paused after playing the Adept cycle, 5 s:');
  reportPaused(await paused(browser, base, 'WebGL2 paused'));
  await idleNoReporter(browser, base);
  await browser.close();

  browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: WEBGPU });
  const page = await browser.newPage();
  await page.goto(`${base}/blank`); // a secure context (127.0.0.1) without the app
  const gpu = await page.evaluate(async () => !!(await navigator.gpu?.requestAdapter()));
  await page.close();
  if (gpu) report(await playing(browser, base, 'WebGPU speed 0.25 (default)'));
  else console.log('  WebGPU: navigator.gpu gave no adapter with these flags; skipped');
  await browser.close();
} finally {
  server.close();
}
console.log(`status bar crops (read "simulation: N ms per simulated s" there): ${SHOTS}/measure-*-status-*.png`);
console.log(`load at the end: ${load()}`);
