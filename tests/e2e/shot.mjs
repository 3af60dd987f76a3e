// Screenshots of the built app for a person to look at (not part of CI):
//   node tests/e2e/shot.mjs OUT.png WIDTHxHEIGHT '#v=1&mode=kinematic&ws=1' [WAIT_MS] [ZOOM]
// (WIDTHxHEIGHT in CSS px; 150 % browser zoom on a 1280×800 screen: 853x533 ... 1.5)
// Serves dist/ on 127.0.0.1, opens the page with the link, waits, saves a PNG.
import { createServer } from 'node:http';
import { createReadStream, existsSync, statSync } from 'node:fs';
import { dirname, extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const [out, size = '1280x800', link = '', wait = '4000', zoom = '1'] = process.argv.slice(2);
const [width, height] = size.split('x').map(Number);
const root = join(REPO, 'dist');
const MIME = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm' };
const server = createServer((req, res) => {
  let rel = decodeURIComponent(new URL(req.url ?? '/', 'http://127.0.0.1').pathname);
  if (rel.endsWith('/')) rel += 'index.html';
  const file = normalize(join(root, rel));
  if (!file.startsWith(root + sep) || !existsSync(file) || !statSync(file).isFile()) return void res.writeHead(404).end();
  res.writeHead(200, { 'content-type': MIME[extname(file)] ?? 'application/octet-stream' });
  createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
// ZOOM ≠ 1 is a real device pixel ratio (--force-device-scale-factor), the window sized until
// the page is WIDTH×HEIGHT CSS px: Playwright's emulated deviceScaleFactor leaves
// ResizeObserver's device-pixel sizes in CSS px, and eframe would size its canvas wrongly.
const dpr = Number(zoom);
const browser = await chromium.launch({ executablePath: process.env.H4_E2E_CHROMIUM ?? '/usr/bin/chromium',
  args: ['--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    ...(dpr === 1 ? [] : [`--force-device-scale-factor=${dpr}`, `--window-size=${width},${height}`])] });
const page = dpr === 1
  ? await browser.newPage({ viewport: { width, height } })
  : await (await browser.newContext({ viewport: null })).newPage();
if (dpr !== 1) {
  const inner = () => page.evaluate(() => [innerWidth, innerHeight]);
  const [iw, ih] = await inner();
  const cdp = await page.context().newCDPSession(page);
  const { windowId, bounds } = await cdp.send('Browser.getWindowForTarget');
  await cdp.send('Browser.setWindowBounds', { windowId, bounds: { width: bounds.width + width - iw, height: bounds.height + height - ih } });
}
page.on('console', (m) => { if (m.type() === 'error') console.log('console error:', m.text()); });
await page.goto(`http://127.0.0.1:${server.address().port}/${link}`);
await page.waitForTimeout(Number(wait));
await page.screenshot({ path: out });
await browser.close();
server.close();
console.log('saved', out);
