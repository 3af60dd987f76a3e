// Service worker of the H4 simulator: the app works offline after the first visit, and a new
// version replaces the cached one as a whole. Copied unchanged (not hashed) into dist/ by trunk
// (`rel="copy-file"` in index.html) and registered by index.html as `./sw.js`, so its scope is
// the directory the app is served from (https://host/h4/ works like https://host/).
//
// What is cached (one cache per scope, see CACHE) and how requests are answered:
//
// - The page (a navigation to the scope or to index.html, any query): NETWORK FIRST, revalidating
//   the browser's HTTP cache, so one reload while online brings a new version. Offline, on a
//   server error, or when the server has not answered within NAV_TIMEOUT_MS, the cached page is
//   served instead. The cached page is only replaced ("committed") once every file it
//   references is in the cache too, and then the hashed files it no longer references are
//   deleted: the cache always holds one complete version, never an index.html with missing or
//   foreign hashed files.
// - trunk's content-hashed files (`name-<hash>.js`, `name-<hash>_bg.wasm`, `favicon-<hash>.svg`,
//   …): CACHE FIRST. A new build has new names, so a cached copy is never stale.
// - Any other file under the scope: network first, cached copy when offline.
//
// Nothing lists file names: the files of a version are the ones its index.html references.
// Only successful same-origin responses are stored. Without a working Cache API the worker does
// not install (see 'install'), and the page loads from the network as if there were none; when a
// cache operation fails later, that request goes to the network.
'use strict';

// Bump when a change here makes caches written by an older copy of this file unusable; the
// caches of other versions (same scope) are deleted when this worker activates.
const VERSION = 1;
const PREFIX = 'h4-sim';
const SCOPE = self.registration.scope; // ends with '/'
const CACHE = `${PREFIX} v${VERSION} ${SCOPE}`; // Cache Storage is per origin, not per scope
const PAGE_KEY = SCOPE; // the cached index.html
const NAV_TIMEOUT_MS = 5000;

// trunk names hashed files `<stem>-<seahash as hex, no leading zeros>.<ext>` and the Rust app
// `<bin>-<hash>.js` + `<bin>-<hash>_bg.wasm`.
const HASHED = /-[0-9a-f]{8,16}(?:_[a-z]+)?\.[a-z0-9]+$/;
// Quoted strings in index.html that are files to keep with it (see references()).
const ASSET = /\.(?:m?js|wasm|css|svg|png|jpe?g|gif|webp|ico|json|webmanifest|ttf|otf|woff2?)$/i;

const isHashed = (url) => HASHED.test(url.pathname);
const isPage = (url) => {
  const path = url.origin + url.pathname;
  return path === SCOPE || path === `${SCOPE}index.html`;
};

function cacheable(response, url) {
  if (!response || !response.ok || response.type !== 'basic') return false;
  // A host that answers unknown paths with its index page (200, text/html) must not leave that
  // page in the cache under the name of a script or of the wasm.
  const type = response.headers.get('content-type') || '';
  return !(isHashed(url) && /text\/html/i.test(type));
}

async function cached(key) {
  try {
    const cache = await caches.open(CACHE);
    return (await cache.match(key, { ignoreVary: true })) || null;
  } catch {
    return null; // no Cache API (or it failed): behave as if nothing were cached
  }
}

async function store(key, response) {
  try {
    await (await caches.open(CACHE)).put(key, response);
    return true;
  } catch {
    response.body?.cancel().catch(() => {}); // no cache: do not leave the copy unread
    return false;
  }
}

// Network fetches that store their result, by cache key, so the page and a commit that want the
// same file share one download.
const inflight = new Map();

// Fetches `request` and stores an OK copy under `key`. Resolves to { response, stored }; `stored`
// resolves (never rejects) to whether the copy is in the cache.
function fetchAndStore(request, key, init) {
  const work = (async () => {
    const response = await fetch(request, init);
    let stored = Promise.resolve(false);
    if (cacheable(response, new URL(key))) stored = store(key, response.clone());
    return { response, stored };
  })();
  const done = work.then((w) => w.stored, () => false);
  inflight.set(key, done);
  done.then(() => {
    if (inflight.get(key) === done) inflight.delete(key);
  });
  return work;
}

// Makes sure `key` is in the cache (downloading it when not); resolves to whether it is.
async function ensureCached(key) {
  if (await cached(key)) return true;
  if (inflight.has(key)) await inflight.get(key);
  if (await cached(key)) return true;
  try {
    const { response, stored } = await fetchAndStore(key, key, { credentials: 'same-origin' });
    const ok = await stored;
    response.body?.cancel().catch(() => {}); // the stored copy was read; drop the other branch
    return ok;
  } catch {
    return false;
  }
}

