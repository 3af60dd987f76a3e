// Offline use and version replacement of the built web app, served under a subpath.
//
//   node tests/e2e/offline.mjs [DIST_DIR]      (default: dist/ at the repo root)
//
// It copies DIST_DIR twice into a temporary directory: "v1" as built, and "v2", a new version
// made from it (a marker comment in index.html, the Rust app's .js and _bg.wasm renamed to a new
// hash everywhere, the favicon left as it is — as a rebuild with changed Rust code and the same
// icon would give). A plain node:http server serves the current version under /h4/ on 127.0.0.1
// (404 anywhere else; while "down" it drops every connection). In Debian's headless Chromium
// (/usr/bin/chromium, playwright-core), with the H4_UI protocol of app.spec.mjs (`?e2e=1`: the
// app logs `H4_UI {json}` lines from its first frame on):
//
//   1. the dist has a service worker and only relative links (nothing for a subpath to break);
//   2. /h4/?e2e=1 starts the app (an H4_UI line), loading nothing outside /h4/;
//   3. the service worker takes control of the page, and its cache holds the page and its files;
//   4. offline (context.setOffline, and the server down as well, in case the browser's offline
//      emulation does not reach the service worker's own fetches), a reload starts the app
//      again, from the cache;
//   5. online with a half-uploaded v2 (its wasm answers 500), the page fails, but the cache
//      keeps v1 whole: offline, a reload starts v1 again;
//   6. online with v2 served, one reload runs v2 (marker, new hashed files fetched, no old
//      name requested), and the cache ends up holding v2 only: v2's page, its new files, the
//      unchanged favicon, none of v1's hashed files;
//   7. offline again, a reload starts v2 from the cache.
//
// A step whose prerequisite failed fails too (nothing is skipped). The last line printed is
// `N passed, N failed, N skipped`; the exit code is non-zero when any step failed. An HTTP error,
// a failed request, a console error or an uncaught page error fails the step it happens in
// (except in step 5, where the broken version's page is expected to fail). Takes about 10 s
// (five starts of the app on SwiftShader, each under a second here; each may take up to
// H4_E2E_TIMEOUT_S).
//
// Environment: H4_E2E_DIST (same as DIST_DIR), H4_E2E_CHROMIUM (browser binary),
// H4_E2E_TIMEOUT_S (budget of each app start, default 60 s).

import { createServer } from 'node:http';
import { cpSync, createReadStream, existsSync, mkdtempSync, readdirSync, readFileSync, renameSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const DIST = resolve(process.argv[2] ?? process.env.H4_E2E_DIST ?? join(REPO, 'dist'));
const CHROMIUM = process.env.H4_E2E_CHROMIUM ?? '/usr/bin/chromium';
const START_MS = Number(process.env.H4_E2E_TIMEOUT_S ?? 60) * 1000;
const BASE = '/h4/';
const MARKER = '<!-- h4-offline-test: version 2 -->';

const results = { passed: 0, failed: 0, skipped: 0 }; // `skipped` stays 0
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
function assert(cond, msg) {
  if (!cond) throw new Error(msg);
}
async function step(name, deps, fn) {
  const t0 = Date.now();
  try {
    const failed = Object.entries(deps).filter(([, ok]) => !ok).map(([n]) => `"${n}"`);
    assert(!failed.length, `not run: it needs the step(s) ${failed.join(', ')}, which failed`);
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

// ---------------------------------------------------------------------------------------------
// The two versions
// ---------------------------------------------------------------------------------------------
if (!existsSync(join(DIST, 'index.html'))) {
  console.log(`FAIL  no index.html in ${DIST} (build it: trunk build --release)`);
  console.log('0 passed, 1 failed, 0 skipped');
  process.exit(1);
}
const WORK = mkdtempSync(join(tmpdir(), 'h4-offline-'));
const V1 = join(WORK, 'v1');
const V2 = join(WORK, 'v2');
cpSync(DIST, V1, { recursive: true });
cpSync(DIST, V2, { recursive: true });
const index1 = readFileSync(join(V1, 'index.html'), 'utf8');
// The Rust app's hash: the one of its `<name>-<hash>_bg.wasm` (the .js has the same).
const appHash = /[\w.-]+-([0-9a-f]{8,16})_bg\.wasm/.exec(index1)?.[1];
const newHash = appHash && [...appHash].map((c) => ((parseInt(c, 16) + 1) % 16).toString(16)).join('');
const icon = /<link rel="icon" href="(?:\.\/)?([^"]+)"/.exec(index1)?.[1];
if (appHash) {
  for (const f of readdirSync(V2)) if (f.includes(appHash)) renameSync(join(V2, f), join(V2, f.replaceAll(appHash, newHash)));
  writeFileSync(join(V2, 'index.html'), index1.replaceAll(appHash, newHash).replace('<head>', `<head>\n${MARKER}`));
}
const v1Files = appHash ? readdirSync(V1).filter((f) => f.includes(appHash)) : [];
const v2Files = appHash ? readdirSync(V2).filter((f) => f.includes(newHash)) : [];

// ---------------------------------------------------------------------------------------------
// Server: the current version under /h4/
// ---------------------------------------------------------------------------------------------
const MIME = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.wasm': 'application/wasm', '.svg': 'image/svg+xml' };
let root = V1; // or V2, or null: down
let broken = new Set(); // paths answered with HTTP 500 (a half-uploaded version)
let expectErrors = false; // the page of a broken version fails: its errors are not the test's
let log = []; // { path, status } of every request (status 0: dropped while down)
const server = createServer((req, res) => {
  const path = decodeURIComponent(new URL(req.url ?? '/', 'http://127.0.0.1').pathname);
  const entry = { path, status: 0 };
  log.push(entry);
  if (!root) return void req.socket.destroy();
  let file = null;
  if (path.startsWith(BASE)) {
    const rel = path.slice(BASE.length) || 'index.html';
    const f = normalize(join(root, rel.endsWith('/') ? `${rel}index.html` : rel));
    if (f.startsWith(root + sep) && existsSync(f) && statSync(f).isFile()) file = f;
  }
  if (broken.has(path)) return void res.writeHead(500, { 'content-type': 'text/plain' }).end((entry.status = 500, 'broken'));
  entry.status = file ? 200 : 404;
  if (!file) return void res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
  // Cacheable like a static host (GitHub Pages: 10 minutes), so an update must get past it.
  res.writeHead(200, { 'content-type': MIME[extname(file)] ?? 'application/octet-stream', 'cache-control': 'max-age=600' });
  createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const ORIGIN = `http://127.0.0.1:${server.address().port}`;
const URL_APP = `${ORIGIN}${BASE}?e2e=1`;

// ---------------------------------------------------------------------------------------------
// Browser
// ---------------------------------------------------------------------------------------------
const browser = await chromium.launch({ executablePath: CHROMIUM,
  args: ['--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
const watchdog = setTimeout(() => {
  console.log('FAIL  the run took over 3 minutes; stopped');
  console.log(`${results.passed} passed, ${results.failed + 1} failed, ${results.skipped} skipped`);
  process.exit(1);
}, 180_000);
const context = await browser.newContext({ viewport: { width: 1024, height: 700 } });
const page = await context.newPage();
let firstFrame = null; // `frame` of the first H4_UI line since the last navigation
const errors = [];
page.on('framenavigated', (f) => { if (f === page.mainFrame()) firstFrame = null; });
page.on('console', (m) => {
  const text = m.text();
  const at = text.indexOf('H4_UI ');
  if (at >= 0) {
    try {
      firstFrame ??= JSON.parse(text.slice(at + 6)).frame;
    } catch (e) {
      errors.push(`unparsable H4_UI line: ${text.slice(0, 200)} (${e.message})`);
    }
    return;
  }
  if (m.type() === 'error' || /panicked/.test(text)) {
    if (!expectErrors) errors.push(`console.${m.type()}: ${text}`);
  }
});
const error = (text) => { if (!expectErrors) errors.push(text); };
page.on('pageerror', (e) => error(`pageerror: ${e?.stack ?? e}`));
page.on('requestfailed', (r) => error(`request failed: ${r.url()} (${r.failure()?.errorText})`));
page.on('response', (r) => { if (r.status() >= 400) error(`HTTP ${r.status()} for ${r.url()}`); });

/** Waits for the first H4_UI line of the page loaded last (call after goto/reload). */
async function appStarts(what) {
  const t0 = Date.now();
  while (firstFrame === null) {
    assert(!errors.length, `while waiting for ${what}: ${errors.join('; ')}`);
    assert(Date.now() - t0 < START_MS, `no H4_UI line within ${START_MS / 1000} s (${what})`);
    await sleep(100);
  }
  assert(!errors.length, `errors in the page: ${errors.join('; ')}`);
  // A fresh start of the app (its first frames), not a page that was kept.
  assert(Number.isInteger(firstFrame) && firstFrame >= 1 && firstFrame <= 10, `first H4_UI line has frame ${firstFrame}, want a fresh start (1..10)`);
  return `H4_UI after ${((Date.now() - t0) / 1000).toFixed(1)} s (frame ${firstFrame})`;
}
const cacheUrls = () => page.evaluate(async () => {
  const out = [];
  for (const name of await caches.keys()) for (const r of await (await caches.open(name)).keys()) out.push(r.url);
  return out;
});
const cachedPage = () => page.evaluate(async (scope) => (await caches.match(scope))?.text() ?? null, `${ORIGIN}${BASE}`);
const file = (name) => `${ORIGIN}${BASE}${name}`;
const hasMarker = () => page.evaluate((m) => document.documentElement.outerHTML.includes(m.slice(4, -3)), MARKER);
async function goOffline(down) {
  if (down) root = null;
  await context.setOffline(down);
}

// ---------------------------------------------------------------------------------------------
// Steps
// ---------------------------------------------------------------------------------------------
const built = await step('the dist has a service worker and relative links', {}, async () => {
  assert(existsSync(join(V1, 'sw.js')), 'no sw.js in the dist (index.html: <link data-trunk rel="copy-file" href="assets/sw.js" />)');
  assert(/serviceWorker\.register\(\s*['"]\.\/sw\.js['"]/.test(index1), "index.html does not register './sw.js'");
  const absolute = [...index1.matchAll(/(?:href|src)=["'](\/[^"']*)["']|(?:from|module_or_path:)\s*['"](\/[^'"]*)['"]/g)].map((m) => m[1] ?? m[2]);
  assert(!absolute.length, `root-absolute URLs in index.html (Trunk.toml public_url = "./"?): ${absolute.join(', ')}`);
  assert(appHash, 'no <name>-<hash>_bg.wasm in index.html');
  assert(v1Files.length >= 2 && v2Files.length === v1Files.length, `hashed app files: ${v1Files.join(', ')}`);
  return `app hash ${appHash} (v2: ${newHash}), icon ${icon}`;
});

const started = await step('the app starts under /h4/', { 'the dist has a service worker and relative links': built }, async () => {
  await page.goto(URL_APP);
  const note = await appStarts('the first start');
  const outside = log.filter((e) => !e.path.startsWith(BASE));
  assert(!outside.length, `requests outside ${BASE}: ${outside.map((e) => `${e.path} (${e.status})`).join(', ')}`);
  return note;
});

const controlled = await step('the service worker controls the page and has cached it', { 'the app starts under /h4/': started }, async () => {
  await page.waitForFunction(() => navigator.serviceWorker?.controller != null, null, { timeout: 30_000 });
  const scope = await page.evaluate(async () => (await navigator.serviceWorker.ready).scope);
  assert(scope === `${ORIGIN}${BASE}`, `scope ${scope}, want ${ORIGIN}${BASE}`);
  const urls = await cacheUrls();
  const want = [`${ORIGIN}${BASE}`, ...v1Files.map(file), ...(icon ? [file(icon)] : [])];
  const missing = want.filter((u) => !urls.includes(u));
  assert(!missing.length, `not cached: ${missing.join(', ')} (cached: ${urls.join(', ') || 'nothing'})`);
  return `scope ${scope}, ${urls.length} cached`;
});

const offline1 = await step('offline, a reload starts the app from the cache', { 'the service worker controls the page and has cached it': controlled }, async () => {
  await goOffline(true);
  log = [];
  await page.reload();
  const note = await appStarts('the offline start');
  assert(await page.evaluate(() => navigator.serviceWorker.controller != null), 'page not controlled by the worker');
  return `${note}; ${log.length} connection(s) to the server refused`;
});

const kept = await step('a half-uploaded new version does not replace the cached one', { 'offline, a reload starts the app from the cache': offline1 }, async () => {
  // v2 whose wasm answers 500: online, its page fails (expected); the cache must keep v1 whole,
  // so offline the app starts again, as v1.
  await goOffline(false);
  root = V2;
  const wasm2 = v2Files.find((f) => f.endsWith('.wasm'));
  broken = new Set([BASE + wasm2]);
  expectErrors = true;
  log = [];
  await page.reload();
  const t0 = Date.now();
  while (!log.some((e) => e.status === 500) && Date.now() - t0 < 10_000) await sleep(100);
  assert(log.some((e) => e.status === 500), `the broken wasm was never requested (requests: ${log.map((e) => e.path).join(', ')})`);
  await sleep(1500); // let the worker try (and fail) to commit v2
  expectErrors = false;
  broken = new Set();
  const urls = await cacheUrls();
  assert(!(await cachedPage())?.includes(MARKER), 'the cached page is the broken v2');
  const missing = v1Files.filter((f) => !urls.includes(file(f)));
  assert(!missing.length, `v1 files dropped from the cache: ${missing.join(', ')}`);
  await goOffline(true);
  await page.reload();
  const note = await appStarts('the offline start after the broken update');
  assert(!(await hasMarker()), 'offline, the page is the broken v2');
  return `${note}, v1`;
});

const updated = await step('online, one reload runs the new version and the cache holds it alone', { 'a half-uploaded new version does not replace the cached one': kept }, async () => {
  await goOffline(false);
  root = V2;
  const before = await cacheUrls(); // v2's .js may be there from the broken attempt
  log = [];
  await page.reload();
  const note = await appStarts('the start of v2');
  assert(await hasMarker(), 'the page is not v2 (no marker): the old index.html was used');
  const paths = log.map((e) => e.path);
  const old = paths.filter((p) => p.includes(appHash));
  assert(!old.length, `v1 files requested while v2 is served: ${old.join(', ')}`);
  const unseen = v2Files.filter((f) => !paths.includes(BASE + f) && !before.includes(file(f)));
  assert(!unseen.length, `v2 files neither fetched nor cached before: ${unseen.join(', ')} (requests: ${paths.join(', ')})`);
  // The worker commits v2 in the background once all its files are cached.
  let urls = [];
  let cachedIndex = null;
  const t0 = Date.now();
  for (;;) {
    urls = await cacheUrls();
    cachedIndex = await cachedPage();
    const done = cachedIndex?.includes(MARKER) && !urls.some((u) => u.includes(appHash)) && v2Files.every((f) => urls.includes(file(f)));
    if (done || Date.now() - t0 > 15_000) break;
    await sleep(250);
  }
  assert(cachedIndex?.includes(MARKER), 'the cached page is not v2');
  const stale = urls.filter((u) => u.includes(appHash));
  assert(!stale.length, `v1 files still cached: ${stale.join(', ')}`);
  const missing = [...v2Files, ...(icon ? [icon] : [])].filter((f) => !urls.includes(file(f)));
  assert(!missing.length, `not cached: ${missing.join(', ')} (cached: ${urls.join(', ')})`);
  return `${note}; cached: ${urls.map((u) => u.slice(ORIGIN.length)).join(', ')}`;
});

await step('offline again, a reload starts the new version from the cache', { 'online, one reload runs the new version and the cache holds it alone': updated }, async () => {
  await goOffline(true);
  log = [];
  await page.reload();
  const note = await appStarts('the offline start of v2');
  assert(await hasMarker(), 'the page is not v2 (no marker)');
  return note;
});

clearTimeout(watchdog);
await browser.close();
server.close();
rmSync(WORK, { recursive: true, force: true });
console.log(`${results.passed} passed, ${results.failed} failed, ${results.skipped} skipped`);
process.exit(results.failed > 0 || results.passed === 0 ? 1 : 0);