// The files an index.html needs, as absolute URLs under the scope: every quoted string in it
// (outside comments) that ends like a file (ASSET), resolved against its <base href>. With trunk
// that is the module script and the wasm (init script and preload links) and the icon.
function references(html) {
  const text = html.replace(/<!--[\s\S]*?-->/g, '');
  const baseHref = /<base\s[^>]*href\s*=\s*["']([^"']*)["']/i.exec(text)?.[1];
  let base = SCOPE;
  try {
    if (baseHref) base = new URL(baseHref, SCOPE).href;
  } catch {
    // keep SCOPE
  }
  const refs = new Set();
  for (const [, raw] of text.matchAll(/["']([^"'\s<>]+)["']/g)) {
    if (!ASSET.test(raw.split(/[?#]/)[0])) continue;
    let url;
    try {
      url = new URL(raw, base);
    } catch {
      continue;
    }
    url.hash = '';
    if (url.href.startsWith(SCOPE) && url.href !== self.location.href && !isPage(url)) refs.add(url.href);
  }
  return refs;
}

// Makes `page` (an OK index.html response) the cached version, once all its files are cached,
// then deletes the hashed files it does not reference. Commits run one after the other. Resolves
// (never rejects) to whether `page` is now the cached version.
let commits = Promise.resolve(false);
function commit(page) {
  commits = commits.then(() => commitNow(page)).catch(() => false);
  return commits;
}

async function commitNow(page) {
  const refs = references(await page.clone().text());
  const have = await Promise.all(
    [...refs].map(async (href) => (await ensureCached(href)) || !isHashed(new URL(href))),
  );
  // A hashed file missing: keep the previous complete version for offline use.
  if (!have.every(Boolean)) return false;
  const cache = await caches.open(CACHE);
  await cache.put(PAGE_KEY, page);
  for (const request of await cache.keys()) {
    const url = new URL(request.url);
    if (isHashed(url) && !refs.has(url.href)) await cache.delete(request);
  }
  return true;
}

// A response a navigation may use: one that went through a redirect must be rebuilt (browsers
// refuse a redirected response for a navigation).
async function plain(response) {
  if (!response.redirected) return response;
  const { status, statusText, headers } = response;
  return new Response(await response.blob(), { status, statusText, headers });
}

const TIMEOUT = Symbol('timeout');

async function onPage(event) {
  const network = fetch(event.request.url, { cache: 'no-cache', credentials: 'same-origin' });
  network.catch(() => {});
  let response = await Promise.race([
    network.catch(() => null),
    new Promise((resolve) => setTimeout(resolve, NAV_TIMEOUT_MS, TIMEOUT)),
  ]);
  if (response === TIMEOUT) {
    // Slow network: start the cached version now. The late answer is not committed (a commit
    // could delete the files this page is about to read); the next visit tries again.
    const copy = await cached(PAGE_KEY);
    if (copy) return copy;
    response = await network.catch(() => null);
  }
  if (response && response.ok) {
    const page = await plain(response);
    event.waitUntil(commit(page.clone()));
    return page;
  }
  // Offline or a server error: the cached version, else whatever the server said.
  const copy = await cached(PAGE_KEY);
  if (copy) return copy;
  if (response) return response;
  return Response.error();
}

async function onHashed(event, key) {
  const hit = await cached(key);
  if (hit) return hit;
  if (inflight.has(key)) {
    await inflight.get(key);
    const now = await cached(key);
    if (now) return now;
  }
  const { response, stored } = await fetchAndStore(event.request, key);
  event.waitUntil(stored);
  return response;
}

async function onOther(event, key) {
  try {
    const { response, stored } = await fetchAndStore(event.request, key, { cache: 'no-cache' });
    event.waitUntil(stored);
    if (response.ok) return response;
    return (await cached(key)) || response;
  } catch (error) {
    const copy = await cached(key);
    if (copy) return copy;
    throw error;
  }
}

self.addEventListener('install', (event) => {
  // Cache the current version first, so the page that registered the worker works offline on
  // its next load. When that fails (no Cache API, the server answers an error, a file is
  // missing), the install fails: a worker already there stays in charge with its complete cache
  // (activating would delete a cache of another VERSION), and the browser tries again on a later
  // visit; without one, the page simply keeps using the network.
  event.waitUntil(
    (async () => {
      const get = (url) => fetch(url, { cache: 'no-cache', credentials: 'same-origin' });
      let response = await get(SCOPE);
      if (!response.ok) response = await get(`${SCOPE}index.html`); // a host without directory index
      if (!response.ok || response.type !== 'basic') throw new Error(`HTTP ${response.status} for ${SCOPE}`);
      if (!(await commit(await plain(response)))) throw new Error('the page or one of its files is not cached');
      await self.skipWaiting(); // take over at once: every version's files are named apart
    })(),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    (async () => {
      try {
        for (const name of await caches.keys()) {
          if (name.startsWith(`${PREFIX} `) && name.endsWith(` ${SCOPE}`) && name !== CACHE) {
            await caches.delete(name);
          }
        }
      } catch {
        // no Cache API: nothing to clean
      }
      await self.clients.claim();
    })(),
  );
});

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (request.method !== 'GET' || request.headers.has('range')) return;
  const url = new URL(request.url);
  url.hash = '';
  if (!url.href.startsWith(SCOPE) || url.href === self.location.href) return;
  let answer;
  if (isPage(url)) {
    if (request.mode !== 'navigate') return; // a script fetching index.html: plain network
    answer = onPage(event);
  } else if (request.mode === 'navigate') {
    return; // another page under the scope: not ours
  } else if (isHashed(url)) {
    answer = onHashed(event, url.href);
  } else {
    answer = onOther(event, url.href);
  }
  // Whatever goes wrong in here, the page gets the network's answer.
  event.respondWith(answer.catch(() => fetch(request)));
});
